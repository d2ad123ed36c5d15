#include "kintraj/flow/geman_mcclure.hpp"

#include <catch2/catch.hpp>

#include "kintraj/testing/penalty_laws.hpp"

TEMPLATE_TEST_CASE("geman_mcclure obeys the penalty laws", "[flow]", float, double) {
  for (const TestType a : {TestType(1e-2), TestType(1), TestType(3)}) {
    const kintraj::geman_mcclure<TestType> p{a};
    const auto report = kintraj::testing::check_penalty_laws<TestType>(p, TestType(1e4) * a * a);
    INFO("a = " << a << ": " << report.message);
    CHECK(report.ok);
  }
}

TEMPLATE_TEST_CASE("geman_mcclure is bounded by a squared", "[flow]", float, double) {
  const kintraj::geman_mcclure<TestType> p{TestType(2)};
  CHECK(p.value(TestType(1e4)) < p.a * p.a);
  CHECK(p.value(TestType(1e8)) == Approx(p.a * p.a).epsilon(1e-6));
  CHECK(p.value(p.a * p.a) == Approx(p.a * p.a / 2));
  STATIC_REQUIRE_FALSE(kintraj::is_convex_penalty_v<kintraj::geman_mcclure<TestType>>);
}
