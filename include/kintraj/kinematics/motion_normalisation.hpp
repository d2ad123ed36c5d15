#ifndef KINTRAJ_KINEMATICS_MOTION_NORMALISATION_HPP
#define KINTRAJ_KINEMATICS_MOTION_NORMALISATION_HPP

/// \file
/// `motion_normaliser`: the dense-track counterpart of `body_frame` (which needs skeleton
/// joints): rescales a video's trajectories to a nominal gesture size and tempo, so the
/// kinematic descriptors of a small, slow person and of a tall, quick one compare.
/// docs/kinematics.md, "Scale and tempo".

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/kinematics/path.hpp"
#include "kintraj/core/trajectory.hpp"

namespace kintraj::kinematics {

/// A similarity in space and a change of clock for one video's trajectories:
///   p' = centre + (p - centre) * (reference_extent_m / extent_m)        (space)
///   fps' = fps * (reference_speed_mps / speed_mps) * (extent_m / reference_extent_m)   (time)
/// so that after it the video's motion has extent `reference_extent_m` and typical speed
/// `reference_speed_mps`, whatever the person's size, distance and tempo.
/// extent_m: the median distance of all the video's points to their per-axis median (robust
/// to the few tracks off the moving body); speed_mps: the median over tracks of the mean speed of
/// the track smoothed as the descriptors smooth it (fps |p_{i+1} - p_i|).  Scaling a video's
/// points by k leaves p' unchanged up to the centre (tested); playing it at another tempo changes
/// fps' so speeds are unchanged (tested).  The reference values are unit choices (a hand gesture
/// of about 10 cm at 0.5 m/s), which keep the descriptors' metric parameters (1 cm arc-length
/// step, 5 cm/s minimum speed) at their meaning for a typical gesture.
struct motion_normaliser {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double extent_m = 0.1;            ///< the video's spatial scale, metres
  double speed_mps = 0.5;           ///< the video's typical speed, m/s
  double reference_extent_m = 0.1;  ///< the extent after normalisation, metres
  double reference_speed_mps = 0.5; ///< the typical speed after normalisation, m/s

  double scale() const noexcept { return reference_extent_m / extent_m; }

  /// The trajectories with their points mapped (pixels and ids kept).
  std::vector<trajectory> apply(const std::vector<trajectory>& tracks) const {
    std::vector<trajectory> out = tracks;
    const double k = scale();
    for (auto& t : out)
      for (auto& p : t.points) p = centre + (p - centre) * k;
    return out;
  }

  /// The frame rate at which normalised speeds come out: fps * (reference speed / speed) / scale().
  double fps_for(double fps) const noexcept { return fps * reference_speed_mps / speed_mps / scale(); }
};

/// The normaliser of a video's trajectories at `fps` (smoothing as the descriptors:
/// `smoothing_sigma_frames`).  A video without a usable track (no point, or no motion) gets
/// the identity (extent and speed equal to the references).  Throws `invalid_argument` unless fps > 0.
inline motion_normaliser estimate_motion_normaliser(const std::vector<trajectory>& tracks, double fps,
                                                    double smoothing_sigma_frames = 1.5) {
  if (!(fps > 0)) throw invalid_argument("estimate_motion_normaliser: fps must be > 0");
  motion_normaliser m;
  std::vector<double> axis[3];
  for (const auto& t : tracks)
    for (const auto& p : t.points)
      if (p.allFinite())
        for (int a = 0; a < 3; ++a) axis[a].push_back(p(a));
  if (axis[0].empty()) return m;
  // The median, the mean of the two middle values for an even count (so that it commutes with
  // negation: the normaliser of mirrored tracks is the mirrored normaliser, kinematics/mirror.hpp).
  auto median = [](std::vector<double> v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2 == 1) return *mid;
    return 0.5 * (*mid + *std::max_element(v.begin(), mid));
  };
  for (int a = 0; a < 3; ++a) m.centre(a) = median(axis[a]);
  std::vector<double> distance;
  for (const auto& t : tracks)
    for (const auto& p : t.points)
      if (p.allFinite()) distance.push_back((p - m.centre).norm());
  std::vector<double> speeds;
  for (const auto& t : tracks) {
    if (t.points.size() < 2) continue;
    const auto s = smooth_positions(t.points, smoothing_sigma_frames);
    double path = 0;
    for (std::size_t i = 1; i < s.size(); ++i) path += (s[i] - s[i - 1]).norm();
    if (std::isfinite(path)) speeds.push_back(fps * path / static_cast<double>(s.size() - 1));
  }
  const double extent = median(distance), speed = speeds.empty() ? 0.0 : median(speeds);
  if (extent > 0 && speed > 0 && std::isfinite(extent) && std::isfinite(speed)) {
    m.extent_m = extent;
    m.speed_mps = speed;
  }
  return m;
}

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_MOTION_NORMALISATION_HPP
