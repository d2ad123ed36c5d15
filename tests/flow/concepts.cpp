#include "kintraj/flow/concepts.hpp"

#include <catch2/catch.hpp>

#include "kintraj/flow/brightness_constancy.hpp"
#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/edge_aware_smoothness.hpp"
#include "kintraj/flow/huber.hpp"
#include "kintraj/flow/l2.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/lorentzian.hpp"

namespace {
struct no_weight {
  float value(float s) const { return s; }
};
struct term_without_penalty {
  static constexpr int residual_count = 1;
  float weight = 1;
  bool linearise(const kintraj::flow::level_data&, const kintraj::flow::pixel_state&,
                 kintraj::flow::linear_residual*) const {
    return false;
  }
};
}  // namespace

TEST_CASE("the concepts accept the models and reject incomplete types", "[flow]") {
  STATIC_REQUIRE(kintraj::Penalty<kintraj::huber<float>>);
  STATIC_REQUIRE_FALSE(kintraj::Penalty<no_weight>);
  STATIC_REQUIRE(kintraj::flow::DataTerm<kintraj::flow::brightness_constancy<kintraj::lorentzian<float>>>);
  STATIC_REQUIRE_FALSE(kintraj::flow::DataTerm<term_without_penalty>);
  STATIC_REQUIRE_FALSE(kintraj::flow::DataTerm<kintraj::flow::edge_aware_smoothness<>>);
  STATIC_REQUIRE(kintraj::flow::Regulariser<kintraj::flow::edge_aware_smoothness<kintraj::l2<float>>>);
  STATIC_REQUIRE_FALSE(kintraj::flow::Regulariser<kintraj::flow::brightness_constancy<>>);
}

TEST_CASE("is_convex_penalty_v marks exactly the convex penalties", "[flow]") {
  STATIC_REQUIRE(kintraj::is_convex_penalty_v<kintraj::l2<float>>);
  STATIC_REQUIRE(kintraj::is_convex_penalty_v<kintraj::huber<double>>);
  STATIC_REQUIRE(kintraj::is_convex_penalty_v<kintraj::charbonnier<float>>);
  STATIC_REQUIRE_FALSE(kintraj::is_convex_penalty_v<kintraj::lorentzian<float>>);
  STATIC_REQUIRE_FALSE(kintraj::is_convex_penalty_v<no_weight>);
}
