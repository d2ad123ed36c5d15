#ifndef KINTRAJ_KINEMATICS_PATH_HPP
#define KINTRAJ_KINEMATICS_PATH_HPP

/// \file
/// Path conditioning shared by the kinematic estimators: Gaussian smoothing of
/// positions in time (all axes, or the depth alone), and arc-length resampling
/// (docs/kinematics.md, "Noise").

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"

namespace kintraj::kinematics {

/// Positions smoothed in time by a Gaussian of `sigma_frames` (truncated at 3 sigma,
/// weights renormalised near the ends).  `sigma_frames <= 0` returns a copy.
/// A linear filter with weights summing to one, so it commutes with rigid motions
/// and with scaling.
inline std::vector<Eigen::Vector3d> smooth_positions(const std::vector<Eigen::Vector3d>& p, double sigma_frames) {
  if (!(sigma_frames > 0) || p.size() < 2) return p;
  const int r = std::max(1, static_cast<int>(std::ceil(3 * sigma_frames)));
  std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
  for (int k = -r; k <= r; ++k) w[static_cast<std::size_t>(k + r)] = std::exp(-0.5 * k * k / (sigma_frames * sigma_frames));
  const int n = static_cast<int>(p.size());
  std::vector<Eigen::Vector3d> out(p.size());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    double ws = 0;
    for (int k = std::max(-r, -i); k <= std::min(r, n - 1 - i); ++k) {
      const double wk = w[static_cast<std::size_t>(k + r)];
      s += wk * p[static_cast<std::size_t>(i + k)];
      ws += wk;
    }
    out[static_cast<std::size_t>(i)] = s / ws;
  }
  return out;
}

/// The positions with their depth (z, camera coordinates) alone smoothed in time by a
/// Gaussian of `sigma_frames`, as `smooth_positions` smooths all three; x and y are kept.
/// Why the depth alone: a depth camera's noise is axial, and much larger than its lateral
/// noise (Kinect v1: sigma_z grows with z^2 and is about ten times the lateral sigma at
/// 1-4 m; Nguyen et al. 2012, core/sensor_noise.hpp), so the depth of a dense track needs a
/// wider filter than its image position.  `sigma_frames <= 0` returns a copy.
inline std::vector<Eigen::Vector3d> smooth_depth(const std::vector<Eigen::Vector3d>& p, double sigma_frames) {
  if (!(sigma_frames > 0) || p.size() < 2) return p;
  const auto s = smooth_positions(p, sigma_frames);
  std::vector<Eigen::Vector3d> out = p;
  for (std::size_t i = 0; i < p.size(); ++i) out[i].z() = s[i].z();
  return out;
}

/// Every trajectory with its depth smoothed (`smooth_depth`); ids, frames and pixels kept.
inline std::vector<trajectory> smooth_depth(const std::vector<trajectory>& tracks, double sigma_frames) {
  std::vector<trajectory> out = tracks;
  if (!(sigma_frames > 0)) return out;
  for (auto& t : out) t.points = smooth_depth(t.points, sigma_frames);
  return out;
}

/// The polyline through `p` resampled at equal arc-length steps `step_m` (metres),
/// starting at `p.front()`; the last partial step is dropped.  Repeated points are
/// skipped.  Throws `invalid_argument` unless `step_m > 0`.
inline std::vector<Eigen::Vector3d> resample_by_arc_length(const std::vector<Eigen::Vector3d>& p, double step_m) {
  if (!(step_m > 0)) throw invalid_argument("resample_by_arc_length: step must be > 0 metres");
  std::vector<Eigen::Vector3d> out;
  if (p.empty()) return out;
  out.push_back(p.front());
  double carry = 0;  // arc length travelled since the last output point
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector3d a = p[i - 1];
    const Eigen::Vector3d d = p[i] - a;
    const double len = d.norm();
    if (len == 0) continue;
    double s = step_m - carry;  // distance along this segment of the next output point
    while (s <= len) {
      out.push_back(a + (s / len) * d);
      s += step_m;
    }
    carry = len - (s - step_m);
  }
  return out;
}

/// The uniform Catmull-Rom spline through `p`, sampled `subdivisions` times per
/// segment (the original points are kept; end segments use a mirrored neighbour).
/// Resampling this C1 curve instead of the polyline keeps arc-length samples off the
/// straight chords, where three samples would be exactly collinear.  An affine
/// combination of the points, so it commutes with rigid motions and scaling.
inline std::vector<Eigen::Vector3d> densify_catmull_rom(const std::vector<Eigen::Vector3d>& p, int subdivisions) {
  if (p.size() < 3 || subdivisions <= 1) return p;
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = p.size();
  out.reserve((n - 1) * static_cast<std::size_t>(subdivisions) + 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3d p1 = p[i], p2 = p[i + 1];
    const Eigen::Vector3d p0 = i > 0 ? p[i - 1] : Eigen::Vector3d(2 * p1 - p2);
    const Eigen::Vector3d p3 = i + 2 < n ? p[i + 2] : Eigen::Vector3d(2 * p2 - p1);
    for (int k = 0; k < subdivisions; ++k) {
      const double t = static_cast<double>(k) / subdivisions, t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * (2 * p1 + (p2 - p0) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 + (3 * p1 - p0 - 3 * p2 + p3) * t3));
    }
  }
  out.push_back(p.back());
  return out;
}

/// Total length of the polyline through `p` (metres).
inline double arc_length(const std::vector<Eigen::Vector3d>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_PATH_HPP
