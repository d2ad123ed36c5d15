// Thread safety: solvers, trackers, codebooks and classifiers in parallel std::threads
// give the results they give one after the other (each thread owns its objects; the
// library has no shared mutable state).
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"
#include "kintraj/bow/kmeans.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "learn/synthetic_data.hpp"
#include "reliability/compare.hpp"
#include "reliability/pipeline_data.hpp"

using namespace kintraj;

TEST_CASE("two scene flow solvers in parallel threads match the sequential results", "[reliability][threads]") {
  std::vector<test_scenes::scene> scenes;
  scenes.push_back(test_scenes::textured_plane(72, 54, 1.3f, Eigen::Vector3f(0.01f, 0.f, 0.01f), 0.f, 11));
  scenes.push_back(test_scenes::textured_plane(64, 64, 1.8f, Eigen::Vector3f(-0.01f, 0.01f, -0.02f), 3.f, 12));
  auto solve = [](const test_scenes::scene& s) {
    auto solver = flow::make_solver(flow::preset::balanced);
    return solver.solve(s.t, s.t1);
  };
  std::vector<scene_flow_field> sequential;
  for (const auto& s : scenes) sequential.push_back(solve(s));
  for (int round = 0; round < 2; ++round) {
    std::vector<scene_flow_field> parallel(scenes.size());
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < scenes.size(); ++i)
      threads.emplace_back([&, i] { parallel[i] = solve(scenes[i]); });
    for (auto& t : threads) t.join();
    for (std::size_t i = 0; i < scenes.size(); ++i) CHECK(reliability::bit_identical(parallel[i], sequential[i]));
  }
}

namespace {
/// Runs job(i) for every i, one std::thread each, and collects the results.
template <class Job>
auto in_parallel_threads(std::size_t n, Job job) {
  std::vector<decltype(job(std::size_t{0}))> out(n);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < n; ++i) threads.emplace_back([&, i] { out[i] = job(i); });
  for (auto& t : threads) t.join();
  return out;
}
}  // namespace

TEST_CASE("two trackers in parallel threads match the sequential tracks", "[reliability][threads]") {
  const std::vector<reliability::gesture_clip> clips{reliability::gesture_clip(synth::gesture::ring),
                                                     reliability::gesture_clip(synth::gesture::push)};
  auto job = [&](std::size_t i) { return reliability::track_clip(clips[i]); };
  std::vector<std::vector<trajectory>> sequential;
  for (std::size_t i = 0; i < clips.size(); ++i) sequential.push_back(job(i));
  REQUIRE(sequential[0].size() > 10);
  REQUIRE(sequential[1].size() > 10);
  for (int round = 0; round < 2; ++round) {
    const auto parallel = in_parallel_threads(clips.size(), job);
    for (std::size_t i = 0; i < clips.size(); ++i) CHECK(reliability::bit_identical(parallel[i], sequential[i]));
  }
}

TEST_CASE("two k-means fits in parallel threads match the sequential words", "[reliability][threads]") {
  const std::vector<Eigen::MatrixXd> data{reliability::clustered_rows(6000, 8, 15, 31), reliability::clustered_rows(5000, 6, 10, 32)};
  auto job = [&](std::size_t i) {
    bow::kmeans_params p;
    p.k = 25;
    p.restarts = 2;
    bow::kmeans_codebook c(p);
    c.fit(data[i]);
    return c.centroids();
  };
  std::vector<Eigen::MatrixXd> sequential;
  for (std::size_t i = 0; i < data.size(); ++i) sequential.push_back(job(i));
  const auto parallel = in_parallel_threads(data.size(), job);
  for (std::size_t i = 0; i < data.size(); ++i) CHECK(parallel[i] == sequential[i]);
}

TEST_CASE("two classifiers trained in parallel threads match the sequential models", "[reliability][threads]") {
  const std::vector<testing_support::synthetic_set> sets{testing_support::synthetic_descriptors(3, 2, 41),
                                                         testing_support::synthetic_descriptors(3, 2, 42)};
  auto job = [&](std::size_t i) {
    std::vector<const learn::video_features*> train;
    for (const auto& v : sets[i].videos) train.push_back(&v);
    learn::bow_classifier model(testing_support::small_params());
    model.fit(train, sets[i].labels, sets[i].classes);
    std::vector<int> predicted;
    for (const auto& v : sets[i].videos) predicted.push_back(model.predict(v).label);
    return std::make_pair(model.fingerprint(), predicted);
  };
  std::vector<std::pair<std::uint64_t, std::vector<int>>> sequential;
  for (std::size_t i = 0; i < sets.size(); ++i) sequential.push_back(job(i));
  CHECK(sequential[0].first != sequential[1].first);  // two different models, so a mix-up would show
  const auto parallel = in_parallel_threads(sets.size(), job);
  for (std::size_t i = 0; i < sets.size(); ++i) CHECK(parallel[i] == sequential[i]);
}
