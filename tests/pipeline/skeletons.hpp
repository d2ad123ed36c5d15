#ifndef KINTRAJ_TESTS_PIPELINE_SKELETONS_HPP
#define KINTRAJ_TESTS_PIPELINE_SKELETONS_HPP

/// \file
/// The pipeline tests' synthetic skeleton: 20 joints with Kinect v1 ids whose left arm draws a
/// gesture (feature_spec.cpp, model_file.cpp).

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/trajectory.hpp"

namespace kintraj::testing_support {

/// The shape the left arm of skeleton_video() draws.
enum class skeleton_gesture { circle, swipe };

/// A 20-joint skeleton (Kinect v1 ids: 0 hip centre, 2 shoulder centre, 4 and 8 the
/// shoulders) over `n` frames, metres; the left arm (joints 5-7, joint 4 + k `size` units of the
/// shape) draws `g` at `w` radians per frame from phase 0.3 `seed`: a circle of a slowly
/// tilting plane, or a horizontal swipe that drifts in depth.  The whole body sways by 1 mm
/// (phase `seed`), so no joint is perfectly still.
inline std::vector<trajectory> skeleton_video(int n, skeleton_gesture g = skeleton_gesture::circle,
                                              double w = 0.2, double size = 0.1, int seed = 0) {
  std::vector<trajectory> out;
  for (int j = 0; j < 20; ++j) {
    trajectory t;
    t.id = j;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p(0.02 * (j % 5) - 0.04, 0.05 * j - 0.3, 2.5 + 0.003 * j);
      if (j == 4) p = {-0.2, 0.4, 2.5};
      if (j == 8) p = {0.2, 0.4, 2.5};
      if (j == 2) p = {0, 0.45, 2.5};
      if (j == 0) p = {0, 0, 2.5};
      const double a = w * i + 0.3 * seed;
      const Eigen::Vector3d arm = g == skeleton_gesture::circle
                                      ? Eigen::Vector3d(std::cos(a), std::sin(a), 0.1 * std::sin(0.5 * a))
                                      : Eigen::Vector3d(1.5 * std::sin(a), 0.05 * std::sin(3 * a), 0.02 * a);
      if (j >= 5 && j <= 7) p += (j - 4) * size * arm;
      p += 0.001 * Eigen::Vector3d(std::sin(0.3 * i + j + seed), std::cos(0.5 * i), 0);
      t.points.push_back(p);
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace kintraj::testing_support

#endif
