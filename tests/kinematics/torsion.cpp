#include "kintraj/kinematics/torsion.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"

using namespace kintraj::kinematics;
using namespace kintraj::testing_support;

TEST_CASE("torsion of a helix is c over r squared plus c squared, at second order", "[kinematics]") {
  for (double c : {0.03, -0.05}) {
    const double r = 0.1, tau = c / (r * r + c * c);
    double prev = 0;
    for (double h : {0.02, 0.01, 0.005, 0.0025}) {
      const auto p = helix(r, c, h, 4).points;
      const double err = std::abs(*boutin_torsion(p[0], p[1], p[2], p[3], 0.0) - tau);
      if (prev > 0) CHECK(std::log2(prev / err) == Approx(2.0).margin(0.05));
      prev = err;
    }
    const auto s = torsion{0.0, 0.002, 1e-6}(helix(r, c, 0.0005, 2000));
    REQUIRE(s.values.size() > 100);
    CHECK(s.invalid == 0);
    for (double t : s.values) CHECK(t == Approx(tau).epsilon(5e-3));
  }
}

TEST_CASE("averaging forward and backward raises Boutin's estimator from first to second order", "[kinematics]") {
  // twisted cubic (t, t^2, t^3): tau(t) = 3 / (9 t^4 + 9 t^2 + 1), sampled at equal arc length
  auto P = [](double t) { return Eigen::Vector3d(t, t * t, t * t * t); };
  auto tau = [](double t) { return 3 / (9 * t * t * t * t + 9 * t * t + 1); };
  auto advance = [](double t, double s) {  // parameter after arc length s from t (midpoint rule, fine steps)
    const double dt = 1e-6;
    for (double acc = 0; acc < s; t += dt) acc += std::sqrt(1 + 4 * (t + dt / 2) * (t + dt / 2) + 9 * std::pow(t + dt / 2, 4)) * dt;
    return t;
  };
  const double t0 = 0.3;
  double prev1 = 0, prev2 = 0;
  for (double h : {0.04, 0.02, 0.01}) {
    const double t1 = advance(t0, h), t2 = advance(t1, h), t3 = advance(t2, h), tm = advance(t0, 1.5 * h);
    const double e1 = std::abs(*boutin_torsion_one_sided(P(t0), P(t1), P(t2), P(t3), 0.0) - tau(tm));
    const double e2 = std::abs(*boutin_torsion(P(t0), P(t1), P(t2), P(t3), 0.0) - tau(tm));
    if (prev1 > 0) {
      CHECK(std::log2(prev1 / e1) == Approx(1.0).margin(0.15));
      CHECK(std::log2(prev2 / e2) == Approx(2.0).margin(0.15));
    }
    prev1 = e1, prev2 = e2;
  }
}

TEST_CASE("a planar curve has zero torsion and collinear points have none", "[kinematics]") {
  for (double t : torsion{0.0, 0.005, 1e-6}(circle(0.1, 0.02, 300)).values) CHECK(t == Approx(0).margin(1e-8));
  kintraj::trajectory line;
  for (int i = 0; i < 40; ++i) line.points.emplace_back(0.01 * i, 0.005 * i, 2);
  const auto s = torsion{}(line);
  CHECK(s.values.empty());
  CHECK(s.invalid > 30);
  const Eigen::Vector3d a(0, 0, 1), b(0.01, 0, 1), c(0.02, 1e-7, 1), d(0.03, 0, 1.01);
  CHECK_FALSE(boutin_torsion(a, b, c, d, 1e-5).has_value());
}

TEST_CASE("torsion ignores rigid motion, flips under a mirror and scales by 1 over s", "[kinematics]") {
  const auto w = wiggle(21, 200);
  const torsion f{1.5, 0.01, 1e-5};
  const auto a = f(w), b = f(rigidly_moved(w, 6));
  auto m = w;
  for (auto& p : m.points) p.x() = -p.x();
  const auto mirrored = f(m);
  const auto c = torsion{f.smoothing_sigma_frames, 3 * f.step_m, 3 * f.min_height_m}(scaled(w, 3.0));
  REQUIRE(a.values.size() > 10);
  REQUIRE(a.values.size() == b.values.size());
  REQUIRE(a.values.size() == c.values.size());
  REQUIRE(a.values.size() == mirrored.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    CHECK(b.values[i] == Approx(a.values[i]).epsilon(1e-6).margin(1e-9));
    CHECK(mirrored.values[i] == Approx(-a.values[i]).epsilon(1e-6).margin(1e-9));
    CHECK(c.values[i] == Approx(a.values[i] / 3).epsilon(1e-6).margin(1e-9));
  }
}
