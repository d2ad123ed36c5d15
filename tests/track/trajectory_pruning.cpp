#include "kintraj/track/trajectory_pruning.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "track/steps.hpp"

using namespace kintraj;
using namespace kintraj::track;
using kintraj::testing_support::good_step;

namespace {
trajectory helix(int n, double radius_m, double pitch_m) {
  trajectory t;
  for (int i = 0; i < n; ++i) {
    const double a = 0.2 * i;
    t.points.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a), 1.5 + pitch_m * a);
  }
  return t;
}

}  // namespace

TEST_CASE("trajectory_pruning judges the same after any rigid motion of the points", "[track]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const trajectory_pruning p;
  std::vector<trajectory> cases = {helix(16, 0.05, 0.01), helix(16, 0.002, 0.0), helix(10, 0.05, 0.01),
                                   helix(16, 0.3, 0.0)};
  trajectory jump = helix(16, 0.05, 0.0);
  for (std::size_t i = 8; i < jump.points.size(); ++i) jump.points[i].x() += 0.3;
  cases.push_back(jump);
  for (const auto& t : cases) {
    const verdict v = p.judge(t);
    for (int k = 0; k < 10; ++k) {
      const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
      const Eigen::Vector3d shift(u(rng), u(rng), u(rng));
      trajectory moved = t;
      for (auto& q : moved.points) q = R * q + shift;
      CHECK(p.judge(moved) == v);
    }
  }
  CHECK(p.judge(cases[0]) == verdict::accepted);
  CHECK(p.judge(cases[1]) == verdict::static_track);
  CHECK(p.judge(cases[2]) == verdict::too_short);
  CHECK(p.judge(cases[4]) == verdict::erratic);
}

TEST_CASE("trajectory_pruning never accepts a trajectory that does not move", "[track]") {
  trajectory_pruning p;
  for (const double spread : {0.01, 0.0}) {
    p.min_spread_m = spread;
    for (const int n : {2, 4, 16, 40}) {
      trajectory t;
      t.points.assign(static_cast<std::size_t>(n), Eigen::Vector3d(0.1, -0.2, 1.3));
      p.length = 0;
      CHECK(p.judge(t) != verdict::accepted);
      p.length = n - 1;
      CHECK(p.judge(t) != verdict::accepted);
    }
  }
}

TEST_CASE("trajectory_pruning finds a step above 70 percent of the path or above the step limit erratic", "[track]") {
  const trajectory_pruning p;
  trajectory t;
  for (int i = 0; i < 16; ++i) t.points.emplace_back(0.004 * i, 0, 2);  // 60 mm path in 15 steps
  REQUIRE(p.judge(t) == verdict::accepted);
  trajectory spike = t;
  for (std::size_t i = 8; i < spike.points.size(); ++i) spike.points[i].y() += 0.14;  // 140 of 196 mm
  CHECK(p.judge(spike) == verdict::erratic);
  trajectory big = t;
  for (std::size_t i = 0; i < big.points.size(); ++i) big.points[i].x() = 0.16 * static_cast<double>(i);
  CHECK(p.judge(big) == verdict::erratic);  // every step 160 mm > max_step_m
  trajectory_pruning loose = p;
  loose.max_step_m = 1.0;
  CHECK(loose.judge(big) == verdict::accepted);
}

TEST_CASE("trajectory_pruning uses L as the minimum length when bounded, three steps when not", "[track]") {
  trajectory_pruning p;
  CHECK(p.max_steps() == 15);
  CHECK(p.min_steps() == 15);
  p.length = 0;
  CHECK(p.max_steps() == 0);
  CHECK(p.min_steps() == 3);
  p.min_length = 5;
  CHECK(p.min_steps() == 5);
  const trajectory t = helix(5, 0.05, 0.01);  // 4 steps
  CHECK(p.judge(t) == verdict::too_short);
  CHECK(p.judge(trajectory{}) == verdict::too_short);
}

TEST_CASE("trajectory_pruning stops a step outside, without depth, at a depth jump or a failed round trip", "[track]") {
  const trajectory_pruning p;
  track_step s = good_step();
  CHECK(p.check(s) == stop_reason::none);
  s.inside = false;
  CHECK(p.check(s) == stop_reason::left_image);
  s = good_step();
  s.observed_depth_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(p.check(s) == stop_reason::missing_depth);
  s = good_step();
  s.observed_depth_m = 2.01 - 0.061;  // 3 % of 2.01 m is 60 mm
  CHECK(p.check(s) == stop_reason::occluded);
  s.observed_depth_m = 2.01 - 0.059;
  CHECK(p.check(s) == stop_reason::none);
  s = good_step();
  s.fb_error_m = 0.011;
  CHECK(p.check(s) == stop_reason::inconsistent);
  s.fb_error_m = 0.009;
  CHECK(p.check(s) == stop_reason::none);
}

TEST_CASE("trajectory_pruning validate rejects negative and NaN thresholds", "[track]") {
  trajectory_pruning p;
  CHECK_NOTHROW(p.validate());
  p.min_spread_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(p.validate(), invalid_argument);
  p = {};
  p.length = -1;
  CHECK_THROWS_AS(p.validate(), invalid_argument);
}

TEST_CASE("trajectory_pruning applies the 70 percent rule only from three steps on", "[track]") {
  trajectory_pruning p;
  p.length = 1;
  trajectory one;
  one.points = {Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(-0.1, 0, 2)};
  CHECK(p.judge(one) == verdict::accepted);  // its single step is all of its length
  p.length = 3;
  trajectory three;
  three.points = {Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0.005, 0, 2), Eigen::Vector3d(0.105, 0, 2),
                  Eigen::Vector3d(0.11, 0, 2)};
  CHECK(p.judge(three) == verdict::erratic);  // 100 of 110 mm in one step
}
