#ifndef KINTRAJ_FLOW_RGBD_ODOMETRY_HPP
#define KINTRAJ_FLOW_RGBD_ODOMETRY_HPP

/// \file
/// The rigid motion between two RGB-D frames of a static scene, by OpenCV's RGB-D odometry
/// (contrib module rgbd: link `opencv_rgbd`).  The source of the reference flow of the real
/// TUM pair (docs/scene_flow.md, "Accuracy on real Kinect frames").  Not in the umbrella
/// header, so that kintraj's users do not need the contrib module.

#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/flow/rigid_flow.hpp"
#include "kintraj/opencv/convert.hpp"

namespace kintraj::flow {

/// Which of OpenCV's odometries: photometric + depth (Steinbruecker, Sturm, Cremers 2011) or
/// ICP on the depth (Newcombe et al. 2011, point-to-plane).
enum class odometry_method { rgbd, icp };

/// The motion T with X_{t+1} = T(X_t) for the static points of both frames (the inverse of the
/// camera's motion; `rigid_motion`), estimated by `cv::rgbd::RgbdOdometry` (or
/// `RgbdICPOdometry`) with OpenCV's defaults for depth range (0-4 m), iterations and point
/// selection, and bounds of 1 m and 30 degrees on the motion.  Throws `kintraj::error` when OpenCV reports no solution, `invalid_argument` on
/// frames of different sizes.
inline rigid_motion estimate_rigid_motion(const rgbd_frame& t, const rgbd_frame& t1,
                                          odometry_method method = odometry_method::rgbd) {
  if (t.width() != t1.width() || t.height() != t1.height())
    throw invalid_argument("estimate_rigid_motion: frames differ in size");
  const auto& c = t.camera;
  const cv::Mat K = (cv::Mat_<float>(3, 3) << static_cast<float>(c.fx), 0.f, static_cast<float>(c.cx), 0.f,
                     static_cast<float>(c.fy), static_cast<float>(c.cy), 0.f, 0.f, 1.f);
  auto depth = [](const image<float>& Z) {
    cv::Mat d(Z.height(), Z.width(), CV_32F);
    for (int y = 0; y < Z.height(); ++y)
      for (int x = 0; x < Z.width(); ++x) d.at<float>(y, x) = std::isnan(Z(x, y)) ? 0.f : Z(x, y);
    return d;
  };
  const cv::Mat a = intensity_to_mat8(t.intensity), b = intensity_to_mat8(t1.intensity);
  const cv::Mat za = depth(t.depth_m), zb = depth(t1.depth_m);
  const cv::Mat ma(za.size(), CV_8U, cv::Scalar(255)), mb(zb.size(), CV_8U, cv::Scalar(255));
  // OpenCV rejects motions above 15 cm or 15 degrees per pair by default (a sanity bound for
  // 30 Hz video); the pairs scored here are further apart, so the bounds are 1 m and 30 degrees.
  cv::Ptr<cv::rgbd::Odometry> odo;
  if (method == odometry_method::icp) {
    auto icp = cv::rgbd::RgbdICPOdometry::create(K);
    icp->setMaxTranslation(1.0);
    icp->setMaxRotation(30.0);
    odo = icp;
  } else {
    auto rgbd = cv::rgbd::RgbdOdometry::create(K);
    rgbd->setMaxTranslation(1.0);
    rgbd->setMaxRotation(30.0);
    odo = rgbd;
  }
  cv::Mat Rt;
  if (!odo->compute(a, za, ma, b, zb, mb, Rt)) throw error("estimate_rigid_motion: the odometry found no motion");
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) M(i, j) = Rt.at<double>(i, j);
  return rigid_motion::from_matrix(M);
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_RGBD_ODOMETRY_HPP
