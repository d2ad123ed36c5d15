#ifndef KINTRAJ_SYNTH_GESTURE_HPP
#define KINTRAJ_SYNTH_GESTURE_HPP

/// \file
/// The five gestures as timed motions of the articulated body: rest, raise the
/// hand to the start of the gesture, perform it, lower the hand, rest.  Every
/// stroke follows the minimum-jerk profile (Flash & Hogan 1985), so the hand
/// starts and stops at zero velocity and zero acceleration.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kintraj/core/error.hpp"
#include "kintraj/synth/body.hpp"
#include "kintraj/synth/random.hpp"

namespace kintraj::synth {

/// The gesture classes: the seed paper's ring, triangle, flexion and rotation, plus push.
enum class gesture : int {
  ring,      ///< the hand draws a circle in a (near) frontal plane
  triangle,  ///< the hand draws a triangle, stopping at the corners
  flexion,   ///< the forearm flexes at the elbow and extends again (upper arm still)
  rotation,  ///< the raised hand (one or both) twists about the vertical forearm axis
  push       ///< the hand pushes toward the camera and comes back
};

inline constexpr std::array<gesture, 5> all_gestures{gesture::ring, gesture::triangle, gesture::flexion,
                                                     gesture::rotation, gesture::push};

/// The lower-case name of a gesture ("ring", ...).
constexpr std::string_view to_string(gesture g) noexcept {
  switch (g) {
    case gesture::ring: return "ring";
    case gesture::triangle: return "triangle";
    case gesture::flexion: return "flexion";
    case gesture::rotation: return "rotation";
    case gesture::push: return "push";
  }
  return "?";
}

/// The gesture named `name`, or nullopt.
constexpr std::optional<gesture> parse_gesture(std::string_view name) noexcept {
  for (const gesture g : all_gestures)
    if (to_string(g) == name) return g;
  return std::nullopt;
}

/// The minimum-jerk position profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on
/// [0, 1] (Flash & Hogan 1985, normalised to unit time and distance), clamped outside: s(0) = 0,
/// s(1) = 1, s'(0) = s'(1) = s''(0) = s''(1) = 0.
constexpr double minimum_jerk(double tau) noexcept {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10 + t * (-15 + 6 * t));
}
/// ds / dtau of the minimum-jerk profile: 30 tau^2 (1 - tau)^2 (zero outside [0, 1]).
constexpr double minimum_jerk_rate(double tau) noexcept {
  if (tau <= 0 || tau >= 1) return 0;
  return 30 * tau * tau * (1 - tau) * (1 - tau);
}

/// Nominal gesture sizes at amplitude 1, as fractions of the arm's reach
/// L = upper arm + forearm (0.58 m for a 1.75 m adult), and stroke durations.
struct gesture_nominal {
  static constexpr double ring_radius_reach = 0.28;      ///< ring radius / L (0.16 m)
  static constexpr double triangle_radius_reach = 0.32;  ///< triangle circumradius / L (0.19 m)
  static constexpr double push_reach = 0.5;              ///< push depth / L (0.29 m)
  static constexpr double flexion_swing_rad = 1.9;       ///< elbow swing (109 deg)
  static constexpr double rotation_twist_rad = 1.05;     ///< hand twist each way (60 deg)
  static constexpr double ring_s = 1.5;                  ///< one loop
  static constexpr double triangle_s = 2.1;              ///< three strokes
  static constexpr double flexion_cycle_s = 1.3;         ///< flex and extend
  static constexpr double rotation_cycle_s = 1.6;        ///< 0, +twist, -twist, 0
  static constexpr double push_cycle_s = 1.3;            ///< out and back
};

/// Where the person stands: the body frame's origin is at (lateral_m, camera_height_m,
/// distance_m) in the camera frame (the floor is camera_height_m below the optical
/// centre) and the body is turned by yaw_rad about the vertical (camera y) axis.
struct staging {
  double distance_m = 2.0;
  double lateral_m = 0.0;
  double camera_height_m = 1.2;
  double yaw_rad = 0.0;
};

