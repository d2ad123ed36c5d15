#include "kintraj/flow/charbonnier.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "kintraj/testing/penalty_laws.hpp"

TEMPLATE_TEST_CASE("charbonnier obeys the penalty laws", "[flow]", float, double) {
  for (const TestType eps : {TestType(1e-3), TestType(0.1), TestType(2)}) {
    const kintraj::charbonnier<TestType> p{eps};
    const auto report = kintraj::testing::check_penalty_laws<TestType>(p, TestType(1e4) * eps * eps);
    INFO("eps = " << eps << ": " << report.message);
    CHECK(report.ok);
  }
}

TEMPLATE_TEST_CASE("charbonnier is a smooth L1 of slope 2 eps far from zero", "[flow]", float, double) {
  const kintraj::charbonnier<TestType> p{TestType(0.01)};
  const TestType r = 10;  // |r| = 1000 eps
  CHECK(p.value(r * r) == Approx(2 * p.eps * r).epsilon(2e-3));
  CHECK(p.value(TestType(1e-8)) == Approx(1e-8).epsilon(1e-3));  // quadratic core: rho(s) ~ s
  STATIC_REQUIRE(kintraj::is_convex_penalty_v<kintraj::charbonnier<TestType>>);
}
