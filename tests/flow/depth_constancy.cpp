#include "kintraj/flow/depth_constancy.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "flow/levels.hpp"

using namespace kintraj;

TEST_CASE("depth_constancy residual is Z2 at the warp minus the moved point's depth", "[flow]") {
  const auto L = test_levels::make_level(
      40, 30, [](int, int) { return 0.5f; }, [](int x, int) { return 1.f + 0.01f * x; },
      [](int, int) { return 0.5f; }, [](int x, int y) { return 1.1f + 0.01f * x + 0.002f * y; });
  const flow::depth_constancy<> term;
  flow::pixel_state px;
  const Eigen::Vector3f v(0.01f, 0.02f, 0.03f);
  REQUIRE(flow::make_pixel_state(L, 20, 15, v, px));
  flow::linear_residual r[1];
  REQUIRE(term.linearise(L, px, r));
  const float Z2 = 1.1f + 0.01f * px.w.x() + 0.002f * px.w.y();
  CHECK(r[0].r == Approx(Z2 - (L.Z1(20, 15) + v.z())).margin(1e-5));
}

TEST_CASE("depth_constancy derivative matches central differences on a depth ramp", "[flow]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-0.03f, 0.03f);
  const auto L = test_levels::make_level(
      48, 40, [](int, int) { return 0.5f; }, [](int x, int y) { return 1.5f + 0.004f * x - 0.002f * y; },
      [](int, int) { return 0.5f; }, [](int x, int y) { return 1.4f + 0.006f * x + 0.003f * y; });
  const flow::depth_constancy<> term;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3f v(U(rng), U(rng), U(rng));
    flow::pixel_state px;
    REQUIRE(flow::make_pixel_state(L, 25, 18, v, px));
    flow::linear_residual r[1];
    REQUIRE(term.linearise(L, px, r));
    const Eigen::RowVector3f Jn = test_levels::numeric_jacobian(term, L, 25, 18, v, 0, 1e-3f);
    INFO("analytic " << r[0].J_r_v << " numeric " << Jn);
    CHECK((r[0].J_r_v - Jn).norm() <= 2e-3f * Jn.norm() + 1e-4f);
    CHECK(r[0].J_r_v.z() < 0);  // the -1 from -(Z_t + vz) dominates on a gentle slope
  }
}

TEST_CASE("depth_constancy is off where either depth is missing", "[flow]") {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  const auto L = test_levels::make_level(
      40, 30, [](int, int) { return 0.5f; }, [](int x, int) { return x == 5 ? nan : 1.f; },
      [](int, int) { return 0.5f; }, [](int x, int) { return x >= 30 ? nan : 1.f; });
  const flow::depth_constancy<> term;
  flow::pixel_state px;
  flow::linear_residual r[1];
  CHECK_FALSE(flow::make_pixel_state(L, 5, 10, Eigen::Vector3f::Zero(), px));  // no Z_t: no pixel state at all
  REQUIRE(flow::make_pixel_state(L, 31, 10, Eigen::Vector3f::Zero(), px));
  CHECK_FALSE(term.linearise(L, px, r));  // no Z_{t+1} at the warp
  REQUIRE(flow::make_pixel_state(L, 10, 10, Eigen::Vector3f::Zero(), px));
  CHECK(term.linearise(L, px, r));
  CHECK(r[0].r == Approx(0).margin(1e-6));
}

TEST_CASE("depth_constancy with max_slope is off across a depth edge and on along a slanted surface", "[flow]") {
  // Z2 jumps from 1 m to 2 m at x = 20 (slant tangent f dZ / (2 Z) = 100 * 0.5 / 1.5 ~ 33 at
  // the edge); elsewhere a ramp of 0.01 m per pixel (tangent 100 * 0.01 / 1 = 1).
  const auto L = test_levels::make_level(
      40, 30, [](int, int) { return 0.5f; }, [](int x, int) { return 1.f + 0.01f * x; },
      [](int, int) { return 0.5f; }, [](int x, int) { return (x < 20 ? 1.f : 2.f) + 0.01f * x; });
  flow::depth_constancy<> term;
  term.max_slope = 3.f;
  flow::pixel_state px;
  flow::linear_residual r[1];
  REQUIRE(flow::make_pixel_state(L, 20, 10, Eigen::Vector3f::Zero(), px));
  CHECK_FALSE(term.linearise(L, px, r));
  REQUIRE(flow::make_pixel_state(L, 10, 10, Eigen::Vector3f::Zero(), px));
  CHECK(term.linearise(L, px, r));
  term.max_slope = 0.f;  // off: the edge pixel is linearised as before
  REQUIRE(flow::make_pixel_state(L, 20, 10, Eigen::Vector3f::Zero(), px));
  CHECK(term.linearise(L, px, r));
}
