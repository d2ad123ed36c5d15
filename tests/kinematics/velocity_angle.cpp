#include "kintraj/kinematics/velocity_angle.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"

using namespace kintraj::kinematics;
using namespace kintraj::testing_support;

TEST_CASE("velocity angle of uniform circular motion is the angular step", "[kinematics]") {
  for (double dtheta : {0.01, 0.3, 2.5}) {
    const auto s = velocity_angle{30, 0.0, 0.0}(circle(0.2, dtheta, 30));
    REQUIRE(s.values.size() == 28);
    for (double a : s.values) CHECK(a == Approx(dtheta).epsilon(1e-9));
  }
}

TEST_CASE("velocity angle is zero on a line, pi on a reversal, invalid when still", "[kinematics]") {
  kintraj::trajectory t;
  for (int i = 0; i < 10; ++i) t.points.emplace_back(0.01 * i, 0, 2);
  for (double a : velocity_angle{30, 0.0, 0.0}(t).values) CHECK(a == Approx(0).margin(1e-12));
  kintraj::trajectory back;
  back.points = {{0, 0, 2}, {0.1, 0, 2}, {0, 0, 2}};
  CHECK(velocity_angle{30, 0.0, 0.0}(back).values.at(0) == Approx(M_PI));
  kintraj::trajectory still;
  still.points.assign(8, Eigen::Vector3d(0, 0, 2));
  const auto s = velocity_angle{}(still);
  CHECK(s.values.empty());
  CHECK(s.invalid == 6);
}

TEST_CASE("velocity angle ignores rigid motion", "[kinematics]") {
  const auto w = wiggle(11);
  const auto a = velocity_angle{}(w), b = velocity_angle{}(rigidly_moved(w, 2));
  REQUIRE(a.values.size() == b.values.size());
  CHECK(a.invalid == b.invalid);
  for (std::size_t i = 0; i < a.values.size(); ++i) CHECK(b.values[i] == Approx(a.values[i]).epsilon(1e-9).margin(1e-12));
}
