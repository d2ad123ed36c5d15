#include "kintraj/flow/pyramid.hpp"

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"

using namespace kintraj;

TEST_CASE("build_pyramid halves the size per level and stops at min_width", "[flow]") {
  const auto s = test_scenes::textured_plane(160, 120, 1.5f, {0.f, 0.f, 0.f}, 0.f, 3);
  const auto levels = flow::build_pyramid(s.t, s.t1, {6, 0.5f, 15, 0.f});
  REQUIRE(levels.size() == 4);  // 160x120 ... 20x15; 10x8 is below 15
  for (std::size_t k = 0; k < levels.size(); ++k) {
    CHECK(levels[k].level == static_cast<int>(k));
    CHECK(levels[k].width() == 160 >> k);
    CHECK(levels[k].height() == 120 >> k);
  }
}

TEST_CASE("pyramid cameras keep a point's pixel consistent across levels", "[flow]") {
  const auto s = test_scenes::textured_plane(160, 120, 1.5f, {0.f, 0.f, 0.f}, 0.f, 3);
  const auto levels = flow::build_pyramid(s.t, s.t1, {3, 0.5f, 16, 0.f});
  const Eigen::Vector3f X(0.1f, -0.05f, 1.3f);
  const Eigen::Vector2f p0 = levels[0].camera.project(X);
  const Eigen::Vector2f p2 = levels[2].camera.project(X);
  CHECK(p2.x() == Approx((p0.x() + 0.5f) * 0.25f - 0.5f).epsilon(1e-5));
  CHECK(p2.y() == Approx((p0.y() + 0.5f) * 0.25f - 0.5f).epsilon(1e-5));
}

TEST_CASE("depth downsampling averages measured depths and keeps NaN = missing", "[flow]") {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  image<float> Z(4, 2, nan);
  Z(0, 0) = 1.f;  // block (0..1, 0..1): 1 of 4 measured -> missing
  Z(2, 0) = 2.f;  // block (2..3, 0..1): 3 of 4 measured -> their mean
  Z(3, 0) = 3.f;
  Z(2, 1) = 4.f;
  const auto c = flow::detail::downsample_depth(Z, 2, 1);
  CHECK(std::isnan(c(0, 0)));
  CHECK(c(1, 0) == Approx(3.f));
}

TEST_CASE("build_pyramid rejects mismatched frames and bad parameters", "[flow]") {
  const auto a = test_scenes::textured_plane(40, 30, 1.f, {0.f, 0.f, 0.f}, 0.f, 1);
  const auto b = test_scenes::textured_plane(30, 30, 1.f, {0.f, 0.f, 0.f}, 0.f, 1);
  CHECK_THROWS_AS(flow::build_pyramid(a.t, b.t, {}), invalid_argument);
  CHECK_THROWS_AS(flow::build_pyramid(a.t, a.t1, {0, 0.5f, 16, 0.f}), invalid_argument);
  CHECK_THROWS_AS(flow::build_pyramid(a.t, a.t1, {3, 1.5f, 16, 0.f}), invalid_argument);
}

