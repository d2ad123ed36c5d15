#ifndef KINTRAJ_KINEMATICS_SPEED_HPP
#define KINTRAJ_KINEMATICS_SPEED_HPP

/// \file
/// `speed`: |p_{i+1} - p_i| * fps on time-smoothed positions (Castillo et al., Eq. 2).

#include "kintraj/kinematics/concepts.hpp"
#include "kintraj/kinematics/path.hpp"

namespace kintraj::kinematics {

/// Speed per frame, metres per second: v_i = fps * |p_{i+1} - p_i| on positions
/// smoothed by a Gaussian of `smoothing_sigma_frames`.  n points give n - 1 samples.
struct speed {
  static constexpr const char* name = "speed";
  static constexpr int mirror_sign = 1;  ///< a true scalar: a mirror keeps it (MirrorSymmetricSeries)
  double fps = 30;                     ///< frame rate (frames per second)
  double smoothing_sigma_frames = 1.5; ///< Gaussian smoothing in time (frames); 0 = none

  feature_series operator()(const trajectory& t) const {
    const auto p = smooth_positions(t.points, smoothing_sigma_frames);
    feature_series s;
    for (std::size_t i = 1; i < p.size(); ++i) s.values.push_back(fps * (p[i] - p[i - 1]).norm());
    return s;
  }
};
static_assert(KinematicSeries<speed>);

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_SPEED_HPP
