#include "kintraj/flow/lorentzian.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "kintraj/testing/penalty_laws.hpp"

TEMPLATE_TEST_CASE("lorentzian obeys the penalty laws", "[flow]", float, double) {
  for (const TestType a : {TestType(1e-2), TestType(1), TestType(3)}) {
    const kintraj::lorentzian<TestType> p{a};
    const auto report = kintraj::testing::check_penalty_laws<TestType>(p, TestType(1e4) * a * a);
    INFO("a = " << a << ": " << report.message);
    CHECK(report.ok);
  }
}

TEMPLATE_TEST_CASE("lorentzian grows logarithmically, so outliers weigh little", "[flow]", float, double) {
  const kintraj::cauchy<TestType> p{TestType(1)};
  CHECK(p.value(TestType(std::exp(1.0) - 1)) == Approx(1));  // a^2 log(1 + s / a^2) = 1
  CHECK(p.weight(TestType(99)) == Approx(0.01));
  STATIC_REQUIRE_FALSE(kintraj::is_convex_penalty_v<kintraj::lorentzian<TestType>>);
}
