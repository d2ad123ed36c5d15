#include "kintraj/flow/solver_parameters.hpp"

#include <catch2/catch.hpp>

using namespace kintraj;

TEST_CASE("presets round-trip through their names and validate", "[flow]") {
  for (const auto p : {flow::preset::fast, flow::preset::realtime, flow::preset::balanced, flow::preset::accurate}) {
    CHECK(flow::preset_from_string(flow::to_string(p)) == p);
    CHECK_NOTHROW(flow::parameters_for(p).validate());
  }
  CHECK_THROWS_WITH(flow::preset_from_string("fastest"), Catch::Contains("unknown preset 'fastest'"));
  // balanced is the default-constructed aggregate
  const flow::solver_parameters d;
  CHECK(flow::parameters_for(flow::preset::balanced).warps == d.warps);
  CHECK(flow::parameters_for(flow::preset::realtime).finest_level > 0);
  // realtime = fast plus a pyramid level and the SIFT term (for large motions)
  CHECK(flow::parameters_for(flow::preset::realtime).pyramid.max_levels == flow::parameters_for(flow::preset::fast).pyramid.max_levels + 1);
  CHECK(flow::parameters_for(flow::preset::realtime).sor_iterations == flow::parameters_for(flow::preset::fast).sor_iterations);
}

TEST_CASE("solver_parameters::validate names the bad field", "[flow]") {
  flow::solver_parameters p;
  p.warps = 0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("warps"));
  p = {};
  p.sor_relaxation = 2.f;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("sor_relaxation"));
  p = {};
  p.finest_level = p.pyramid.max_levels;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("finest_level"));
}
