#ifndef KINTRAJ_SYNTH_BODY_HPP
#define KINTRAJ_SYNTH_BODY_HPP

/// \file
/// The articulated person: body measurements from stature (Winter 2009 segment
/// ratios), analytic two-link arm inverse kinematics (shoulder-elbow-wrist), and
/// the primitives (ellipsoids and capsules) of a posed body for the ray caster.
///
/// Body frame: axes parallel to the camera's when the person faces the camera
/// (x toward the image's right, y down, z away from the camera), origin on the
/// floor below the trunk.  A point at height h above the floor has y = -h; the
/// person looks along -z, so their right side is at -x.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kintraj/core/error.hpp"
#include "kintraj/synth/random.hpp"
#include "kintraj/synth/render.hpp"

namespace kintraj::synth {

/// Which arm.
enum class side : int { right = 0, left = 1 };

/// The lateral sign of a side in the body frame: right = -1, left = +1.
constexpr double lateral_sign(side s) noexcept { return s == side::right ? -1.0 : 1.0; }
constexpr side other(side s) noexcept { return s == side::right ? side::left : side::right; }

/// A person's build and clothing.  Segment lengths follow Winter (2009, Fig. 4.1)
/// as fractions of stature H: upper arm 0.186 H, forearm 0.146 H, hand 0.108 H,
/// shoulder height 0.818 H, hip height 0.530 H, chin 0.870 H.
struct body_shape {
  double stature_m = 1.75;  ///< H
  double girth = 1.0;       ///< multiplies trunk and limb breadth and depth
  bool short_sleeves = false;
  Eigen::Vector3f shirt{60.f, 90.f, 150.f};  ///< linear 8-bit units, R G B
  Eigen::Vector3f skin{205.f, 160.f, 130.f};
  Eigen::Vector3f trousers{55.f, 55.f, 70.f};
  Eigen::Vector3f hair{50.f, 35.f, 25.f};
  std::uint64_t texture_seed = 1;

  double k() const noexcept { return stature_m / 1.75; }  ///< breadth scale relative to a 1.75 m adult
  double upper_arm_m() const noexcept { return 0.186 * stature_m; }
  double forearm_m() const noexcept { return 0.146 * stature_m; }
  double hand_m() const noexcept { return 0.108 * stature_m; }
  double shoulder_height_m() const noexcept { return 0.818 * stature_m; }
  double shoulder_half_width_m() const noexcept { return 0.100 * stature_m; }
  double hip_height_m() const noexcept { return 0.530 * stature_m; }

  /// Throws `invalid_argument` unless 1.0 m <= stature <= 2.3 m and 0.6 <= girth <= 1.6.
  void validate() const {
    if (!(stature_m >= 1.0 && stature_m <= 2.3)) throw invalid_argument("body_shape: stature_m must lie in [1.0, 2.3]");
    if (!(girth >= 0.6 && girth <= 1.6)) throw invalid_argument("body_shape: girth must lie in [0.6, 1.6]");
  }

