// Determinism: the same input gives the same result on every run, and 1 and 2
// OpenMP threads agree within a stated tolerance.
#include <catch2/catch.hpp>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "flow/scenes.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "reliability/compare.hpp"

using namespace kintraj;

namespace {
test_scenes::scene moving_plane(int w, int h, unsigned seed) {
  return test_scenes::textured_plane(w, h, 1.4f, Eigen::Vector3f(0.01f, -0.006f, 0.02f), 2.f, seed);
}
}  // namespace

TEST_CASE("scene flow solved twice is bit-identical", "[reliability][determinism]") {
  const auto s = moving_plane(80, 60, 3);
  for (const flow::preset p : {flow::preset::realtime, flow::preset::balanced}) {
    const scene_flow_field a = flow::estimate_scene_flow(s.t, s.t1, p);
    const scene_flow_field b = flow::estimate_scene_flow(s.t, s.t1, p);
    CHECK(reliability::bit_identical(a, b));
    CHECK(a.valid(40, 30));
  }
}

TEST_CASE("a reused solver gives the first solve's result again", "[reliability][determinism]") {
  // The solver keeps its buffers between solves; a solve of another pair in between
  // must leave no trace in the next result.
  const auto s = moving_plane(80, 60, 4), other = moving_plane(64, 48, 5);
  flow::scene_flow_solver<flow::default_energy> solver(flow::make_default_energy(flow::preset::balanced),
                                                        flow::parameters_for(flow::preset::balanced));
  const scene_flow_field first = solver.solve(s.t, s.t1);
  solver.solve(other.t, other.t1);
  const scene_flow_field again = solver.solve(s.t, s.t1);
  CHECK(reliability::bit_identical(first, again));
}

#if defined(_OPENMP)
TEST_CASE("scene flow with 1 and 2 OpenMP threads agrees within 1e-5 m per frame", "[reliability][determinism]") {
  // 256x160 = 40960 pixels: the finest level is above detail::omp_min_pixels, so the
  // parallel loops really run on two threads.  Red-black SOR updates of one colour are
  // independent, so the tolerance only covers floating-point contraction differences.
  const auto s = moving_plane(256, 160, 6);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const scene_flow_field one = flow::estimate_scene_flow(s.t, s.t1, flow::preset::realtime);
  omp_set_num_threads(2);
  const scene_flow_field two = flow::estimate_scene_flow(s.t, s.t1, flow::preset::realtime);
  omp_set_num_threads(before);
  const double d = reliability::max_difference(one, two);
  INFO("max |v1 - v2| = " << d << " m per frame; bit-identical: " << reliability::bit_identical(one, two));
  CHECK(d <= 1e-5);
  CHECK(test_scenes::mean_epe(one, s.truth, 8) < 0.01);
}
#endif
