#include "kintraj/track/noise_aware_pruning.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "kintraj/core/camera.hpp"
#include "track/steps.hpp"

using namespace kintraj;
using namespace kintraj::track;

namespace {

const auto camera = kinect_v1_camera<double>().scaled(0.5);

// A track of n points whose true path is `path(i)`, seen with the Kinect v1 axial noise
// of `noise` on the depth along the ray of the true pixel (the tracker re-reads depth there).
template <class Path>
trajectory observed(int n, const sensor_noise& noise, std::mt19937_64& rng, Path path) {
  std::normal_distribution<double> g(0, 1);
  trajectory t;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = path(i);
    const Eigen::Vector2d u = camera.project(p);
    const double z = p.z() + noise.sigma_m(p.z()) * g(rng);
    t.points.push_back(camera.back_project(u.x(), u.y(), z));
    t.pixels.push_back(u.cast<float>());
  }
  return t;
}

}  // namespace

TEST_CASE("noise_aware_pruning satisfies PruningPolicy and stops as trajectory_pruning does", "[track]") {
  STATIC_REQUIRE(PruningPolicy<noise_aware_pruning>);
  const noise_aware_pruning p;
  CHECK(p.max_steps() == trajectory_pruning{}.max_steps());
  track_step s = kintraj::testing_support::good_step();
  CHECK(p.check(s) == stop_reason::none);
  s.observed_depth_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(p.check(s) == stop_reason::missing_depth);
  s.inside = false;
  CHECK(p.check(s) == stop_reason::left_image);
}

TEST_CASE("noise_static_test passes about 1e-3 of static points at any depth and noise level", "[track]") {
  std::mt19937_64 rng(5);
  for (const double scale : {1.0, 2.0})
    for (const double z : {1.0, 2.5, 4.0}) {
      noise_static_test test;
      test.noise.scale = scale;
      const noise_aware_pruning p{{}, test};
      int accepted = 0;
      const int trials = 4000;
      for (int k = 0; k < trials; ++k) {
        const Eigen::Vector3d P(0.3, -0.2, z);
        accepted += p.judge(observed(16, test.noise, rng, [&](int) { return P; })) == verdict::accepted;
      }
      INFO("depth " << z << " m, noise x" << scale);
      CHECK(accepted <= 12);  // expected 4 (1e-3); 12 is beyond the 99.9th percentile of Poisson(4)
    }
}

TEST_CASE("noise_static_test keeps points that move a few noise deviations in depth or a few pixels across", "[track]") {
  std::mt19937_64 rng(9);
  const noise_aware_pruning p;
  const sensor_noise& noise = p.static_test.noise;
  for (const double z : {1.0, 2.5, 4.0}) {
    int kept_push = 0, kept_side = 0;
    const int trials = 500;
    const double s = noise.sigma_m(z);
    for (int k = 0; k < trials; ++k) {
      // toward the camera by 6 sigma_z over the track, straight on the optical axis (no pixel motion)
      kept_push += p.judge(observed(16, noise, rng, [&](int i) { return Eigen::Vector3d(0, 0, z - 6 * s * i / 15.0); })) ==
                   verdict::accepted;
      // across by 6 pixels at constant depth
      const double dx = 6 * z / camera.fx;
      kept_side += p.judge(observed(16, noise, rng, [&](int i) { return Eigen::Vector3d(dx * i / 15.0, 0, z); })) ==
                   verdict::accepted;
    }
    INFO("depth " << z << " m");
    CHECK(kept_push >= 0.95 * trials);
    CHECK(kept_side == trials);
  }
}

TEST_CASE("noise_aware_pruning judges the same after a translation that keeps depth", "[track]") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const noise_aware_pruning p;
  for (int k = 0; k < 50; ++k) {
    const double z = 1 + 3 * (u(rng) + 0.5), a = 0.05 * (u(rng) + 0.5);
    const trajectory t = observed(16, p.static_test.noise, rng, [&](int i) {
      return Eigen::Vector3d(a * std::cos(0.3 * i), a * std::sin(0.3 * i), z + a * std::sin(0.2 * i));
    });
    const Eigen::Vector3d shift(u(rng), u(rng), 0);
    trajectory moved = t;
    for (auto& q : moved.points) q += shift;
    const Eigen::Vector2f du(static_cast<float>(camera.fx * shift.x() / z), static_cast<float>(camera.fy * shift.y() / z));
    for (auto& px : moved.pixels) px += du;
    CHECK(p.judge(moved) == p.judge(t));
  }
}

TEST_CASE("noise_aware_pruning never accepts a still, a NaN or a too-short trajectory", "[track]") {
  const noise_aware_pruning p;
  trajectory still;
  for (int i = 0; i < 16; ++i) still.points.emplace_back(0.1, 0.2, 2.0);
  CHECK(p.judge(still) == verdict::static_track);
  trajectory nan = still;
  nan.points[3].z() = std::numeric_limits<double>::quiet_NaN();
  CHECK(p.judge(nan) == verdict::static_track);
  trajectory shorter = still;
  shorter.points.resize(10);
  CHECK(p.judge(shorter) == verdict::too_short);
  trajectory jump;
  for (int i = 0; i < 16; ++i) jump.points.emplace_back(0.01 * i + (i >= 8 ? 0.3 : 0.0), 0, 2.0);
  CHECK(p.judge(jump) == verdict::erratic);
}

TEST_CASE("noise_static_test's threshold is the chi-square quantile of the spread statistic", "[track]") {
  // No smoothing: M = C, the statistic is chi^2 with n - 1 degrees of freedom.
  noise_static_test t;
  t.smoothing_sigma_frames = 0;
  CHECK(t.spread_matrix(16).trace() == Approx(15));
  CHECK(t.depth_threshold(16) == Approx(37.70).epsilon(0.01));  // chi^2_15 at 0.999
  CHECK(t.depth_threshold(31) == Approx(59.70).epsilon(0.01));  // chi^2_30 at 0.999
  // Smoothing: a monotone threshold in z_score, around the median of g chi^2_nu at z_score = 0.
  t = {};
  const double mean = t.spread_matrix(16).trace();
  t.z_score = 0;
  const double median = t.depth_threshold(16);
  CHECK(median > 0.3 * mean);
  CHECK(median < mean);
  t.z_score = 3.09;
  CHECK(t.depth_threshold(16) > 4 * mean);
}

TEST_CASE("noise_static_test validate rejects negative and NaN parameters", "[track]") {
  CHECK_NOTHROW(noise_static_test{}.validate());
  noise_static_test t;
  t.z_score = -1;
  CHECK_THROWS_AS(t.validate(), invalid_argument);
  t = {};
  t.smoothing_sigma_frames = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(t.validate(), invalid_argument);
  t = {};
  t.noise.scale = -2;
  const noise_aware_pruning bad{{}, t};
  CHECK_THROWS_AS(bad.validate(), invalid_argument);
}
