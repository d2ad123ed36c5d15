#include "kintraj/flow/lift_optical_flow.hpp"

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"

using namespace kintraj;

TEST_CASE("lifting the true optical flow through the depths recovers the scene flow", "[flow]") {
  const auto s = test_scenes::textured_plane(64, 48, 1.5f, {0.03f, -0.02f, 0.05f}, 0.f, 8);
  const auto of = to_optical_flow(s.truth, s.t.depth_m, s.t.camera);
  const auto v = flow::lift_optical_flow(of, s.t, s.t1);
  // The only error is the bilinear interpolation of a planar depth: none for a fronto-parallel plane.
  CHECK(test_scenes::mean_epe(v, s.truth, 4) < 1e-5);
  optical_flow_field away{image<float>(64, 48, 100.f), image<float>(64, 48, 0.f)};
  const auto out = flow::lift_optical_flow(away, s.t, s.t1);
  CHECK_FALSE(out.valid(10, 10));  // x + u leaves the image
  CHECK_THROWS_AS(flow::lift_optical_flow({image<float>(3, 3), image<float>(3, 3)}, s.t, s.t1), invalid_argument);
}
