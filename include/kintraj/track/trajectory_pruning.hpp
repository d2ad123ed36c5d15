#ifndef KINTRAJ_TRACK_TRAJECTORY_PRUNING_HPP
#define KINTRAJ_TRACK_TRAJECTORY_PRUNING_HPP

/// \file
/// `trajectory_pruning`: Wang's length limit and static / erratic rejection, in
/// metres, plus the checks only depth allows (missing depth, occlusion by a depth jump).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/track/concepts.hpp"
#include "kintraj/track/track_step.hpp"

namespace kintraj::track {

/// Stop and reject rules, all thresholds in metres and frames (steps).
///
/// Stopping (`check`), in this order:
///   - left_image: the next pixel is outside frame t+1;
///   - missing_depth: frame t+1 has no depth there;
///   - occluded: |Z_obs - Z_pred| > max(max_depth_jump_m, max_depth_jump_ratio * Z_pred), where
///     Z_obs is frame t+1's depth at the next pixel and Z_pred = (P_t + d).z: something nearer
///     (or a gap to the background) is seen where the flow says the point is;
///   - inconsistent: the forward-backward error |d_f + d_b| > max_fb_error_m (when known).
///
/// Judging (`judge`) a finished trajectory of n points (n - 1 steps s_i = P_{i+1} - P_i):
///   - too_short: n - 1 < min_steps();
///   - static_track: its spread sqrt(1/n sum |P_i - mean|^2) < min_spread_m, or it never moves
///     (Wang 2011, Sec. 2.2 drops trajectories whose image positions barely vary; here the RMS
///     distance to the centroid, in metres; NaN points count as static);
///   - erratic: max |s_i| > max_step_m, or, for three steps or more, max |s_i| > max_step_fraction *
///     sum |s_i| (Wang: a single displacement larger than 70% of the whole length is a tracking
///     failure; with one or two steps the share says nothing).
struct trajectory_pruning {
  int length = 15;                    ///< L, steps (L + 1 points); 0 = unbounded (Wang: 15)
  int min_length = 0;                 ///< shortest accepted track, steps; 0 = L when L > 0, else 3
  double max_depth_jump_m = 0.05;     ///< occlusion: absolute depth jump, metres
  double max_depth_jump_ratio = 0.03; ///< occlusion: depth jump relative to the depth
  double max_fb_error_m = 0.01;       ///< forward-backward round trip, metres
  double min_spread_m = 0.01;         ///< static below this RMS spread, metres
  double max_step_m = 0.15;           ///< erratic above this single step, metres per frame
  double max_step_fraction = 0.7;     ///< erratic when one step exceeds this share of the path length

  int max_steps() const noexcept { return std::max(length, 0); }
  int min_steps() const noexcept { return min_length > 0 ? min_length : (length > 0 ? length : 3); }

  /// Throws `invalid_argument` on a negative or NaN threshold.
  void validate() const {
    if (length < 0) throw invalid_argument("trajectory_pruning: length must be >= 0, got " + std::to_string(length));
    if (min_length < 0) throw invalid_argument("trajectory_pruning: min_length must be >= 0");
    for (const double t : {max_depth_jump_m, max_depth_jump_ratio, max_fb_error_m, min_spread_m, max_step_m,
                           max_step_fraction})
      if (!(t >= 0)) throw invalid_argument("trajectory_pruning: thresholds must be >= 0 and not NaN");
  }

  stop_reason check(const track_step& s) const noexcept {
    if (!s.inside) return stop_reason::left_image;
    if (!(std::isfinite(s.observed_depth_m) && s.observed_depth_m > 0)) return stop_reason::missing_depth;
    const double z = s.predicted.z();
    if (std::abs(s.observed_depth_m - z) > std::max(max_depth_jump_m, max_depth_jump_ratio * z))
      return stop_reason::occluded;
    if (std::isfinite(s.fb_error_m) && s.fb_error_m > max_fb_error_m) return stop_reason::inconsistent;
    return stop_reason::none;
  }

  verdict judge(const trajectory& t) const {
    const std::size_t n = t.points.size();
    if (n == 0 || static_cast<long>(n) - 1 < min_steps()) return verdict::too_short;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : t.points) mean += p;
    mean /= static_cast<double>(n);
    double ss = 0;
    for (const auto& p : t.points) ss += (p - mean).squaredNorm();
    double path = 0, largest = 0;
    for (std::size_t i = 1; i < n; ++i) {
      const double step = (t.points[i] - t.points[i - 1]).norm();
      path += step;
      largest = std::max(largest, step);
    }
    if (!(std::sqrt(ss / static_cast<double>(n)) >= min_spread_m) || !(path > 0)) return verdict::static_track;
    if (largest > max_step_m || (n > 3 && largest > max_step_fraction * path)) return verdict::erratic;
    return verdict::accepted;
  }
};

static_assert(PruningPolicy<trajectory_pruning>);

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_TRAJECTORY_PRUNING_HPP
