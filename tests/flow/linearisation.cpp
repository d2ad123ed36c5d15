#include "kintraj/flow/linearisation.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "flow/levels.hpp"

using namespace kintraj;

TEST_CASE("make_pixel_state: the warp is the projection of the moved point and J_w_v its derivative", "[flow]") {
  const auto L = test_levels::make_level(
      40, 30, [](int, int) { return 0.5f; }, [](int x, int) { return x == 3 ? std::numeric_limits<float>::quiet_NaN() : 2.f; },
      [](int, int) { return 0.5f; }, [](int, int) { return 2.f; });
  flow::pixel_state px;
  const Eigen::Vector3f v(0.05f, -0.02f, 0.1f);
  REQUIRE(flow::make_pixel_state(L, 12, 9, v, px));
  CHECK((px.X - L.camera.back_project(12.f, 9.f, 2.f)).norm() < 1e-6f);
  CHECK((px.w - L.camera.project(px.X + v)).norm() < 1e-5f);
  const float h = 1e-3f;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3f d = Eigen::Vector3f::Zero();
    d[i] = h;
    const Eigen::Vector2f num = (L.camera.project(px.P + d) - L.camera.project(px.P - d)) / (2 * h);
    CHECK((px.J_w_v.col(i) - num).norm() <= 1e-3f * num.norm() + 1e-3f);
  }
  CHECK_FALSE(flow::make_pixel_state(L, 3, 9, v, px));                            // no depth
  CHECK_FALSE(flow::make_pixel_state(L, 12, 9, Eigen::Vector3f(0, 0, -2.f), px));  // behind the camera
}
