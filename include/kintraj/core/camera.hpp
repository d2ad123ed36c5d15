#ifndef KINTRAJ_CORE_CAMERA_HPP
#define KINTRAJ_CORE_CAMERA_HPP

/// \file
/// The pinhole camera model: projection, back-projection, the projection's
/// Jacobian, and the depth scale of the sensor's integer depth images.

#include <cmath>
#include <concepts>
#include <string>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"

namespace kintraj {

/// A pinhole camera with focal lengths `fx, fy` and principal point `cx, cy` in
/// pixels (pixel centres at integer coordinates, x right, y down, z forward), and
/// the depth scale of its 16-bit depth images in units per metre (1000 for
/// millimetres, 5000 for the TUM RGB-D benchmark).
///
///   project(X) = (fx X/Z + cx, fy Y/Z + cy),   back_project(u, v, Z) = (Z (u-cx)/fx, Z (v-cy)/fy, Z).
/// Laws: project(back_project(u, v, Z)) == (u, v) for Z > 0.
template <std::floating_point T = double>
struct pinhole_camera {
  T fx = T(525);
  T fy = T(525);
  T cx = T(319.5);
  T cy = T(239.5);
  T depth_scale = T(1000);  ///< integer depth units per metre

  using vec2 = Eigen::Matrix<T, 2, 1>;
  using vec3 = Eigen::Matrix<T, 3, 1>;

  /// Throws `invalid_argument` unless fx, fy, depth_scale > 0 and all are finite.
  void validate() const {
    if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy)))
      throw invalid_argument("camera: focal lengths must be finite and > 0 (fx=" + std::to_string(fx) +
                             ", fy=" + std::to_string(fy) + ")");
    if (!(std::isfinite(cx) && std::isfinite(cy)))
      throw invalid_argument("camera: principal point must be finite");
    if (!(depth_scale > 0 && std::isfinite(depth_scale)))
      throw invalid_argument("camera: depth_scale must be finite and > 0 (got " + std::to_string(depth_scale) + ")");
  }

  /// The 3-D point (metres, camera frame) seen at pixel (u, v) with depth z metres.
  vec3 back_project(T u, T v, T z) const noexcept { return {z * (u - cx) / fx, z * (v - cy) / fy, z}; }

  /// The pixel of a point in front of the camera (precondition: X.z() > 0).
  vec2 project(const vec3& X) const noexcept { return {fx * X.x() / X.z() + cx, fy * X.y() / X.z() + cy}; }

  /// d project / d X at X (2x3): [[fx/Z, 0, -fx X/Z^2], [0, fy/Z, -fy Y/Z^2]].
  Eigen::Matrix<T, 2, 3> J_uv_X(const vec3& X) const noexcept {
    const T iz = T(1) / X.z();
    Eigen::Matrix<T, 2, 3> J;
    J << fx * iz, T(0), -fx * X.x() * iz * iz, T(0), fy * iz, -fy * X.y() * iz * iz;
    return J;
  }

  /// The camera of an image resampled by `s` (e.g. 0.5 for one pyramid level down),
  /// keeping pixel centres consistent: c' = (c + 0.5) s - 0.5.
  pinhole_camera scaled(T s) const noexcept { return scaled(s, s); }
  /// The same with its own factor per axis (an image resampled to W' x H' from W x H:
  /// sx = W' / W, sy = H' / H).
  pinhole_camera scaled(T sx, T sy) const noexcept {
    return {fx * sx, fy * sy, (cx + T(0.5)) * sx - T(0.5), (cy + T(0.5)) * sy - T(0.5), depth_scale};
  }

  /// The same camera with another scalar type.
  template <std::floating_point U>
  pinhole_camera<U> cast() const noexcept {
    return {U(fx), U(fy), U(cx), U(cy), U(depth_scale)};
  }

  bool operator==(const pinhole_camera&) const = default;
};

/// The Kinect v1 defaults (TUM RGB-D's advice for registered depth, 640x480).
template <std::floating_point T = double>
constexpr pinhole_camera<T> kinect_v1_camera() noexcept {
  return {T(525), T(525), T(319.5), T(239.5), T(1000)};
}

}  // namespace kintraj

#endif  // KINTRAJ_CORE_CAMERA_HPP