  /// The shoulder joint centre of a side, body frame.
  Eigen::Vector3d shoulder(side s) const noexcept {
    return {lateral_sign(s) * shoulder_half_width_m(), -shoulder_height_m(), 0.0};
  }
};

/// One arm's pose in the body frame.
struct arm_pose {
  Eigen::Vector3d shoulder = Eigen::Vector3d::Zero();
  Eigen::Vector3d elbow = Eigen::Vector3d::Zero();
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();
  Eigen::Vector3d bend_axis = Eigen::Vector3d::UnitX();  ///< unit elbow hinge axis (normal of the arm plane)
  double twist_rad = 0;  ///< hand rotation about the forearm axis (the forearm's surface turns by half)
};

/// Two-link inverse kinematics: the arm with upper arm `l1` and forearm `l2` whose
/// wrist reaches `target` (or the nearest reachable point on the shoulder-target
/// line), elbow on the side of `pole`.  With n = (target - S) / |target - S| and
/// d = |wrist - S| clamped into [|l1 - l2|, l1 + l2] (less 1e-6 relative):
///   a = (l1^2 - l2^2 + d^2) / (2 d),  r = sqrt(l1^2 - a^2),  elbow = S + a n + r u,
/// u the unit component of `pole` orthogonal to n (law of cosines on the triangle
/// shoulder-elbow-wrist); bend axis = n x u.  Preconditions: l1, l2 > 0; `pole`
/// not parallel to n.
inline arm_pose solve_arm_ik(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& target, double l1, double l2,
                             const Eigen::Vector3d& pole, double twist_rad = 0) {
  if (!(l1 > 0 && l2 > 0)) throw invalid_argument("solve_arm_ik: segment lengths must be > 0");
  arm_pose a;
  a.shoulder = shoulder;
  a.twist_rad = twist_rad;
  Eigen::Vector3d to = target - shoulder;
  double dist = to.norm();
  const Eigen::Vector3d n = dist > 1e-9 ? Eigen::Vector3d(to / dist) : Eigen::Vector3d(0, 1, 0);
  const double dmin = std::abs(l1 - l2) * (1 + 1e-6) + 1e-9, dmax = (l1 + l2) * (1 - 1e-6);
  dist = std::clamp(dist, dmin, dmax);
  Eigen::Vector3d u = pole - pole.dot(n) * n;
  if (u.norm() < 1e-9) u = n.unitOrthogonal();
  u.normalize();
  const double along = (l1 * l1 - l2 * l2 + dist * dist) / (2 * dist);
  const double r = std::sqrt(std::max(0.0, l1 * l1 - along * along));
  a.wrist = shoulder + dist * n;
  a.elbow = shoulder + along * n + r * u;
  a.bend_axis = n.cross(u).normalized();
  return a;
}

/// A posed person: body-to-camera rigid motion (X_cam = R X_body + t) and both arms.
struct body_pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d(0, 1.2, 2.0);
  std::array<arm_pose, 2> arms{};  ///< indexed by side
  const arm_pose& arm(side s) const noexcept { return arms[static_cast<std::size_t>(s)]; }
  arm_pose& arm(side s) noexcept { return arms[static_cast<std::size_t>(s)]; }
};

/// The body's primitives, in this order (an index into scene::parts).
enum body_part : int {
  torso,
  shoulders,
  pelvis,
  neck,
  head,
  hair,
  right_leg,
  left_leg,
  right_upper_arm,
  right_forearm,
  right_hand,
  left_upper_arm,
  left_forearm,
  left_hand,
  body_part_count
};

/// The hand primitive of a side.
constexpr body_part hand_part(side s) noexcept { return s == side::right ? right_hand : left_hand; }

/// The looks of a body, in the order `body_primitives` refers to them (0 shirt,
/// 1 skin, 2 trousers, 3 hair, relative to its `first_look`).
inline std::vector<appearance> body_looks(const body_shape& b) {
  return {make_appearance(b.shirt, 0.35f, 0.035, mix({b.texture_seed, 1})),
          make_appearance(b.skin, 0.22f, 0.025, mix({b.texture_seed, 2})),
          make_appearance(b.trousers, 0.3f, 0.05, mix({b.texture_seed, 3})),
          make_appearance(b.hair, 0.4f, 0.015, mix({b.texture_seed, 4}))};
}

namespace detail {
/// The rotation with third column z (unit) and first column the part of x_hint orthogonal to z.
inline Eigen::Matrix3d frame_from_z(const Eigen::Vector3d& z, const Eigen::Vector3d& x_hint) {
  Eigen::Vector3d x = x_hint - x_hint.dot(z) * z;
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}
}  // namespace detail

/// The hand's centre in the body frame: the wrist plus 0.45 hand lengths along the forearm.
inline Eigen::Vector3d hand_centre_body(const body_shape& b, const arm_pose& a) {
  return a.wrist + 0.45 * b.hand_m() * (a.wrist - a.elbow).normalized();
}

