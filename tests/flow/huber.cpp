#include "kintraj/flow/huber.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "kintraj/testing/penalty_laws.hpp"

TEMPLATE_TEST_CASE("huber obeys the penalty laws", "[flow]", float, double) {
  for (const TestType delta : {TestType(1e-2), TestType(1), TestType(5)}) {
    const kintraj::huber<TestType> p{delta};
    const auto report = kintraj::testing::check_penalty_laws<TestType>(p, TestType(1e4) * delta * delta);
    INFO("delta = " << delta << ": " << report.message);
    CHECK(report.ok);
  }
}

TEMPLATE_TEST_CASE("huber is continuous at the kink and linear beyond it", "[flow]", float, double) {
  const kintraj::huber<TestType> p{TestType(0.5)};
  const TestType k = p.delta * p.delta;
  CHECK(p.value(k * (1 + TestType(1e-5))) == Approx(p.value(k)).epsilon(1e-4));
  CHECK(p.value(k) == Approx(k));
  // Beyond the kink rho grows as 2 delta |r|: doubling |r| adds 2 delta |r|.
  const TestType r = 3;
  CHECK(p.value(4 * r * r) - p.value(r * r) == Approx(2 * p.delta * r));
  STATIC_REQUIRE(kintraj::is_convex_penalty_v<kintraj::huber<TestType>>);
}
