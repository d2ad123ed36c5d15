#ifndef KINTRAJ_FLOW_RIGID_FLOW_HPP
#define KINTRAJ_FLOW_RIGID_FLOW_HPP

/// \file
/// The scene flow of a static scene seen by a moving camera: every point moves by one rigid
/// motion.  The reference flow of real pairs without per-pixel ground truth (the TUM pair of
/// docs/scene_flow.md, whose motion comes from `flow/rgbd_odometry.hpp`).

#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/scene_flow_field.hpp"

namespace kintraj::flow {

/// A rigid motion of points, X' = R X + t (metres).  As the motion between two frames it
/// maps frame t's camera coordinates of a static point to frame t+1's: the *inverse* of the
/// camera's own motion (if camera t+1 sits at pose C in frame t's coordinates, X_t = C X_{t+1},
/// so X_{t+1} = C^-1 X_t).  OpenCV's odometry returns exactly this matrix
/// (`cv::rgbd::Odometry::compute`: dst_p = Rt src_p with src = frame t).
/// Class invariant: R is a rotation (callers that build it by hand keep it one).
struct rigid_motion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  ///< metres

  Eigen::Vector3d operator()(const Eigen::Vector3d& X) const noexcept { return R * X + t; }
  rigid_motion inverse() const noexcept { return {R.transpose(), -(R.transpose() * t)}; }
  /// Rotation angle, radians.
  double angle_rad() const noexcept { return Eigen::AngleAxisd(R).angle(); }
  /// From a 4x4 homogeneous matrix [R t; 0 1].
  static rigid_motion from_matrix(const Eigen::Matrix4d& M) {
    return {M.topLeftCorner<3, 3>(), M.topRightCorner<3, 1>()};
  }
};

/// v(x) = T(X) - X with X = back_project(x, Z_t(x)): the scene flow (camera frame of t,
/// metres per frame) of every pixel of frame t with depth, when the whole scene moves by `T`
/// relative to the camera (`rigid_motion`: frame t coordinates to frame t+1's).  NaN where
/// `depth_t` is NaN.  So project(X + v) is the pixel of frame t+1 where the point is seen,
/// as for every scene flow in kintraj (docs/scene_flow.md, "The energy").
inline scene_flow_field rigid_scene_flow(const image<float>& depth_t, const pinhole_camera<double>& camera,
                                         const rigid_motion& T) {
  scene_flow_field v(depth_t.width(), depth_t.height());
  for (int y = 0; y < depth_t.height(); ++y)
    for (int x = 0; x < depth_t.width(); ++x) {
      const double z = depth_t(x, y);
      if (std::isnan(z)) continue;
      const Eigen::Vector3d X = camera.back_project(x, y, z);
      v.set(x, y, (T(X) - X).cast<float>());
    }
  return v;
}

/// The pixels a rigid reference flow scores (255 = scored, 0 = not): depth in frame t, the
/// moved point P = T(X) in front of the camera and projecting inside the image and, when
/// `depth_t1` is given, visible in frame t+1: its depth there (nearest pixel) is measured and
/// within `tolerance_m` of P.z.  So, as Middlebury's non-occluded mask, the scored pixels are
/// the ones that both frames see.
inline image<std::uint8_t> rigid_reference_mask(const image<float>& depth_t, const pinhole_camera<double>& camera,
                                                const rigid_motion& T, const image<float>* depth_t1 = nullptr,
                                                double tolerance_m = 0.05) {
  const int w = depth_t.width(), h = depth_t.height();
  image<std::uint8_t> m(w, h, std::uint8_t{0});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double z = depth_t(x, y);
      if (std::isnan(z)) continue;
      const Eigen::Vector3d P = T(camera.back_project(x, y, z));
      if (!(P.z() > 0)) continue;
      const Eigen::Vector2d u = camera.project(P);
      if (!(u.x() >= 0 && u.y() >= 0 && u.x() <= w - 1 && u.y() <= h - 1)) continue;
      if (depth_t1) {
        const double z1 = (*depth_t1)(static_cast<int>(std::lround(u.x())), static_cast<int>(std::lround(u.y())));
        if (!(std::abs(z1 - P.z()) <= tolerance_m)) continue;
      }
      m(x, y) = 255;
    }
  return m;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_RIGID_FLOW_HPP
