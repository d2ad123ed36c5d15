#include "kintraj/flow/scene_flow_energy.hpp"

#include <vector>

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"
#include "kintraj/flow/brightness_constancy.hpp"
#include "kintraj/flow/depth_constancy.hpp"
#include "kintraj/flow/edge_aware_smoothness.hpp"
#include "kintraj/flow/l2.hpp"
#include "kintraj/flow/pyramid.hpp"
#include "kintraj/flow/sparse_matching.hpp"

using namespace kintraj;

namespace {
using full_energy = flow::scene_flow_energy<flow::brightness_constancy<>, flow::depth_constancy<>,
                                            flow::sparse_matching<>, flow::edge_aware_smoothness<>>;
using small_energy = flow::scene_flow_energy<flow::edge_aware_smoothness<l2<float>>, flow::depth_constancy<l2<float>>>;
}  // namespace

TEST_CASE("scene_flow_energy counts residual channels and visits data terms in order", "[flow]") {
  STATIC_REQUIRE(full_energy::residual_channels == 5);
  STATIC_REQUIRE(small_energy::residual_channels == 1);
  full_energy e;
  std::vector<int> firsts;
  e.for_each_data_term([&](auto&, auto first) { firsts.push_back(decltype(first)::value); });
  CHECK(firsts == std::vector<int>{0, 1, 2});
  small_energy s;
  s.regulariser().weight = 7.f;  // the regulariser is found wherever it stands
  CHECK(s.term<0>().weight == 7.f);
}

TEST_CASE("scene_flow_energy evaluates to zero at the true flow of identical frames, and more elsewhere", "[flow]") {
  const auto sc = test_scenes::textured_plane(48, 36, 1.5f, {0.f, 0.f, 0.f}, 0.f, 3);
  const auto levels = flow::build_pyramid(sc.t, sc.t1, {1, 0.5f, 8, 0.f});
  const full_energy e;
  image<float> zero(48, 36, 0.f), shifted(48, 36, 0.01f);
  CHECK(e.evaluate(levels[0], zero, zero, zero) == Approx(0).margin(1e-9));
  const double moved = e.evaluate(levels[0], shifted, zero, zero);
  CHECK(moved > 0);
  // A rough flow costs regulariser energy even where the data term is indifferent.
  image<float> rough(48, 36, 0.f);
  for (int y = 0; y < 36; ++y)
    for (int x = 0; x < 48; ++x) rough(x, y) = (x + y) % 2 ? 1e-3f : -1e-3f;
  small_energy reg_only;
  reg_only.term<1>().weight = 0.f;
  CHECK(reg_only.evaluate(levels[0], rough, zero, zero) > reg_only.evaluate(levels[0], zero, zero, zero));
}
