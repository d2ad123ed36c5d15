#include "kintraj/flow/sparse_matching.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flow/levels.hpp"

using namespace kintraj;

namespace {
flow::level_data two_depth_level() {
  // Depth 1 m left of x = 20, 2 m from x = 20 on.
  return test_levels::make_level(
      40, 30, [](int, int) { return 0.5f; }, [](int x, int) { return x < 20 ? 1.f : 2.f; },
      [](int, int) { return 0.5f; }, [](int, int) { return 1.f; });
}
}  // namespace

TEST_CASE("sparse_matching pulls pixels near a match towards its 3-D displacement", "[flow]") {
  const auto L = two_depth_level();
  flow::sparse_matching<> term;
  term.use_given_matches = true;
  term.radius = 2;
  term.matches.push_back({{18.f, 10.f}, {19.f, 10.f}, {0.01f, 0.f, 0.02f}});
  term.begin_level(L);
  flow::pixel_state px;
  flow::linear_residual r[3];
  const Eigen::Vector3f v(0.005f, 0.001f, -0.01f);
  REQUIRE(flow::make_pixel_state(L, 17, 11, v, px));
  REQUIRE(term.linearise(L, px, r));
  for (int i = 0; i < 3; ++i) {
    CHECK(r[i].r == Approx(v[i] - term.matches[0].delta[i]).margin(1e-7));
    CHECK(r[i].J_r_v == Eigen::RowVector3f::Unit(i));  // exactly linear: J = I
  }
  // Outside the square of radius 2, and across the depth edge at x = 20: off.
  REQUIRE(flow::make_pixel_state(L, 15, 10, v, px));
  CHECK_FALSE(term.linearise(L, px, r));
  REQUIRE(flow::make_pixel_state(L, 20, 10, v, px));
  CHECK_FALSE(term.linearise(L, px, r));
}

TEST_CASE("sparse_matching takes the nearest match and scales its weight per level", "[flow]") {
  const auto L = two_depth_level();
  flow::sparse_matching<> term;
  term.use_given_matches = true;
  term.matches.push_back({{5.f, 10.f}, {5.f, 10.f}, {0.1f, 0.f, 0.f}});
  term.matches.push_back({{8.f, 10.f}, {8.f, 10.f}, {0.2f, 0.f, 0.f}});
  term.begin_level(L);
  flow::pixel_state px;
  flow::linear_residual r[3];
  REQUIRE(flow::make_pixel_state(L, 6, 10, Eigen::Vector3f::Zero(), px));
  REQUIRE(term.linearise(L, px, r));
  CHECK(r[0].r == Approx(-0.1f));
  REQUIRE(flow::make_pixel_state(L, 7, 10, Eigen::Vector3f::Zero(), px));
  REQUIRE(term.linearise(L, px, r));
  CHECK(r[0].r == Approx(-0.2f));
  auto coarse = L;
  coarse.level = 3;
  term.weight = 0.5f;
  term.level_gain = 2.f;
  CHECK(term.level_weight(coarse) == Approx(4.f));
  CHECK(term.level_weight(L) == Approx(0.5f));
}

TEST_CASE("sparse_matching with weight 0 finds no matches", "[flow]") {
  rgbd_frame f;
  f.intensity = image<float>(32, 32, 0.5f);
  f.depth_m = image<float>(32, 32, 1.f);
  flow::sparse_matching<> term;
  term.weight = 0.f;
  term.begin_pair(f, f);
  CHECK(term.matches.empty());
}