/// How one repetition of a gesture is performed.  All fields have defaults that
/// make a canonical repetition; kintraj/synth/variation.hpp draws them.
struct performance {
  gesture kind = gesture::ring;
  side hand = side::right;  ///< the dominant (moving) hand
  bool two_handed = false;  ///< rotation only: both hands twist (mirrored)
  double amplitude = 1.0;   ///< multiplies the nominal size (> 0)
  bool clockwise = false;   ///< ring, triangle: direction as seen in the image
  double start_phase_rad = 0.0;  ///< ring: start angle (0 = rightmost point); triangle: turn of the triangle
  double plane_yaw_rad = 0.0;    ///< ring, triangle: drawing plane turned about the vertical
  int cycles = 1;                ///< flexion, rotation, push: number of repetitions of the stroke cycle
  double speed = 1.0;            ///< stroke durations are divided by it (> 0)
  double idle_before_s = 0.3;    ///< rest before the motion starts
  double idle_after_s = 0.3;     ///< rest after it ends
  double raise_s = 0.6;          ///< rest to start pose and back (each way; flexion starts from rest)
  double tremor_m = 0.001;       ///< physiological tremor amplitude per axis (metres)
  double tremor_hz = 10.0;       ///< its frequency (8-12 Hz)
  double wobble_m = 0.006;       ///< slow deviation of the hand from the ideal path (0.3-1 Hz)
  double sway_m = 0.004;         ///< slow body sway (0.2-0.4 Hz)
  std::uint64_t seed = 1;        ///< phases of tremor, wobble and sway

  /// Throws `invalid_argument` on non-positive amplitude, speed or cycles, or negative durations.
  void validate() const {
    if (!(amplitude > 0 && std::isfinite(amplitude))) throw invalid_argument("performance: amplitude must be > 0");
    if (!(speed > 0 && std::isfinite(speed))) throw invalid_argument("performance: speed must be > 0");
    if (cycles < 1 || cycles > 20) throw invalid_argument("performance: cycles must lie in [1, 20]");
    for (const double d : {idle_before_s, idle_after_s, raise_s, tremor_m, tremor_hz, wobble_m, sway_m})
      if (!(d >= 0 && std::isfinite(d))) throw invalid_argument("performance: durations and amplitudes must be >= 0");
  }
  /// Whether the gesture raises the hand first (all but flexion, which starts from rest).
  bool raises() const noexcept { return kind != gesture::flexion; }
  /// Duration of the gesture proper (without rest, raise and lower), seconds.
  double gesture_s() const noexcept {
    switch (kind) {
      case gesture::ring: return gesture_nominal::ring_s / speed;
      case gesture::triangle: return gesture_nominal::triangle_s / speed;
      case gesture::flexion: return cycles * gesture_nominal::flexion_cycle_s / speed;
      case gesture::rotation: return cycles * gesture_nominal::rotation_cycle_s / speed;
      case gesture::push: return cycles * gesture_nominal::push_cycle_s / speed;
    }
    return 0;
  }
  double transition_s() const noexcept { return raises() ? raise_s / speed : 0.0; }
  /// Start and end of the gesture proper, seconds from the first frame.
  double gesture_start_s() const noexcept { return idle_before_s + transition_s(); }
  double gesture_end_s() const noexcept { return gesture_start_s() + gesture_s(); }
  /// Whole repetition, seconds.
  double duration_s() const noexcept { return gesture_end_s() + transition_s() + idle_after_s; }
};

/// What the motion asks of one arm at one instant (body frame).
struct arm_goal {
  Eigen::Vector3d target;  ///< wrist position
  Eigen::Vector3d pole;    ///< direction the elbow points to
  double twist_rad = 0;
};