/// The primitives of a posed body (camera frame), in `body_part` order, with look
/// indices offset by `first_look`.  Each limb's frame follows its joints: z along
/// the bone, x along the elbow hinge, so the texture turns with the limb; the
/// forearm's frame turns by twist / 2 about its axis and the hand's by twist.
inline std::vector<primitive> body_primitives(const body_shape& b, const body_pose& p, int first_look = 0) {
  b.validate();
  const double H = b.stature_m, k = b.k(), g = b.girth;
  const int shirt = first_look, skin = first_look + 1, trousers = first_look + 2, hair_look = first_look + 3;
  std::vector<primitive> out(body_part_count);
  auto place = [&](body_part part, shape_kind kind, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                   const Eigen::Vector3d& size, int look) {
    primitive& q = out[static_cast<std::size_t>(part)];
    q.kind = kind;
    q.R = p.R * R;
    q.t = p.R * t + p.t;
    q.size = size;
    q.look = look;
  };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d down(0, 1, 0), up(0, -1, 0), lateral(1, 0, 0);
  place(torso, shape_kind::ellipsoid, I, {0, -0.665 * H, 0.01 * k}, {0.150 * k * g, 0.165 * H, 0.105 * k * g}, shirt);
  place(shoulders, shape_kind::capsule, detail::frame_from_z(lateral, down), {-b.shoulder_half_width_m(), -0.800 * H, 0.0},
        {0.062 * k * g, 2 * b.shoulder_half_width_m(), 0}, shirt);
  place(pelvis, shape_kind::ellipsoid, I, {0, -0.525 * H, 0.01 * k}, {0.155 * k * g, 0.095 * H, 0.110 * k * g}, trousers);
  place(neck, shape_kind::capsule, detail::frame_from_z(up, lateral), {0, -0.800 * H, 0.0}, {0.050 * k, 0.085 * H, 0}, skin);
  place(head, shape_kind::ellipsoid, I, {0, -0.933 * H, -0.005 * k}, {0.076 * k, 0.063 * H, 0.094 * k}, skin);
  place(hair, shape_kind::ellipsoid, I, {0, -0.945 * H, 0.016 * k}, {0.080 * k, 0.060 * H, 0.094 * k}, hair_look);
  for (const side s : {side::right, side::left}) {
    const double sx = lateral_sign(s);
    place(s == side::right ? right_leg : left_leg, shape_kind::capsule, detail::frame_from_z(down, lateral),
          {sx * 0.085 * H, -b.hip_height_m(), 0.0}, {0.068 * k * g, b.hip_height_m() - 0.04 * H, 0}, trousers);
    const arm_pose& a = p.arm(s);
    const double l1 = (a.elbow - a.shoulder).norm(), l2 = (a.wrist - a.elbow).norm();
    const Eigen::Vector3d zu = (a.elbow - a.shoulder) / l1, zf = (a.wrist - a.elbow) / l2;
    const Eigen::Matrix3d Ru = detail::frame_from_z(zu, a.bend_axis), Rf = detail::frame_from_z(zf, a.bend_axis);
    const Eigen::Matrix3d Rf_twist = Rf * Eigen::AngleAxisd(0.5 * a.twist_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Rh = Rf * Eigen::AngleAxisd(a.twist_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const bool right = s == side::right;
    place(right ? right_upper_arm : left_upper_arm, shape_kind::capsule, Ru, a.shoulder, {0.046 * k * g, l1, 0}, shirt);
    place(right ? right_forearm : left_forearm, shape_kind::capsule, Rf_twist, a.elbow, {0.037 * k * g, l2, 0},
          b.short_sleeves ? skin : shirt);
    place(right ? right_hand : left_hand, shape_kind::ellipsoid, Rh, hand_centre_body(b, a),
          {0.044 * k, 0.017 * k, 0.5 * b.hand_m()}, skin);
  }
  return out;
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_BODY_HPP
