#include "kintraj/flow/brightness_constancy.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "flow/levels.hpp"

using namespace kintraj;

TEST_CASE("brightness_constancy residual is I2 at the warp minus I1", "[flow]") {
  const auto L = test_levels::make_level(
      40, 30, [](int x, int y) { return 0.01f * x + 0.02f * y; }, [](int, int) { return 2.f; },
      [](int x, int y) { return 0.3f + 0.01f * x - 0.005f * y; }, [](int, int) { return 2.f; });
  const flow::brightness_constancy<> term;
  flow::pixel_state px;
  REQUIRE(flow::make_pixel_state(L, 20, 15, Eigen::Vector3f(0.02f, -0.01f, 0.f), px));
  flow::linear_residual r[1];
  REQUIRE(term.linearise(L, px, r));
  const float I2 = 0.3f + 0.01f * px.w.x() - 0.005f * px.w.y();
  CHECK(r[0].r == Approx(I2 - (0.01f * 20 + 0.02f * 15)).margin(1e-5));
  // Out of the image: the term is off.
  REQUIRE(flow::make_pixel_state(L, 39, 15, Eigen::Vector3f(0.5f, 0.f, 0.f), px));
  CHECK_FALSE(term.linearise(L, px, r));
}

TEST_CASE("brightness_constancy derivative matches central differences", "[flow]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(-0.02f, 0.02f);
  const flow::brightness_constancy<> term;
  SECTION("exactly on an intensity ramp, where bilinear sampling is exact") {
    const auto L = test_levels::make_level(
        48, 40, [](int, int) { return 0.5f; }, [](int x, int y) { return 1.2f + 0.01f * x + 0.004f * y; },
        [](int x, int y) { return 0.2f + 0.012f * x - 0.007f * y; }, [](int, int) { return 1.5f; });
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3f v(U(rng), U(rng), U(rng));
      flow::pixel_state px;
      REQUIRE(flow::make_pixel_state(L, 24, 20, v, px));
      flow::linear_residual r[1];
      REQUIRE(term.linearise(L, px, r));
      const Eigen::RowVector3f Jn = test_levels::numeric_jacobian(term, L, 24, 20, v, 0, 1e-3f);
      INFO("analytic " << r[0].J_r_v << " numeric " << Jn);
      CHECK((r[0].J_r_v - Jn).norm() <= 2e-3f * Jn.norm() + 1e-4f);
    }
  }
  SECTION("approximately on a smooth texture") {
    const auto tex = [](int x, int y) { return 0.5f + 0.2f * std::sin(0.21f * x + 0.1f) * std::cos(0.17f * y); };
    const auto L = test_levels::make_level(
        64, 48, tex, [](int, int) { return 1.5f; }, tex, [](int, int) { return 1.5f; });
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Vector3f v(U(rng), U(rng), U(rng));
      flow::pixel_state px;
      REQUIRE(flow::make_pixel_state(L, 30, 22, v, px));
      flow::linear_residual r[1];
      REQUIRE(term.linearise(L, px, r));
      // A step of a few pixels averages the piecewise-linear interpolant.
      const Eigen::RowVector3f Jn = test_levels::numeric_jacobian(term, L, 30, 22, v, 0, 2e-2f);
      INFO("analytic " << r[0].J_r_v << " numeric " << Jn);
      CHECK((r[0].J_r_v - Jn).norm() <= 0.1f * Jn.norm() + 0.05f);
    }
  }
}