namespace detail {
struct arm_frame {
  Eigen::Vector3d S, out, down, fwd;
  double l1, l2, L;
};
inline arm_frame arm_frame_of(const body_shape& b, side s) {
  return {b.shoulder(s), Eigen::Vector3d(lateral_sign(s), 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, -1),
          b.upper_arm_m(), b.forearm_m(), b.upper_arm_m() + b.forearm_m()};
}
/// The hanging arm, elbow bent by alpha in the plane of the upper arm and the forward direction.
inline arm_goal hanging_arm(const arm_frame& f, double alpha) {
  const Eigen::Vector3d u = (0.12 * f.out + f.down + 0.12 * f.fwd).normalized();
  const Eigen::Vector3d w = (f.fwd - f.fwd.dot(u) * u).normalized();
  const Eigen::Vector3d E = f.S + f.l1 * u;
  return {E + f.l2 * (std::cos(alpha) * u + std::sin(alpha) * w), u, 0.0};
}
inline constexpr double rest_elbow_rad = 0.25;

/// Piecewise minimum-jerk position along a sequence of equal-time strokes: stroke
/// index and its profile value for the phase tau in [0, 1] of n strokes.
inline std::pair<int, double> stroke(double tau, int n) {
  const double x = std::clamp(tau, 0.0, 1.0) * n;
  const int i = std::min(n - 1, static_cast<int>(x));
  return {i, minimum_jerk(x - i)};
}

/// The gesture's own goal for the moving arm at phase tau in [0, 1] (no tremor).
inline arm_goal gesture_goal(const body_shape& b, const performance& p, side s, double tau) {
  const arm_frame f = arm_frame_of(b, s);
  const double dir = p.clockwise ? 1.0 : -1.0;
  const Eigen::Vector3d e1(std::cos(p.plane_yaw_rad), 0, std::sin(p.plane_yaw_rad)), e2(0, 1, 0);
  const Eigen::Vector3d centre = f.S + f.L * (0.02 * f.out + 0.30 * f.down + 0.55 * f.fwd);
  const Eigen::Vector3d draw_pole = (f.down + 0.6 * f.out - 0.3 * f.fwd).normalized();
  switch (p.kind) {
    case gesture::ring: {
      // Image-plane angle theta: increasing theta turns from +x toward +y (down), i.e. clockwise on screen.
      const double rho = gesture_nominal::ring_radius_reach * p.amplitude * f.L;
      const double th = p.start_phase_rad + dir * 2 * std::numbers::pi * minimum_jerk(tau);
      return {centre + rho * (std::cos(th) * e1 + std::sin(th) * e2), draw_pole, 0.0};
    }
    case gesture::triangle: {
      const double rho = gesture_nominal::triangle_radius_reach * p.amplitude * f.L;
      auto vertex = [&](int k) {
        const double ph = p.start_phase_rad - std::numbers::pi / 2 + dir * 2 * std::numbers::pi * k / 3.0;
        return Eigen::Vector3d(centre + rho * (std::cos(ph) * e1 + std::sin(ph) * e2));
      };
      const auto [i, sv] = stroke(tau, 3);
      return {vertex(i) + sv * (vertex(i + 1) - vertex(i)), draw_pole, 0.0};
    }
    case gesture::flexion: {
      const double swing = std::min(gesture_nominal::flexion_swing_rad * p.amplitude, 2.45 - rest_elbow_rad);
      const auto [i, sv] = stroke(tau, 2 * p.cycles);
      const double a = rest_elbow_rad + swing * (i % 2 == 0 ? sv : 1 - sv);
      return hanging_arm(f, a);
    }
    case gesture::rotation: {
      const Eigen::Vector3d E = f.S + f.l1 * (0.25 * f.out + 0.75 * f.down + 0.6 * f.fwd).normalized();
      const double twist = std::min(gesture_nominal::rotation_twist_rad * p.amplitude, 1.5);
      // Each cycle: 0 -> +twist (1/4), +twist -> -twist (1/2), -twist -> 0 (1/4).
      const double x = std::clamp(tau, 0.0, 1.0) * p.cycles;
      const double ph = x >= p.cycles ? 1.0 : x - std::floor(x);
      double psi;
      if (ph < 0.25) psi = twist * minimum_jerk(ph / 0.25);
      else if (ph < 0.75) psi = twist * (1 - 2 * minimum_jerk((ph - 0.25) / 0.5));
      else psi = -twist * (1 - minimum_jerk((ph - 0.75) / 0.25));
      return {E + f.l2 * (-f.down + 0.1 * f.fwd).normalized(), E - f.S, psi};
    }
    case gesture::push: {
      const double reach = std::min(gesture_nominal::push_reach * p.amplitude, 0.6);
      const Eigen::Vector3d P0 = f.S + f.L * (0.30 * f.down + 0.30 * f.fwd);
      const Eigen::Vector3d P1 = f.S + f.L * (0.22 * f.down + (0.30 + reach) * f.fwd);
      const auto [i, sv] = stroke(tau, 2 * p.cycles);
      return {P0 + (i % 2 == 0 ? sv : 1 - sv) * (P1 - P0), (f.down + 0.8 * f.out).normalized(), 0.0};
    }
  }
  return hanging_arm(f, rest_elbow_rad);
}

/// Smooth pseudo-random motion: per axis, sum of sines amp * sin(2 pi f_j t + phi_j).
inline Eigen::Vector3d wiggle(double t, double amp, double f0, double f1, std::uint64_t seed) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (amp == 0) return v;
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < 2; ++j) {
      const std::uint64_t k = mix({seed, std::uint64_t(a), std::uint64_t(j)});
      const double f = f0 + (f1 - f0) * uniform01(k), ph = 2 * std::numbers::pi * uniform01(k + 1);
      v[a] += amp / std::sqrt(2.0) * std::sin(2 * std::numbers::pi * f * t + ph);
    }
  return v;
}
}  // namespace detail

