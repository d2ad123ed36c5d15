#ifndef KINTRAJ_KINEMATICS_VELOCITY_ANGLE_HPP
#define KINTRAJ_KINEMATICS_VELOCITY_ANGLE_HPP

/// \file
/// `velocity_angle`: the turning angle between consecutive velocity vectors.

#include <cmath>

#include <Eigen/Geometry>

#include "kintraj/kinematics/concepts.hpp"
#include "kintraj/kinematics/path.hpp"

namespace kintraj::kinematics {

/// Turning angle between consecutive velocities, radians in [0, pi]:
///   theta_i = atan2(|v_i x v_{i+1}|, v_i . v_{i+1}),  v_i = p_{i+1} - p_i,
/// on positions smoothed by a Gaussian of `smoothing_sigma_frames` (atan2 is
/// accurate at all angles, unlike acos of the normalised dot product).  A sample
/// is invalid (counted, excluded) where either speed is below `min_speed_mps`:
/// the direction of a near-still point is noise.  n points give n - 2 samples.
struct velocity_angle {
  static constexpr const char* name = "velocity_angle";
  static constexpr int mirror_sign = 1;  ///< a true scalar: a mirror keeps it (MirrorSymmetricSeries)
  double fps = 30;                     ///< frame rate (frames per second)
  double smoothing_sigma_frames = 1.5; ///< Gaussian smoothing in time (frames); 0 = none
  double min_speed_mps = 0.05;         ///< below this speed (m/s) the angle is invalid

  feature_series operator()(const trajectory& t) const {
    const auto p = smooth_positions(t.points, smoothing_sigma_frames);
    feature_series s;
    const double min_step = min_speed_mps / fps;
    for (std::size_t i = 2; i < p.size(); ++i) {
      const Eigen::Vector3d a = p[i - 1] - p[i - 2];
      const Eigen::Vector3d b = p[i] - p[i - 1];
      if (a.norm() < min_step || b.norm() < min_step || a.norm() == 0 || b.norm() == 0) {
        ++s.invalid;
        continue;
      }
      s.values.push_back(std::atan2(a.cross(b).norm(), a.dot(b)));
    }
    return s;
  }
};
static_assert(KinematicSeries<velocity_angle>);

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_VELOCITY_ANGLE_HPP
