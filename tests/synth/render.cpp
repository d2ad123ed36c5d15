#include <kintraj/synth/render.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <Eigen/Geometry>

using namespace kintraj;
using namespace kintraj::synth;

namespace {
scene test_scene() {
  scene s;
  s.looks = {make_appearance({200, 100, 50}, 0.3f, 0.03, 1), make_appearance({90, 180, 90}, 0.2f, 0.05, 2)};
  primitive ball;  // ellipsoid
  ball.size = {0.2, 0.3, 0.25};
  ball.t = {0.1, -0.05, 1.5};
  ball.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  primitive rod;  // capsule
  rod.kind = shape_kind::capsule;
  rod.size = {0.05, 0.6, 0};
  rod.t = {-0.3, -0.3, 1.2};
  rod.R = Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, 0.1, 1).normalized()).toRotationMatrix();
  rod.look = 1;
  primitive wall;
  wall.kind = shape_kind::plane;
  wall.t = {0, 0, 3};
  wall.look = 1;
  s.parts = {ball, rod, wall};
  return s;
}
}  // namespace

TEST_CASE("ray casts hit spheres, capsules and planes at their analytic depth", "[synth]") {
  const auto cam = kinect_v1_camera<double>();
  primitive sphere;
  sphere.size = {0.5, 0.5, 0.5};
  sphere.t = {0, 0, 2};
  const ray_hit h = cast_ray({sphere}, cam, cam.cx, cam.cy);
  REQUIRE(h.valid());
  CHECK(h.depth_m == Approx(1.5));
  CHECK(h.normal.z() == Approx(-1));
  primitive cap;
  cap.kind = shape_kind::capsule;
  cap.size = {0.1, 1.0, 0};
  cap.R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // axis along +x
  cap.t = {-0.5, 0, 2};
  CHECK(cast_ray({cap}, cam, cam.cx, cam.cy).depth_m == Approx(1.9));  // the straight part
  // The end cap at x = +0.5: the ray through (0.5, 0, z) meets the cap's sphere at z = 1.9.
  const Eigen::Vector2d tip = cam.project({0.5, 0, 1.9});
  CHECK(cast_ray({cap}, cam, tip.x(), tip.y()).depth_m == Approx(1.9).margin(1e-6));
  CHECK_FALSE(cast_ray({cap}, cam, cam.project({0.65, 0, 1.9}).x(), cam.cy).valid());
  primitive wall;
  wall.kind = shape_kind::plane;
  wall.t = {0, 0, 3};
  CHECK(cast_ray({wall}, cam, 10, 400).depth_m == Approx(3));
}

TEST_CASE("hit points lie on the surface and are reported in the part's frame", "[synth]") {
  const scene s = test_scene();
  const auto cam = kinect_v1_camera<double>().scaled(0.25);
  int hits = 0;
  for (int y = 0; y < 120; y += 3)
    for (int x = 0; x < 160; x += 3) {
      const ray_hit h = cast_ray(s.parts, cam, x, y);
      REQUIRE(h.valid());
      const primitive& p = s.parts[static_cast<std::size_t>(h.part)];
      const Eigen::Vector3d X = p.to_camera(h.local);
      CHECK(X.z() == Approx(h.depth_m).margin(1e-9));
      CHECK((cam.project(X) - Eigen::Vector2d(x, y)).norm() < 1e-6);
      if (p.kind == shape_kind::ellipsoid) {
        CHECK(h.local.cwiseQuotient(p.size).squaredNorm() == Approx(1).margin(1e-9));
        ++hits;
      }
    }
  CHECK(hits > 20);
}

TEST_CASE("render agrees with cast_ray, with or without a cached background", "[synth]") {
  const scene s = test_scene();
  const auto cam = kinect_v1_camera<double>().scaled(0.25);
  render_buffers full, bg, composed;
  render(s, cam, 160, 120, full);
  const std::vector<bool> is_static{false, false, true};
  render(s, cam, 160, 120, bg, nullptr, &is_static);
  render(s, cam, 160, 120, composed, &bg, &is_static);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const ray_hit h = cast_ray(s.parts, cam, x, y);
      REQUIRE(full.part(x, y) == h.part);
      CHECK(full.depth(x, y) == Approx(h.depth_m).epsilon(1e-6));
      CHECK(bg.part(x, y) == 2);
      REQUIRE(composed.part(x, y) == full.part(x, y));
      CHECK(composed.depth(x, y) == full.depth(x, y));
      CHECK(composed.r(x, y) == full.r(x, y));
    }
}

TEST_CASE("a texture point keeps its colour when its part moves rigidly", "[synth]") {
  scene a = test_scene();
  a.diffuse = 0;  // shading off: only the texture remains
  a.ambient = 1;
  scene b = a;
  const Eigen::Matrix3d dR = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.parts[0].R = dR * a.parts[0].R;
  b.parts[0].t = a.parts[0].t + Eigen::Vector3d(0.05, 0.02, -0.1);
  const auto cam = kinect_v1_camera<double>().scaled(0.5);
  const Eigen::Vector2d c = cam.project(a.parts[0].t);
  const ray_hit ha = cast_ray(a.parts, cam, c.x(), c.y());
  REQUIRE(ha.part == 0);
  const Eigen::Vector3d Xb = b.parts[0].to_camera(ha.local);
  const Eigen::Vector2d ub = cam.project(Xb);
  const ray_hit hb = cast_ray(b.parts, cam, ub.x(), ub.y());
  REQUIRE(hb.part == 0);
  CHECK((hb.local - ha.local).norm() < 1e-6);
  CHECK((shade(a, cam, c.x(), c.y(), ha) - shade(b, cam, ub.x(), ub.y(), hb)).norm() < 1e-3);
}

TEST_CASE("render does not depend on the number of threads", "[synth]") {
  const scene s = test_scene();
  const auto cam = kinect_v1_camera<double>().scaled(0.5);
  render_buffers one, two;
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  render(s, cam, 320, 240, one);
  omp_set_num_threads(2);
  render(s, cam, 320, 240, two);
  omp_set_num_threads(before);
#else
  render(s, cam, 320, 240, one);
  render(s, cam, 320, 240, two);
#endif
  bool same = true;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      same &= one.depth(x, y) == two.depth(x, y) && one.r(x, y) == two.r(x, y) && one.part(x, y) == two.part(x, y);
  CHECK(same);
}

TEST_CASE("render rejects bad input", "[synth]") {
  scene s = test_scene();
  render_buffers out;
  CHECK_THROWS_AS(render(s, kinect_v1_camera<double>(), 0, 10, out), invalid_argument);
  s.parts[0].look = 7;
  CHECK_THROWS_AS(render(s, kinect_v1_camera<double>(), 10, 10, out), invalid_argument);
  CHECK_THROWS_AS(make_appearance({1, 1, 1}, 0.1f, 0.0, 1), invalid_argument);
}
