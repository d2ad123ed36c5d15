// Determinism: the same input gives the same result on every run, and 1 and 2
// OpenMP threads agree within a stated tolerance.
#include <catch2/catch.hpp>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "flow/scenes.hpp"
#include "kintraj/bow/kmeans.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "learn/synthetic_data.hpp"
#include "reliability/compare.hpp"
#include "reliability/pipeline_data.hpp"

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
  auto solver = flow::make_solver(flow::preset::balanced);
  const scene_flow_field first = solver.solve(s.t, s.t1);
  solver.solve(other.t, other.t1);
  const scene_flow_field again = solver.solve(s.t, s.t1);
  CHECK(reliability::bit_identical(first, again));
}

#if defined(_OPENMP)
TEST_CASE("scene flow with 1 and 2 OpenMP threads agrees within 1e-5 m per frame", "[reliability][determinism]") {
  // 320x240: the finest level solved (half size, 160x120 = 19,200 pixels) is above
  // detail::omp_min_pixels, so the solver's loops, the banded median and (balanced) the two
  // SIFT detections really run on two threads; realtime adds its DIS start.  Red-black SOR
  // updates of one colour are independent, so the tolerance only covers floating-point
  // contraction differences.  The accuracy bar is balanced's: realtime's DIS start fails on
  // this wide-angle (f = 100 px) plane, 59 mm against 42 mm of motion (docs/scene_flow.md,
  // "Known limits"), which this test is not the place to hide or to enforce.
  static_assert(160L * 120 >= kintraj::detail::omp_min_pixels);
  const auto s = moving_plane(320, 240, 6);
  const int before = omp_get_max_threads();
  for (const flow::preset p : {flow::preset::balanced, flow::preset::realtime}) {
    omp_set_num_threads(1);
    const scene_flow_field one = flow::estimate_scene_flow(s.t, s.t1, p);
    omp_set_num_threads(2);
    const scene_flow_field two = flow::estimate_scene_flow(s.t, s.t1, p);
    omp_set_num_threads(before);
    const double d = reliability::max_difference(one, two);
    INFO(flow::to_string(p) << ": max |v1 - v2| = " << d << " m per frame; bit-identical: " << reliability::bit_identical(one, two));
    CHECK(d <= 1e-5);
    if (p == flow::preset::balanced) CHECK(test_scenes::mean_epe(one, s.truth, 8) < 0.01);
  }
}
#endif

// ---------------------------------------------------------------------------------------------
// The rest of the pipeline: tracker, k-means codebook, classifier.

TEST_CASE("tracking a rendered gesture clip twice gives bit-identical tracks", "[reliability][determinism]") {
  const reliability::gesture_clip clip(synth::gesture::ring);
  const auto a = reliability::track_clip(clip);
  const auto b = reliability::track_clip(clip);
  REQUIRE(a.size() > 10);  // the arm moves: tracks survive the static-track pruning
  CHECK(reliability::bit_identical(a, b));
}

TEST_CASE("a k-means codebook fitted twice with one seed has bit-identical words", "[reliability][determinism]") {
  const Eigen::MatrixXd X = reliability::clustered_rows(3000, 8, 12, 21);
  bow::kmeans_params p;
  p.k = 20;
  p.restarts = 2;
  p.seed = 5;
  bow::kmeans_codebook a(p), b(p);
  a.fit(X);
  b.fit(X);
  CHECK(a.centroids() == b.centroids());
  CHECK(a.objective_history() == b.objective_history());
  p.seed = 6;  // the check is sensitive: another seed gives other words
  bow::kmeans_codebook c(p);
  c.fit(X);
  CHECK(c.centroids() != a.centroids());
}

TEST_CASE("a classifier fitted twice gives the same model and the same scores", "[reliability][determinism]") {
  const auto d = testing_support::synthetic_descriptors(3, 2, 17);
  std::vector<const learn::video_features*> train;
  for (const auto& v : d.videos) train.push_back(&v);
  learn::bow_classifier a(testing_support::small_params()), b(testing_support::small_params());
  a.fit(train, d.labels, d.classes);
  b.fit(train, d.labels, d.classes);
  CHECK(a.fingerprint() == b.fingerprint());
  for (const auto& v : d.videos) {
    const auto pa = a.predict(v), pb = b.predict(v);
    CHECK(pa.label == pb.label);
    CHECK(pa.scores == pb.scores);
  }
}

#if defined(_OPENMP)
namespace {
struct omp_threads {  // restores the thread count on scope exit, also when a check throws
  int before = omp_get_max_threads();
  explicit omp_threads(int n) { omp_set_num_threads(n); }
  ~omp_threads() { omp_set_num_threads(before); }
};
}  // namespace

TEST_CASE("tracking with 1 and 2 OpenMP threads gives the same tracks within 1e-5 m", "[reliability][determinism]") {
  // 256x192 = 49152 pixels, above detail::omp_min_pixels: the flow's loops run on two threads.
  const reliability::gesture_clip clip(synth::gesture::flexion, 12, 256);
  std::vector<trajectory> one, two;
  {
    omp_threads t(1);
    one = reliability::track_clip(clip);
  }
  {
    omp_threads t(2);
    two = reliability::track_clip(clip);
  }
  REQUIRE(one.size() > 10);
  const double d = reliability::max_difference(one, two);
  INFO("tracks " << one.size() << " / " << two.size() << ", max point distance " << d << " m, bit-identical "
                 << reliability::bit_identical(one, two));
  CHECK(d <= 1e-5);
}

TEST_CASE("k-means with 1 and 2 OpenMP threads gives bit-identical words", "[reliability][determinism]") {
  // 20000 rows = 5 blocks of the parallel nearest-word assignment; each row's nearest word
  // does not depend on the thread that computes it, and the centroid sums run in row order.
  const Eigen::MatrixXd X = reliability::clustered_rows(20000, 8, 30, 22);
  bow::kmeans_params p;
  p.k = 40;
  p.restarts = 1;
  bow::kmeans_codebook one(p), two(p);
  {
    omp_threads t(1);
    one.fit(X);
  }
  {
    omp_threads t(2);
    two.fit(X);
  }
  CHECK(one.centroids() == two.centroids());
  CHECK(one.encode_all(X) == two.encode_all(X));
}

TEST_CASE("a classifier fitted with 1 and 2 OpenMP threads gives the same model", "[reliability][determinism]") {
  const auto d = testing_support::synthetic_descriptors(3, 2, 18);
  std::vector<const learn::video_features*> train;
  for (const auto& v : d.videos) train.push_back(&v);
  learn::bow_classifier one(testing_support::small_params()), two(testing_support::small_params());
  {
    omp_threads t(1);
    one.fit(train, d.labels, d.classes);
  }
  {
    omp_threads t(2);
    two.fit(train, d.labels, d.classes);
  }
  CHECK(one.fingerprint() == two.fingerprint());
  for (const auto& v : d.videos) CHECK(one.predict(v).label == two.predict(v).label);
}
#endif
