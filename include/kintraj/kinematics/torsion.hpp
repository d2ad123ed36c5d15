#ifndef KINTRAJ_KINEMATICS_TORSION_HPP
#define KINTRAJ_KINEMATICS_TORSION_HPP

/// \file
/// `torsion`: Boutin's four-point estimator (Boutin 2000, "Numerically invariant
/// signature curves", Int. J. Comput. Vision 40(3)), averaged forward/backward.
/// Replaces Castillo et al.'s Eq. 5, whose tau = 6H / kappa has units of m^2.

#include <cmath>
#include <optional>

#include <Eigen/Geometry>

#include "kintraj/kinematics/concepts.hpp"
#include "kintraj/kinematics/curvature.hpp"
#include "kintraj/kinematics/path.hpp"

namespace kintraj::kinematics {

/// One-sided four-point torsion (1/m) of p0, p1, p2, p3 (Boutin 2000):
///   tau = 6 H / (d e f kappa),
/// H = signed height of p3 over the plane of p0, p1, p2
///   = det(p1 - p0, p2 - p0, p3 - p0) / |(p1 - p0) x (p2 - p0)|,
/// d, e, f = |p3 - p0|, |p3 - p1|, |p3 - p2|, kappa = circle_curvature(p0, p1, p2).
/// First order in the sampling step.  Positive for a right-handed helix.
/// nullopt where p0, p1, p2 are nearly collinear: the height of p1 over the chord
/// p0 p2 is below `min_height_m` (then the plane, and tau, are noise).
inline std::optional<double> boutin_torsion_one_sided(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                      const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                                                      double min_height_m) noexcept {
  const Eigen::Vector3d u = p1 - p0, w = p2 - p0;
  const Eigen::Vector3d n = u.cross(w);
  const double nn = n.norm();
  const double chord = w.norm();
  if (chord == 0 || !(nn / chord > min_height_m) || nn == 0) return std::nullopt;
  const double H = n.dot(p3 - p0) / nn;
  const double kappa = circle_curvature(p0, p1, p2);
  const double def = (p3 - p0).norm() * (p3 - p1).norm() * (p3 - p2).norm();
  if (!(def > 0) || !(kappa > 0)) return std::nullopt;
  return 6 * H / (def * kappa);
}

/// Second-order four-point torsion: the mean of the one-sided estimate on
/// (p0, p1, p2, p3) and on the reversed points (p3, p2, p1, p0) (torsion does not
/// change sign when a curve is reversed; the first-order errors cancel).  nullopt
/// if either side is undefined.
inline std::optional<double> boutin_torsion(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                            const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                                            double min_height_m) noexcept {
  const auto f = boutin_torsion_one_sided(p0, p1, p2, p3, min_height_m);
  const auto b = boutin_torsion_one_sided(p3, p2, p1, p0, min_height_m);
  if (!f || !b) return std::nullopt;
  return 0.5 * (*f + *b);
}

/// Torsion per arc-length step, 1/m: `boutin_torsion` of consecutive quadruples of
/// the path smoothed in time, interpolated by a Catmull-Rom spline and resampled
/// every `step_m` metres.  Quadruples whose
/// triangles are nearly collinear (height below `min_height_m`, a noise-aware
/// threshold: the residual position noise after smoothing) are invalid and counted.
/// Scaling the trajectory, `step_m` and `min_height_m` by s scales values by 1 / s.
struct torsion {
  static constexpr const char* name = "torsion";
  static constexpr int mirror_sign = -1;  ///< a pseudo-scalar: a mirror negates it (MirrorSymmetricSeries)
  double smoothing_sigma_frames = 1.5;  ///< Gaussian smoothing in time (frames); 0 = none
  double step_m = 0.01;                 ///< arc-length resampling step (metres)
  double min_height_m = 2e-4;           ///< collinearity threshold (metres)
  int subdivisions = 8;                 ///< Catmull-Rom samples per frame before resampling

  feature_series operator()(const trajectory& t) const {
    const auto q = resample_by_arc_length(densify_catmull_rom(smooth_positions(t.points, smoothing_sigma_frames), subdivisions), step_m);
    feature_series s;
    for (std::size_t i = 3; i < q.size(); ++i) {
      if (const auto tau = boutin_torsion(q[i - 3], q[i - 2], q[i - 1], q[i], min_height_m)) s.values.push_back(*tau);
      else ++s.invalid;
    }
    return s;
  }
};
static_assert(KinematicSeries<torsion>);

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_TORSION_HPP
