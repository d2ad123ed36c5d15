#ifndef KINTRAJ_TESTS_PIPELINE_PLANES_HPP
#define KINTRAJ_TESTS_PIPELINE_PLANES_HPP

/// \file
/// The pipeline tests' moving scene: a textured plane translating at constant velocity.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/rgbd_frame.hpp"

namespace kintraj::testing_support {

// A fronto-parallel textured plane at depth z0 translating by `t` metres per frame
// (x, y, z); frame k sees the texture of the plane's own coordinates, so brightness
// constancy holds exactly and the true scene flow is t everywhere.
inline std::vector<kintraj::rgbd_frame> translating_plane(int frames, const Eigen::Vector3d& t, int w = 96, int h = 72) {
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(w / 640.0);
  const double z0 = 1.5;
  auto texture = [](double X, double Y) {
    return 0.5 + 0.18 * std::sin(23 * X + 3 * Y) * std::cos(19 * Y - 5 * X) + 0.12 * std::sin(41 * X * Y + 7 * Y);
  };
  std::vector<kintraj::rgbd_frame> out;
  for (int k = 0; k < frames; ++k) {
    kintraj::rgbd_frame f;
    f.camera = cam;
    f.timestamp_s = k / 30.0;
    f.intensity = kintraj::image<float>(w, h);
    f.depth_m = kintraj::image<float>(w, h);
    const double z = z0 + k * t.z();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d P = cam.back_project(x, y, z);
        f.intensity(x, y) = static_cast<float>(texture(P.x() - k * t.x(), P.y() - k * t.y()));
        f.depth_m(x, y) = static_cast<float>(z);
      }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace kintraj::testing_support

#endif  // KINTRAJ_TESTS_PIPELINE_PLANES_HPP
