#include "kintraj/track/concepts.hpp"

#include <optional>
#include <vector>

#include <catch2/catch.hpp>

#include "kintraj/track/grid_sampling.hpp"
#include "kintraj/track/median_flow_motion.hpp"
#include "kintraj/track/trajectory_pruning.hpp"

namespace {
using namespace kintraj;
using namespace kintraj::track;

struct no_stride {
  std::vector<Eigen::Vector2f> seed(const rgbd_frame&, const cell_grid&) const { return {}; }
};
struct wrong_displacement {
  Eigen::Vector3d displacement(const scene_flow_field&, const Eigen::Vector2f&) const { return {}; }
  track_point advance(const Eigen::Vector3d&, const Eigen::Vector3d&, const rgbd_frame&) const { return {}; }
};
struct bool_check {
  int max_steps() const { return 0; }
  bool check(const track_step&) const { return false; }
  verdict judge(const trajectory&) const { return verdict::accepted; }
};
struct minimal_pruning {
  int max_steps() const { return 3; }
  stop_reason check(const track_step&) const { return stop_reason::none; }
  verdict judge(const trajectory&) const { return verdict::accepted; }
};
}  // namespace

TEST_CASE("the default models satisfy their concepts and near misses do not", "[track]") {
  STATIC_REQUIRE(SamplingPolicy<grid_sampling>);
  STATIC_REQUIRE(MotionPolicy<median_flow_motion>);
  STATIC_REQUIRE(PruningPolicy<trajectory_pruning>);
  STATIC_REQUIRE(PruningPolicy<minimal_pruning>);
  STATIC_REQUIRE_FALSE(SamplingPolicy<no_stride>);
  STATIC_REQUIRE_FALSE(MotionPolicy<wrong_displacement>);
  STATIC_REQUIRE_FALSE(PruningPolicy<bool_check>);
}
