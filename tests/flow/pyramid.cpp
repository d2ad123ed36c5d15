#include "kintraj/flow/pyramid.hpp"

#include <cmath>
#include <limits>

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