TEST_CASE("every pyramid level is the downsampled level above, with its derivatives; presmoothing blurs level 0", "[flow]") {
  // 200x150 = 30,000 pixels: above omp_min_pixels_light, so the four chains run as parallel jobs.
  auto s = test_scenes::textured_plane(200, 150, 1.4f, {0.01f, 0.f, 0.02f}, 0.f, 5);
  s.t1.depth_m(7, 9) = std::numeric_limits<float>::quiet_NaN();  // a hole that must propagate
  auto same = [](const image<float>& a, const image<float>& b) {
    if (!a.same_size(b)) return false;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x)
        if (!(a(x, y) == b(x, y) || (std::isnan(a(x, y)) && std::isnan(b(x, y))))) return false;
    return true;
  };
  for (const float sigma : {0.f, 1.2f}) {
    const auto levels = flow::build_pyramid(s.t, s.t1, {4, 0.5f, 16, sigma});
    REQUIRE(levels.size() == 4);
    if (sigma > 0) {
      cv::Mat blurred;
      cv::GaussianBlur(as_mat(s.t.intensity), blurred, cv::Size(0, 0), sigma);
      CHECK(same(levels[0].I1, to_image<float>(blurred)));
      CHECK_FALSE(same(levels[0].I1, s.t.intensity));
    } else {
      CHECK(same(levels[0].I1, s.t.intensity));
      CHECK(same(levels[0].I2, s.t1.intensity));
    }
    CHECK(same(levels[0].Z1, s.t.depth_m));
    CHECK(same(levels[0].Z2, s.t1.depth_m));
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const auto& L = levels[k];
      if (k > 0) {
        const auto& F = levels[k - 1];
        CHECK(same(L.I1, flow::detail::downsample_intensity(F.I1, L.width(), L.height())));
        CHECK(same(L.I2, flow::detail::downsample_intensity(F.I2, L.width(), L.height())));
        CHECK(same(L.Z1, flow::detail::downsample_depth(F.Z1, L.width(), L.height())));
        CHECK(same(L.Z2, flow::detail::downsample_depth(F.Z2, L.width(), L.height())));
      }
      image<float> ix, iy, zx, zy;
      flow::detail::derivative_5pt(L.I2, ix, iy);
      flow::detail::derivative_central(L.Z2, zx, zy);
      CHECK(same(L.I2x, ix));
      CHECK(same(L.I2y, iy));
      CHECK(same(L.Z2x, zx));
      CHECK(same(L.Z2y, zy));
    }
    CHECK(std::isnan(levels[0].Z2x(8, 9)));  // next to the hole
  }
}

TEST_CASE("the derivative stencils never weigh their own pixel, at the border neither, and are exact on ramps", "[flow]") {
  // The law that keeps the linearised data terms unbiased under sensor noise: the derivative at
  // p does not depend on the value at p (a unit impulse at p gives 0 there), at every pixel
  // including the border rows and columns (docs/scene_flow.md, "Image borders").
  const int w = 7, h = 6;
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      image<float> delta(w, h, 0.f);
      delta(px, py) = 1.f;
      image<float> ix, iy, zx, zy;
      flow::detail::derivative_5pt(delta, ix, iy);
      flow::detail::derivative_central(delta, zx, zy);
      CAPTURE(px, py);
      CHECK(ix(px, py) == 0.f);
      CHECK(iy(px, py) == 0.f);
      CHECK(zx(px, py) == 0.f);
      CHECK(zy(px, py) == 0.f);
    }
  // A plane a x + b y + c: both stencils give (a, b) exactly away from the border row/column,
  // 0 across the border (the image reflected about it).
  image<float> ramp(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ramp(x, y) = 0.25f * x - 0.5f * y + 1.f;
  image<float> ix, iy, zx, zy;
  flow::detail::derivative_5pt(ramp, ix, iy);
  flow::detail::derivative_central(ramp, zx, zy);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      CAPTURE(x, y);
      const bool bx = x == 0 || x == w - 1, by = y == 0 || y == h - 1;
      CHECK(ix(x, y) == Approx(bx ? 0.f : 0.25f).margin(1e-6));
      CHECK(zx(x, y) == Approx(bx ? 0.f : 0.25f).margin(1e-6));
      CHECK(iy(x, y) == Approx(by ? 0.f : -0.5f).margin(1e-6));
      CHECK(zy(x, y) == Approx(by ? 0.f : -0.5f).margin(1e-6));
    }
}

TEST_CASE("limited_size shrinks by the smallest integer factor that fits max_width", "[flow]") {
  CHECK(flow::limited_size(640, 480, 320) == flow::frame_size{320, 240});
  CHECK(flow::limited_size(1280, 960, 320) == flow::frame_size{320, 240});  // factor 4
  CHECK(flow::limited_size(700, 525, 320) == flow::frame_size{233, 175});   // factor 3, rounded
  CHECK(flow::limited_size(641, 480, 320) == flow::frame_size{214, 160});   // 641 / 2 > 320: factor 3
  CHECK(flow::limited_size(320, 240, 320) == flow::frame_size{320, 240});   // no wider: kept
  CHECK(flow::limited_size(640, 480, 0) == flow::frame_size{640, 480});     // 0: no limit
  for (int w = 33; w < 2000; w += 37) {
    const auto s = flow::limited_size(w, 3 * w / 4 + 1, 100);
    CAPTURE(w);
    CHECK(s.width <= 100);
    int k = 1;  // the smallest integer factor with w / k <= 100, by search
    while (double(w) / k > 100) ++k;
    CHECK(s.width == std::lround(double(w) / k));
    CHECK(s.height == std::lround(double(3 * w / 4 + 1) / k));
  }
  CHECK_THROWS_AS(flow::limited_size(640, 480, -1), invalid_argument);
  CHECK_THROWS_AS(flow::limited_size(0, 480, 320), invalid_argument);
}

