#ifndef KINTRAJ_KINEMATICS_CURVATURE_HPP
#define KINTRAJ_KINEMATICS_CURVATURE_HPP

/// \file
/// `curvature`: the circle through three consecutive points (Castillo et al.,
/// Eq. 4; Calabi et al. 1998) on an arc-length resampling of the smoothed path.

#include <Eigen/Geometry>

#include "kintraj/kinematics/concepts.hpp"
#include "kintraj/kinematics/path.hpp"

namespace kintraj::kinematics {

/// Curvature (1/m) of the circle through a, b, c:
///   kappa = 2 |u x v| / (|u| |v| |u + v|),  u = b - a, v = c - b
/// (1 / circumradius = 4 area / product of the sides), in this form stable for
/// nearly collinear points.  Collinear points give 0; a repeated point gives 0.
inline double circle_curvature(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) noexcept {
  const Eigen::Vector3d u = b - a, v = c - b;
  const double den = u.norm() * v.norm() * (u + v).norm();
  return den > 0 ? 2 * u.cross(v).norm() / den : 0.0;
}

/// Curvature per arc-length step, 1/m: `circle_curvature` of consecutive triples of
/// the path smoothed in time (`smoothing_sigma_frames`), interpolated by a Catmull-Rom
/// spline (`densify_catmull_rom`) and resampled every
/// `step_m` metres (several noise sigmas, so that sensor noise does not dominate
/// the turning between samples).  A path shorter than 2 steps gives no samples.
/// Scaling the trajectory and `step_m` by s scales every value by 1 / s.
struct curvature {
  static constexpr const char* name = "curvature";
  static constexpr int mirror_sign = 1;  ///< a true scalar: a mirror keeps it (MirrorSymmetricSeries)
  double smoothing_sigma_frames = 1.5;  ///< Gaussian smoothing in time (frames); 0 = none
  double step_m = 0.01;                 ///< arc-length resampling step (metres)
  int subdivisions = 8;                 ///< Catmull-Rom samples per frame before resampling

  feature_series operator()(const trajectory& t) const {
    const auto q = resample_by_arc_length(densify_catmull_rom(smooth_positions(t.points, smoothing_sigma_frames), subdivisions), step_m);
    feature_series s;
    for (std::size_t i = 2; i < q.size(); ++i) s.values.push_back(circle_curvature(q[i - 2], q[i - 1], q[i]));
    return s;
  }
};
static_assert(KinematicSeries<curvature>);

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_CURVATURE_HPP
