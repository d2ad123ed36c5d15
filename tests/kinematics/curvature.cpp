#include "kintraj/kinematics/curvature.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"

using namespace kintraj::kinematics;
using namespace kintraj::testing_support;

TEST_CASE("three points of a circle give its exact curvature", "[kinematics]") {
  for (double r : {0.05, 0.3, 2.0}) {
    const auto c = circle(r, 0.37, 3).points;
    CHECK(circle_curvature(c[0], c[1], c[2]) == Approx(1 / r).epsilon(1e-10));
  }
}

TEST_CASE("curvature of a circle trajectory is 1 over its radius", "[kinematics]") {
  const auto s = curvature{0.0, 0.004}(circle(0.1, 0.01, 600));
  REQUIRE(s.values.size() > 100);
  for (double k : s.values) CHECK(k == Approx(10.0).epsilon(2e-3));
}

TEST_CASE("curvature of a helix converges at second order in the step", "[kinematics]") {
  const double r = 0.1, c = 0.03, kappa = r / (r * r + c * c);
  double prev = 0;
  for (double h : {0.02, 0.01, 0.005, 0.0025}) {
    const auto p = helix(r, c, h, 3).points;
    const double err = std::abs(circle_curvature(p[0], p[1], p[2]) - kappa);
    if (prev > 0) CHECK(std::log2(prev / err) == Approx(2.0).margin(0.05));
    prev = err;
  }
}

TEST_CASE("collinear points have zero curvature", "[kinematics]") {
  kintraj::trajectory t;
  for (int i = 0; i < 30; ++i) t.points.emplace_back(0.01 * i, 0.02 * i, 2 - 0.01 * i);
  for (double k : curvature{}(t).values) CHECK(k == Approx(0).margin(1e-9));
  CHECK(circle_curvature(t.points[0], t.points[0], t.points[1]) == 0);
}

TEST_CASE("curvature ignores rigid motion and scales by 1 over s", "[kinematics]") {
  const auto w = wiggle(7, 120);
  const curvature f{};
  const auto a = f(w), b = f(rigidly_moved(w, 4)), c = curvature{f.smoothing_sigma_frames, 2.5 * f.step_m}(scaled(w, 2.5));
  REQUIRE(a.values.size() == b.values.size());
  REQUIRE(a.values.size() == c.values.size());
  REQUIRE(a.values.size() > 10);
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    CHECK(b.values[i] == Approx(a.values[i]).epsilon(1e-7).margin(1e-6));
    CHECK(c.values[i] == Approx(a.values[i] / 2.5).epsilon(1e-7).margin(1e-6));
  }
}
