#ifndef KINTRAJ_CORE_TRAJECTORY_HPP
#define KINTRAJ_CORE_TRAJECTORY_HPP

/// \file
/// `trajectory`: one tracked point through consecutive frames (3D+t).

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace kintraj {

/// A point followed through consecutive frames `start_frame, start_frame + 1, ...`.
/// `points[i]` is its 3-D position (metres, camera frame of that frame) and
/// `pixels[i]` its image position (pixels) in frame `start_frame + i`.
/// Invariant: `pixels` is empty (pixel positions unknown, e.g. skeleton joints)
/// or has the size of `points`.
struct trajectory {
  std::int64_t id = 0;
  int start_frame = 0;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2f> pixels;

  std::size_t size() const noexcept { return points.size(); }
  bool empty() const noexcept { return points.empty(); }
  int end_frame() const noexcept { return start_frame + static_cast<int>(points.size()); }  ///< one past the last
};

}  // namespace kintraj

#endif  // KINTRAJ_CORE_TRAJECTORY_HPP