TEST_CASE("downscale of a frame: block means, NaN-aware depth, the camera of the new pixels", "[flow]") {
  auto s = test_scenes::textured_plane(40, 30, 1.3f, {0.f, 0.f, 0.f}, 0.f, 7);
  rgbd_frame f = s.t;
  f.timestamp_s = 2.5;
  f.colour = image<rgb8>(40, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) f.colour(x, y) = {std::uint8_t(4 * x), std::uint8_t(6 * y), std::uint8_t(100)};
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  f.depth_m(0, 0) = f.depth_m(1, 0) = f.depth_m(0, 1) = nan;  // block (0, 0): 1 of 4 measured
  f.depth_m(2, 0) = nan;                                      // block (1, 0): 3 of 4 measured
  const rgbd_frame d = flow::downscale(f, {20, 15});
  REQUIRE(d.width() == 20);
  REQUIRE(d.height() == 15);
  CHECK_NOTHROW(d.validate());
  CHECK(d.timestamp_s == 2.5);
  for (int y = 0; y < 15; ++y)
    for (int x = 0; x < 20; ++x) {
      const float m = (f.intensity(2 * x, 2 * y) + f.intensity(2 * x + 1, 2 * y) + f.intensity(2 * x, 2 * y + 1) +
                       f.intensity(2 * x + 1, 2 * y + 1)) / 4;
      CHECK(d.intensity(x, y) == Approx(m).margin(1e-6));
    }
  CHECK(std::isnan(d.depth_m(0, 0)));
  CHECK(d.depth_m(1, 0) == Approx((f.depth_m(3, 0) + f.depth_m(2, 1) + f.depth_m(3, 1)) / 3));
  CHECK(int(d.colour(3, 2).r) == Approx(4 * 6.5).margin(1));
  CHECK(int(d.colour(3, 2).g) == Approx(6 * 4.5).margin(1));
  // A 3-D point lands on the same place of the scene in both images: the new camera's pixel
  // is the old one's through the pixel-centre map u' = (u + 0.5) / 2 - 0.5.
  const Eigen::Vector3d X(0.07, -0.04, 1.3);
  const Eigen::Vector2d u = f.camera.project(X), v = d.camera.project(X);
  CHECK(v.x() == Approx((u.x() + 0.5) / 2 - 0.5));
  CHECK(v.y() == Approx((u.y() + 0.5) / 2 - 0.5));
  CHECK(d.camera.depth_scale == f.camera.depth_scale);
  CHECK_THROWS_AS(flow::downscale(rgbd_frame{}, {20, 15}), invalid_argument);
  CHECK_THROWS_AS(flow::downscale(f, {0, 15}), invalid_argument);
}

TEST_CASE("downscale of a scene flow keeps a uniform motion and its missing blocks", "[flow]") {
  scene_flow_field v(8, 6);
  v.vx.fill(0.01f);
  v.vy.fill(-0.02f);
  v.vz.fill(0.005f);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) v.set(x, y, {nan, nan, nan});  // block (0, 0): no estimate
  v.set(2, 0, {nan, nan, nan});                                // block (1, 0): 3 of 4
  const scene_flow_field d = flow::downscale(v, {4, 3});
  REQUIRE(d.width() == 4);
  REQUIRE(d.height() == 3);
  CHECK_FALSE(d.valid(0, 0));
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      if (x == 0 && y == 0) continue;
      CHECK(d.vx(x, y) == Approx(0.01f));  // metres per frame: no rescaling
      CHECK(d.vy(x, y) == Approx(-0.02f));
      CHECK(d.vz(x, y) == Approx(0.005f));
    }
  CHECK_THROWS_AS(flow::downscale(scene_flow_field{}, {4, 3}), invalid_argument);
}
