#include "kintraj/kinematics/speed.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"

using namespace kintraj::kinematics;
using namespace kintraj::testing_support;

TEST_CASE("speed of uniform circular motion is the chord length times the frame rate", "[kinematics]") {
  const auto c = circle(0.2, 0.05, 50);
  for (double fps : {15.0, 30.0}) {
    const auto s = speed{fps, 0.0}(c);
    REQUIRE(s.values.size() == 49);
    for (double v : s.values) CHECK(v == Approx(fps * 2 * 0.2 * std::sin(0.025)).epsilon(1e-12));
  }
}

TEST_CASE("speed scales with the trajectory and ignores rigid motion", "[kinematics]") {
  const auto w = wiggle(5);
  const speed f{};
  const auto a = f(w), b = f(rigidly_moved(w, 9)), c = f(scaled(w, 3.0));
  REQUIRE(a.values.size() == b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    CHECK(b.values[i] == Approx(a.values[i]).epsilon(1e-9));
    CHECK(c.values[i] == Approx(3 * a.values[i]).epsilon(1e-9));
  }
}
