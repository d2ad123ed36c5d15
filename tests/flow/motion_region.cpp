#include "kintraj/flow/motion_region.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "kintraj/flow/estimate_scene_flow.hpp"

namespace {

// A wall at 2 m with a textured square patch 0.3 m in front of it, the patch moved by
// `shift` metres along x in the second frame; mild noise in both frames.
std::pair<kintraj::rgbd_frame, kintraj::rgbd_frame> patch_scene(double shift, unsigned seed = 1) {
  const int w = 160, h = 120;
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(w / 640.0);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, 0.004f);
  auto render = [&](double dx) {
    kintraj::rgbd_frame f;
    f.camera = cam;
    f.intensity = kintraj::image<float>(w, h);
    f.depth_m = kintraj::image<float>(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto P = cam.back_project(x, y, 1.7);
        const bool on_patch = std::abs(P.x() - 0.05 - dx) < 0.12 && std::abs(P.y() + 0.02) < 0.12;
        const double X = on_patch ? P.x() - dx : cam.back_project(x, y, 2.0).x();
        const double Y = on_patch ? P.y() : cam.back_project(x, y, 2.0).y();
        const double tex = on_patch ? 0.5 + 0.25 * std::sin(60 * X) * std::cos(50 * Y) : 0.4 + 0.1 * std::sin(9 * X + 4 * Y);
        f.intensity(x, y) = std::clamp(static_cast<float>(tex) + n(rng), 0.f, 1.f);
        f.depth_m(x, y) = on_patch ? 1.7f : 2.0f;
      }
    return f;
  };
  return {render(0), render(shift)};
}

}  // namespace

TEST_CASE("motion_region is empty for a static scene and covers a moving patch", "[flow]") {
  const auto [a, a2] = patch_scene(0.0);
  CHECK(kintraj::flow::motion_region(a, a2).empty());
  const auto [b0, b1] = patch_scene(0.02);
  const auto r = kintraj::flow::motion_region(b0, b1);
  REQUIRE_FALSE(r.empty());
  CHECK(r.width < 160);
  // the patch's pixels (x about 60..115, y about 35..80 at this size) lie inside
  const auto c0 = b0.camera.project({0.05 - 0.12, -0.02 - 0.12, 1.7}), c1 = b0.camera.project({0.05 + 0.14, -0.02 + 0.12, 1.7});
  CHECK(r.x <= c0.x());
  CHECK(r.y <= c0.y());
  CHECK(r.x + r.width >= c1.x());
  CHECK(r.y + r.height >= c1.y());
}

TEST_CASE("crop keeps every pixel's ray", "[flow]") {
  const auto [f, g] = patch_scene(0.0);
  const kintraj::flow::pixel_rect r{13, 7, 50, 40};
  const auto c = kintraj::flow::crop(f, r);
  for (int y = 0; y < r.height; y += 9)
    for (int x = 0; x < r.width; x += 11) {
      CHECK((c.camera.back_project(x, y, 1.0) - f.camera.back_project(x + r.x, y + r.y, 1.0)).norm() < 1e-12);
      CHECK(c.intensity(x, y) == f.intensity(x + r.x, y + r.y));
    }
  CHECK_THROWS_AS(kintraj::flow::crop(f, {150, 0, 20, 10}), kintraj::invalid_argument);
}

TEST_CASE("solving in the motion region agrees with the full solve on the moving patch", "[flow]") {
  const auto [t, t1] = patch_scene(0.01);
  auto solver = kintraj::flow::make_solver(kintraj::flow::preset::realtime);
  kintraj::flow::pixel_rect r;
  const auto part = kintraj::flow::solve_in_motion_region(solver, t, t1, {}, &r);
  REQUIRE_FALSE(r.empty());
  // Outside the region: exactly zero motion.
  CHECK(part.vx(0, 0) == 0.f);
  CHECK(part.vz(159, 119) == 0.f);
  // On the patch centre both estimates find the 1 cm shift.
  const auto centre = t.camera.project({0.05, -0.02, 1.7});
  const int cx = static_cast<int>(std::lround(centre.x())), cy = static_cast<int>(std::lround(centre.y()));
  CHECK(part.vx(cx, cy) == Approx(0.01).margin(2e-3));
  CHECK(std::abs(part.vz(cx, cy)) < 2e-3);
  const auto full = solver.solve(t, t1);
  CHECK(std::abs(part.vx(cx, cy) - full.vx(cx, cy)) < 2e-3);
}

TEST_CASE("motion_region with a sensor model ignores depth noise that the absolute threshold takes for motion", "[flow]") {
  // A static wall at 3.5 m under twice the Kinect v1 noise (sigma_z = 4.0 cm, so frame
  // differences of sigma 5.7 cm): the absolute 3 cm threshold fires almost everywhere, the
  // noise-relative one (3.09 sqrt 2 sigma_z) on about 1e-3 of the pixels, which the opening removes.
  const int w = 160, h = 120;
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(w / 640.0);
  kintraj::sensor_noise noise;
  noise.scale = 2;
  std::mt19937 rng(21);
  std::normal_distribution<float> g(0.f, 1.f);
  auto frame = [&] {
    kintraj::rgbd_frame f;
    f.camera = cam;
    f.intensity = kintraj::image<float>(w, h, 0.5f);
    f.depth_m = kintraj::image<float>(w, h);
    for (float& z : f.depth_m.pixels()) z = 3.5f + static_cast<float>(noise.sigma_m(3.5)) * g(rng);
    return f;
  };
  const auto a = frame(), b = frame();
  kintraj::flow::motion_region_params p;
  CHECK(kintraj::flow::motion_region(a, b, p).width == w);
  p.noise = noise;
  CHECK(kintraj::flow::motion_region(a, b, p).empty());
  // A patch that moves 30 cm toward the camera is still found.
  auto c = b;
  for (int y = 40; y < 70; ++y)
    for (int x = 60; x < 100; ++x) c.depth_m(x, y) -= 0.3f;
  const auto r = kintraj::flow::motion_region(a, c, p);
  CHECK(r.x <= 60);
  CHECK(r.x + r.width >= 100);
  p.noise_z_score = 0;
  CHECK_THROWS_AS(p.validate(), kintraj::invalid_argument);
}

TEST_CASE("colour changes where the depth sensor sees nothing make no motion region and no error", "[flow]") {
  // A near-range camera: the moving patch has no depth reading (too close), the wall has.
  auto [t, t1] = patch_scene(0.02);
  for (auto* f : {&t, &t1})
    for (int y = 0; y < f->height(); ++y)
      for (int x = 0; x < f->width(); ++x)
        if (f->depth_m(x, y) < 1.8f) f->depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  CHECK(kintraj::flow::motion_region(t, t1).empty());
  auto solver = kintraj::flow::make_solver(kintraj::flow::preset::realtime);
  kintraj::scene_flow_field v;
  REQUIRE_NOTHROW(v = kintraj::flow::solve_in_motion_region(solver, t, t1));
  CHECK(v.vx(0, 0) == 0.f);  // the wall: static, with depth
  const auto centre = t.camera.project({0.05, -0.02, 1.7});
  CHECK_FALSE(v.valid(static_cast<int>(centre.x()), static_cast<int>(centre.y())));  // the patch: no depth, no estimate
  // A frame t without depth anywhere: nothing to solve, no error.
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) t.depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE_NOTHROW(v = kintraj::flow::solve_in_motion_region(solver, t, t1));
  CHECK_FALSE(v.valid(0, 0));
}
