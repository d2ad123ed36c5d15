#include "kintraj/kinematics/statistics.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"
#include "kintraj/kinematics/speed.hpp"
#include "kintraj/kinematics/torsion.hpp"

using namespace kintraj::kinematics;

TEST_CASE("statistics are the mean and population standard deviation of the valid samples", "[kinematics]") {
  kintraj::trajectory t;  // speeds 0.3, 0.6, 0.9 m/s at 30 fps
  t.points = {{0, 0, 2}, {0.01, 0, 2}, {0.03, 0, 2}, {0.06, 0, 2}};
  const auto s = statistics<speed>{speed{30, 0.0}}(t);
  CHECK(s(0) == Approx(0.6));
  CHECK(s(1) == Approx(std::sqrt(0.06)));
  const auto c = statistics<speed>{speed{30, 0.0}, 2.0}(t);
  const double y[] = {std::log1p(0.6), std::log1p(1.2), std::log1p(1.8)};
  CHECK(c(0) == Approx((y[0] + y[1] + y[2]) / 3));
}

TEST_CASE("statistics of a series with no valid sample are zero", "[kinematics]") {
  kintraj::trajectory line;
  for (int i = 0; i < 20; ++i) line.points.emplace_back(0.01 * i, 0, 2);
  const Eigen::Vector2d s = statistics<torsion>{}(line);
  CHECK(s.isZero());
}

TEST_CASE("log compression is odd, monotone and linear near zero", "[kinematics]") {
  for (double x : {0.0, 1e-6, 0.5, 30.0, 1e4}) {
    CHECK(log_compress(-x, 0.01) == -log_compress(x, 0.01));
    CHECK(log_compress(x * 1.1 + 1e-9, 0.01) > log_compress(x, 0.01));
  }
  CHECK(log_compress(1e-6, 2.0) == Approx(2e-6).epsilon(1e-5));
}
