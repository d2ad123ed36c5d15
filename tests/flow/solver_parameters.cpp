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
  // realtime starts from DIS and solves only the levels between the DIS level's neighbours
  const auto rt = flow::parameters_for(flow::preset::realtime);
  CHECK(rt.init == flow::initialisation::dis);
  CHECK(rt.coarsest_level >= rt.finest_level);
  CHECK(rt.coarsest_level < rt.pyramid.max_levels);
  CHECK(flow::parameters_for(flow::preset::balanced).init == flow::initialisation::zero);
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
  p = {};
  p.damping = -1e-3f;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("damping"));
}

TEST_CASE("solver_parameters::validate checks the level range and the DIS start", "[flow]") {
  flow::solver_parameters p;
  p.coarsest_level = p.pyramid.max_levels;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("coarsest_level"));
  p = {};
  p.coarsest_level = 0;  // below finest_level 1
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("coarsest_level"));
  p = {};
  p.coarsest_level = -2;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("coarsest_level"));
  p = {};
  p.dis_preset = 3;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("dis_preset"));
  p = {};
  p.dis_level = -1;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("dis_level"));
  p = {};
  p.coarsest_level = 2;
  p.init = flow::initialisation::dis;
  CHECK_NOTHROW(p.validate());
}