/// The goal of arm `s` at time t seconds (body frame): rest, raise along a
/// forward-bulging minimum-jerk path, the gesture, lower, rest; plus tremor
/// (tremor_hz +- 10 %) and wobble (0.3-1 Hz) on the wrist target.
inline arm_goal arm_goal_at(const body_shape& b, const performance& p, side s, double t) {
  const detail::arm_frame f = detail::arm_frame_of(b, s);
  const arm_goal rest = detail::hanging_arm(f, detail::rest_elbow_rad);
  const bool moving = s == p.hand || (p.two_handed && p.kind == gesture::rotation);
  arm_goal g = rest;
  if (moving) {
    const double t0 = p.idle_before_s, t1 = p.gesture_start_s(), t2 = p.gesture_end_s(), t3 = t2 + p.transition_s();
    auto blend = [&](const arm_goal& a, const arm_goal& c, double tau) {
      const double sv = minimum_jerk(tau);
      arm_goal r;
      r.target = a.target + sv * (c.target - a.target) + 0.15 * f.L * std::sin(std::numbers::pi * sv) * f.fwd;
      r.pole = ((1 - sv) * a.pole.normalized() + sv * c.pole.normalized()).normalized();
      r.twist_rad = a.twist_rad + sv * (c.twist_rad - a.twist_rad);
      return r;
    };
    if (t <= t0) g = rest;
    else if (t < t1) g = blend(rest, detail::gesture_goal(b, p, s, 0.0), (t - t0) / (t1 - t0));
    else if (t <= t2) g = detail::gesture_goal(b, p, s, (t - t1) / (t2 - t1));
    else if (t < t3) g = blend(detail::gesture_goal(b, p, s, 1.0), rest, (t - t2) / (t3 - t2));
    if (s != p.hand) g.twist_rad = -g.twist_rad;
  }
  const std::uint64_t key = mix({p.seed, std::uint64_t(s == side::right ? 11 : 12)});
  g.target += detail::wiggle(t, p.tremor_m, 0.9 * p.tremor_hz, 1.1 * p.tremor_hz, key) +
              detail::wiggle(t, p.wobble_m, 0.3, 1.0, key + 7);
  return g;
}

/// The posed body at time t seconds: both arms by inverse kinematics toward
/// their goals, the root placed by `st` plus body sway (0.2-0.4 Hz, sway_m; yaw
/// sway sway_m / 0.4 rad per metre).
inline body_pose pose_at(const body_shape& b, const performance& p, const staging& st, double t) {
  p.validate();
  body_pose pose;
  const Eigen::Vector3d sway = detail::wiggle(t, p.sway_m, 0.2, 0.4, mix({p.seed, 13}));
  const double yaw = st.yaw_rad + detail::wiggle(t, p.sway_m / 0.4, 0.2, 0.4, mix({p.seed, 14})).x();
  pose.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.t = Eigen::Vector3d(st.lateral_m, st.camera_height_m, st.distance_m) + Eigen::Vector3d(sway.x(), 0.3 * sway.y(), sway.z());
  for (const side s : {side::right, side::left}) {
    const arm_goal g = arm_goal_at(b, p, s, t);
    pose.arm(s) = solve_arm_ik(b.shoulder(s), g.target, b.upper_arm_m(), b.forearm_m(), g.pole, g.twist_rad);
  }
  return pose;
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_GESTURE_HPP
