#ifndef KINTRAJ_KINEMATICS_BODY_FRAME_HPP
#define KINTRAJ_KINEMATICS_BODY_FRAME_HPP

/// \file
/// Skeleton joint trajectories in a body frame, and per-window features of joint
/// paths that are invariant to where the person stands and how tall they are:
/// `body_frame` (a similarity transform q = R (p - o) / s estimated from the
/// hip centre, shoulder centre and both shoulders), `centroid`, `displacement` and
/// `displacement_shape<S>` (Wang et al. 2013's normalised displacement sequence,
/// over S segments of the window).  docs/kinematics.md, "Skeletons".

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kintraj/core/error.hpp"
#include "kintraj/kinematics/concepts.hpp"

namespace kintraj::kinematics {

/// The joints (track ids) that define a body frame; defaults: Kinect SDK v1 order
/// (0 hip centre, 2 shoulder centre, 4 left shoulder, 8 right shoulder).
struct skeleton_layout {
  std::int64_t origin = 0;          ///< hip centre: the frame's origin
  std::int64_t top = 2;             ///< shoulder centre: |top - origin| is the body length
  std::int64_t left = 4;            ///< left shoulder
  std::int64_t right = 8;           ///< right shoulder: right - left gives the lateral axis
  Eigen::Vector3d up{0, 1, 0};      ///< the vertical in sensor coordinates (Kinect: +y)
};

/// A similarity transform q = R (p - origin) / scale.  Rows of R: the lateral axis
/// (left to right shoulder, made orthogonal to `up`), the vertical, and their cross
/// product (facing direction); scale: the mean hip-centre to shoulder-centre length.
struct body_frame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1;

  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return rotation * (p - origin) / scale; }

  /// The trajectory in body coordinates (id, frames and pixels kept).
  trajectory apply(const trajectory& t) const {
    trajectory out = t;
    for (auto& p : out.points) p = (*this)(p);
    return out;
  }
  std::vector<trajectory> apply(const std::vector<trajectory>& ts) const {
    std::vector<trajectory> out;
    out.reserve(ts.size());
    for (const auto& t : ts) out.push_back(apply(t));
    return out;
  }
};

/// The body frame of one sample from its joint tracks: origin o = mean hip-centre
/// position over the frames (so motion of the whole body, e.g. ducking, stays in the
/// joint paths); vertical u = `layout.up` normalised; lateral x = mean(right - left)
/// minus its component along u, normalised; z = x cross u; scale = mean |top - origin|.
/// The frame moves with the skeleton: for p -> s Q p + t (Q a rotation about `up`,
/// s > 0) the body coordinates of every joint are unchanged.  Throws
/// `invalid_argument` if a layout joint is missing, the tracks of the four joints
/// differ in length, or the shoulders or the body length are degenerate.
inline body_frame estimate_body_frame(const std::vector<trajectory>& tracks, const skeleton_layout& layout = {}) {
  auto find = [&](std::int64_t id) -> const trajectory& {
    for (const auto& t : tracks)
      if (t.id == id && !t.empty()) return t;
    throw invalid_argument("estimate_body_frame: no track for joint " + std::to_string(id));
  };
  const trajectory &o = find(layout.origin), &top = find(layout.top), &l = find(layout.left), &r = find(layout.right);
  if (o.size() != top.size() || o.size() != l.size() || o.size() != r.size())
    throw invalid_argument("estimate_body_frame: the layout joints' tracks differ in length");
  const double un = layout.up.norm();
  if (!(un > 0) || !std::isfinite(un)) throw invalid_argument("estimate_body_frame: 'up' must be a finite non-zero vector");
  const Eigen::Vector3d u = layout.up / un;
  Eigen::Vector3d mean_o = Eigen::Vector3d::Zero(), lateral = Eigen::Vector3d::Zero();
  double length = 0;
  for (std::size_t i = 0; i < o.size(); ++i) {
    mean_o += o.points[i];
    lateral += r.points[i] - l.points[i];
    length += (top.points[i] - o.points[i]).norm();
  }
  const double n = static_cast<double>(o.size());
  body_frame f;
  f.origin = mean_o / n;
  f.scale = length / n;
  lateral /= n;
  lateral -= lateral.dot(u) * u;
  if (!(lateral.norm() > 1e-9 * (1 + f.scale)) || !(f.scale > 0) || !std::isfinite(f.scale))
    throw invalid_argument("estimate_body_frame: degenerate shoulders or body length");
  const Eigen::Vector3d x = lateral.normalized();
  f.rotation.row(0) = x.transpose();
  f.rotation.row(1) = u.transpose();
  f.rotation.row(2) = x.cross(u).transpose();
  return f;
}

/// The mean position of a window, (1/n) sum_i p_i (body units in a body frame).
struct centroid {
  static constexpr int dimension = 3;
  static constexpr int min_points = 1;
  static Eigen::Vector3d mirror_parity() { return {-1, 1, 1}; }  ///< x negated with the path's
  Eigen::Vector3d operator()(const trajectory& t) const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (const auto& p : t.points) s += p;
    return t.empty() ? s : Eigen::Vector3d(s / static_cast<double>(t.size()));
  }
};
static_assert(MirrorSymmetricFeature<centroid>);

/// The net displacement of a window, p_last - p_first (zero for fewer than 2 points).
struct displacement {
  static constexpr int dimension = 3;
  static constexpr int min_points = 2;
  static Eigen::Vector3d mirror_parity() { return {-1, 1, 1}; }  ///< x negated with the path's
  Eigen::Vector3d operator()(const trajectory& t) const {
    return t.size() < 2 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(t.points.back() - t.points.front());
  }
};
static_assert(MirrorSymmetricFeature<displacement>);

/// Wang et al. 2013's trajectory shape on S segments: the window's n points cut at
/// indices b_k = round(k (n - 1) / S), k = 0..S; D_k = p_{b_k} - p_{b_{k-1}}; the
/// feature is (D_1, ..., D_S) / sum_k |D_k| (3 S numbers, zero if the point did not
/// move).  Invariant to translation and scale of the path, rotated with it; S = n - 1
/// is Wang's per-frame displacement sequence.
template <int S>
struct displacement_shape {
  static_assert(S >= 1);
  static constexpr int dimension = 3 * S;
  static constexpr int min_points = S + 1;
  /// Each displacement's x negated with the path's (the total length is unchanged).
  static Eigen::Matrix<double, 3 * S, 1> mirror_parity() {
    Eigen::Matrix<double, 3 * S, 1> p = Eigen::Matrix<double, 3 * S, 1>::Ones();
    for (int k = 0; k < S; ++k) p(3 * k) = -1;
    return p;
  }
  Eigen::Matrix<double, 3 * S, 1> operator()(const trajectory& t) const {
    Eigen::Matrix<double, 3 * S, 1> out = Eigen::Matrix<double, 3 * S, 1>::Zero();
    if (t.size() < 2) return out;
    const double last = static_cast<double>(t.size() - 1);
    double total = 0;
    auto at = [&](int k) { return static_cast<std::size_t>(std::lround(k * last / S)); };
    for (int k = 1; k <= S; ++k) {
      const Eigen::Vector3d d = t.points[at(k)] - t.points[at(k - 1)];
      out.template segment<3>(3 * (k - 1)) = d;
      total += d.norm();
    }
    if (!(total > 0)) return Eigen::Matrix<double, 3 * S, 1>::Zero();
    return out / total;
  }
};
static_assert(MirrorSymmetricFeature<displacement_shape<5>>);

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_BODY_FRAME_HPP
