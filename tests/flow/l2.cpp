#include "kintraj/flow/l2.hpp"

#include <catch2/catch.hpp>

#include "kintraj/testing/penalty_laws.hpp"

TEMPLATE_TEST_CASE("l2 obeys the penalty laws and is the identity on s", "[flow]", float, double) {
  const kintraj::l2<TestType> p;
  const auto report = kintraj::testing::check_penalty_laws<TestType>(p, TestType(1e3));
  INFO(report.message);
  CHECK(report.ok);
  CHECK(p.value(TestType(2.5)) == TestType(2.5));
  CHECK(p.weight(TestType(1e6)) == TestType(1));
  STATIC_REQUIRE(kintraj::is_convex_penalty_v<kintraj::l2<TestType>>);
}
