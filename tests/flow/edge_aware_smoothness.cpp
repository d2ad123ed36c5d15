#include "kintraj/flow/edge_aware_smoothness.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "flow/levels.hpp"
#include "kintraj/testing/penalty_laws.hpp"

using namespace kintraj;

TEST_CASE("edge_aware_smoothness weight is exp(-alpha |grad Z|): 1 on flat depth, small at a depth edge", "[flow]") {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  const auto L = test_levels::make_level(
      40, 30, [](int, int) { return 0.5f; },
      [](int x, int y) { return y == 25 ? nan : (x < 20 ? 1.f : 1.5f) + 0.002f * y; }, [](int, int) { return 0.5f; },
      [](int, int) { return 1.f; });
  const flow::edge_aware_smoothness<> r{{1e-3f}, 1.f, 10.f};
  // Slope 0.002 m/px in y only: omega = exp(-10 * 0.002).
  CHECK(r.edge_weight(L, 5, 10) == Approx(std::exp(-0.02f)).epsilon(1e-4));
  // At the 0.5 m step, |grad Z| ~ 0.25 m/px (central differences).
  CHECK(r.edge_weight(L, 19, 10) < 0.1f);
  CHECK(r.edge_weight(L, 19, 10) == Approx(std::exp(-10.f * std::hypot(0.25f, 0.002f))).epsilon(1e-3));
  // Next to a missing depth the weight is 1 (no edge information).
  CHECK(r.edge_weight(L, 5, 24) == 1.f);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const float w = r.edge_weight(L, x, y);
      CHECK((w > 0.f && w <= 1.f));
    }
}

TEST_CASE("edge_aware_smoothness accepts any penalty that obeys the laws", "[flow]") {
  const flow::edge_aware_smoothness<charbonnier<float>> r;
  CHECK(testing::check_penalty_laws<float>(r.penalty, 1.f).ok);
}
