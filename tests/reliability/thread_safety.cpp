// Thread safety: solvers in parallel std::threads give the results they give one
// after the other (each thread owns its solver; the library has no shared mutable state).
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "reliability/compare.hpp"

using namespace kintraj;

TEST_CASE("two scene flow solvers in parallel threads match the sequential results", "[reliability][threads]") {
  std::vector<test_scenes::scene> scenes;
  scenes.push_back(test_scenes::textured_plane(72, 54, 1.3f, Eigen::Vector3f(0.01f, 0.f, 0.01f), 0.f, 11));
  scenes.push_back(test_scenes::textured_plane(64, 64, 1.8f, Eigen::Vector3f(-0.01f, 0.01f, -0.02f), 3.f, 12));
  auto solve = [](const test_scenes::scene& s) {
    flow::scene_flow_solver<flow::default_energy> solver(flow::make_default_energy(flow::preset::balanced),
                                                          flow::parameters_for(flow::preset::balanced));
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
