#include "kintraj/flow/estimate_scene_flow.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"

using namespace kintraj;

TEST_CASE("estimate_scene_flow recovers a translating textured plane with every preset", "[flow]") {
  const auto scene = kintraj::test_scenes::textured_plane(96, 72, 1.5f, {0.01f, -0.005f, 0.f}, 0.f, 7);
  for (const auto p : {flow::preset::fast, flow::preset::realtime, flow::preset::balanced, flow::preset::accurate}) {
    const scene_flow_field v = flow::estimate_scene_flow(scene.t, scene.t1, p);
    const double epe = kintraj::test_scenes::mean_epe(v, scene.truth, 8);
    INFO("preset " << flow::to_string(p) << ": mean EPE " << epe * 1e3 << " mm");
    CHECK(epe < 1.5e-3);
  }
}

TEST_CASE("estimate_scene_flow rejects frames of different sizes and frames without depth", "[flow]") {
  const auto a = kintraj::test_scenes::textured_plane(40, 30, 1.f, {0.f, 0.f, 0.f}, 0.f, 1);
  const auto b = kintraj::test_scenes::textured_plane(42, 30, 1.f, {0.f, 0.f, 0.f}, 0.f, 1);
  CHECK_THROWS_AS(flow::estimate_scene_flow(a.t, b.t1), kintraj::invalid_argument);
  auto no_depth = a.t;
  no_depth.depth_m.fill(std::nanf(""));
  CHECK_THROWS_WITH(flow::estimate_scene_flow(no_depth, a.t1), Catch::Contains("no depth"));
}
