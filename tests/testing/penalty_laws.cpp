#include "kintraj/testing/penalty_laws.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "kintraj/flow/charbonnier.hpp"

namespace {
// Deliberately broken models: each violates exactly one law.
struct shifted {  // rho(0) != 0
  double value(double s) const { return s + 1; }
  double weight(double) const { return 1; }
};
struct unnormalised {  // rho'(0) = 2
  double value(double s) const { return 2 * s; }
  double weight(double) const { return 2; }
};
struct increasing_weight {  // rho' grows: rho = s + s^2 / 2
  double value(double s) const { return s + s * s / 2; }
  double weight(double s) const { return 1 + s; }
};
struct wrong_derivative {  // weight is not value'
  double value(double s) const { return std::sqrt(1 + s) - 1; }
  double weight(double s) const { return 1 / (1 + s); }
};
}  // namespace

TEST_CASE("the penalty law checker accepts a valid penalty", "[testing]") {
  CHECK(kintraj::testing::check_penalty_laws<double>(kintraj::charbonnier<double>{0.1}, 100.0).ok);
}

TEST_CASE("the penalty law checker names each broken law", "[testing]") {
  using kintraj::testing::check_penalty_laws;
  const auto a = check_penalty_laws<double>(shifted{}, 10.0);
  CHECK_FALSE(a.ok);
  CHECK_THAT(a.message, Catch::Contains("rho(0)"));
  const auto b = check_penalty_laws<double>(unnormalised{}, 10.0);
  CHECK_FALSE(b.ok);
  CHECK_THAT(b.message, Catch::Contains("rho'(0)"));
  const auto c = check_penalty_laws<double>(increasing_weight{}, 10.0);
  CHECK_FALSE(c.ok);
  CHECK_THAT(c.message, Catch::Contains("increases"));
  const auto d = check_penalty_laws<double>(wrong_derivative{}, 10.0);
  CHECK_FALSE(d.ok);
  CHECK_THAT(d.message, Catch::Contains("2h"));
}
