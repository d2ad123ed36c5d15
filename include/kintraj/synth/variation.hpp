#ifndef KINTRAJ_SYNTH_VARIATION_HPP
#define KINTRAJ_SYNTH_VARIATION_HPP

/// \file
/// How people and repetitions differ: documented ranges (a plain aggregate) and
/// the draws that turn them into a `sequence_spec`, with one `difficulty` scale:
/// 0 = every person and repetition canonical and no sensor noise, 1 = the
/// realistic ranges and the Kinect v1 noise, larger = wider ranges, more noise.
/// Sources of the ranges are in docs/synth.md.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/synth/body.hpp"
#include "kintraj/synth/gesture.hpp"
#include "kintraj/synth/noise.hpp"
#include "kintraj/synth/random.hpp"
#include "kintraj/synth/video.hpp"

namespace kintraj::synth {

/// A closed range [lo, hi] of a parameter.
struct interval {
  double lo = 0, hi = 0;
  double centre() const noexcept { return 0.5 * (lo + hi); }
  /// centre + difficulty (u - 1/2)(hi - lo) for u uniform in [0, 1): the range
  /// itself at difficulty 1, its centre at 0, widened about the centre above 1.
  double at(double u, double difficulty) const noexcept { return centre() + difficulty * (u - 0.5) * (hi - lo); }
};

/// The variation ranges.  Per person: drawn once per subject.  Per repetition:
/// drawn for every video.  Durations in seconds, lengths in metres, angles in radians.
struct variation_ranges {
  // Per person.
  interval stature_m{1.55, 1.90};        ///< adult stature, about 5th-percentile women to 95th-percentile men
  interval girth{0.9, 1.15};             ///< trunk and limb breadth multiplier
  interval distance_m{1.2, 2.5};         ///< camera to the body's trunk (Kinect v1 working range)
  interval lateral_m{-0.25, 0.25};       ///< offset from the optical axis
  interval yaw_rad{-0.17, 0.17};         ///< facing direction, +-10 deg from the camera
  interval camera_height_m{1.1, 1.3};    ///< tripod height (optical axis horizontal)
  interval wall_gap_m{0.7, 1.5};         ///< person to wall
  interval speed_subject{0.8, 1.2};      ///< personal tempo
  interval amplitude_subject{0.8, 1.2};  ///< personal gesture size
  interval tremor_m{0.0005, 0.002};      ///< physiological tremor amplitude at the hand
  interval tremor_hz{8, 12};             ///< physiological tremor band
  interval gain{0.85, 1.15};             ///< exposure / lighting level
  double left_handed_probability = 0.1;    ///< about one person in ten gestures with the left hand
  double short_sleeves_probability = 0.4;
  // Per repetition.
  interval distance_jitter_m{-0.08, 0.08};
  interval lateral_jitter_m{-0.05, 0.05};
  interval speed_repetition{0.92, 1.08};  ///< with speed_subject: +-30 % overall
  interval amplitude_repetition{0.9, 1.1};
  interval plane_yaw_rad{-0.25, 0.25};   ///< ring / triangle drawing plane about the vertical
  interval start_phase_rad{-0.5, 0.5};   ///< ring start angle, triangle turn (about the nominal)
  interval idle_s{0.1, 0.5};             ///< rest before and after (each drawn)
  interval raise_s{0.45, 0.75};          ///< raise and lower
  interval wobble_m{0.003, 0.010};       ///< slow deviation from the ideal path
  interval sway_m{0.002, 0.006};         ///< body sway
  double clockwise_probability = 0.5;     ///< ring, triangle
  double two_cycles_probability = 0.3;    ///< flexion, rotation, push performed twice
  double two_handed_probability = 0.5;    ///< rotation with both hands (paper Fig. 5)
};

/// One person of a dataset (what stays the same over their repetitions).
struct subject_params {
  std::string id = "s01";
  body_shape body;
  staging stage;
  double wall_distance_m = 3.2;
  side dominant = side::right;
  double speed = 1, amplitude = 1, tremor_m = 0.001, tremor_hz = 10;
  float gain = 1.f;
  Eigen::Vector3d light = Eigen::Vector3d(-0.3, -0.6, -1.0).normalized();
  std::uint64_t seed = 1;
};

namespace detail {
/// Uniform [0, 1) from a mt19937_64 by its top 53 bits (portable, unlike std::uniform_real_distribution).
inline double draw01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }
inline void check_difficulty(double d) {
  if (!(d >= 0 && d <= 4)) throw invalid_argument("difficulty must lie in [0, 4], got " + std::to_string(d));
}
inline Eigen::Vector3f hsv_to_rgb255(double h, double s, double v) {
  const double k[3] = {5, 3, 1};
  Eigen::Vector3f c;
  for (int i = 0; i < 3; ++i) {
    const double kk = std::fmod(k[i] + h * 6, 6.0);
    c[i] = static_cast<float>(255 * (v - v * s * std::max(0.0, std::min({kk, 4 - kk, 1.0}))));
  }
  return c;
}
}  // namespace detail

/// Draws person `index` (0-based, id "s01", "s02", ...) of a dataset from `seed`.
inline subject_params sample_subject(const variation_ranges& r, double difficulty, std::uint64_t seed, int index) {
  detail::check_difficulty(difficulty);
  std::mt19937_64 rng(mix({seed, 0x5B1EC7ull, static_cast<std::uint64_t>(index)}));
  auto u = [&] { return detail::draw01(rng); };
  const double d = difficulty;
  subject_params s;
  char id[16];
  std::snprintf(id, sizeof id, "s%02d", index + 1);
  s.id = id;
  s.seed = rng();
  s.body.stature_m = std::clamp(r.stature_m.at(u(), d), 1.2, 2.2);
  s.body.girth = std::clamp(r.girth.at(u(), d), 0.7, 1.5);
  s.body.short_sleeves = u() < r.short_sleeves_probability * std::min(1.0, d);
  s.body.texture_seed = rng();
  s.body.shirt = detail::hsv_to_rgb255(u(), 0.3 + 0.5 * u(), 0.35 + 0.45 * u());
  const double tone = u();
  s.body.skin = Eigen::Vector3f(225.f, 188.f, 160.f) * float(1 - tone) + Eigen::Vector3f(120.f, 82.f, 60.f) * float(tone);
  s.body.trousers = detail::hsv_to_rgb255(0.55 + 0.15 * u(), 0.2 + 0.4 * u(), 0.2 + 0.3 * u());
  s.body.hair = detail::hsv_to_rgb255(0.05 + 0.06 * u(), 0.4 + 0.4 * u(), 0.1 + 0.5 * u());
  s.stage.distance_m = std::clamp(r.distance_m.at(u(), d), 0.9, 3.5);
  s.stage.lateral_m = r.lateral_m.at(u(), d);
  s.stage.yaw_rad = std::clamp(r.yaw_rad.at(u(), d), -0.6, 0.6);
  s.stage.camera_height_m = std::clamp(r.camera_height_m.at(u(), d), 0.8, 1.6);
  s.wall_distance_m = s.stage.distance_m + std::max(0.5, r.wall_gap_m.at(u(), d));
  s.dominant = u() < std::min(1.0, r.left_handed_probability * d) ? side::left : side::right;
  s.speed = std::max(0.3, r.speed_subject.at(u(), d));
  s.amplitude = std::clamp(r.amplitude_subject.at(u(), d), 0.3, 2.0);
  s.tremor_m = std::max(0.0, r.tremor_m.at(u(), d)) * std::min(1.0, d);
  s.tremor_hz = std::clamp(r.tremor_hz.at(u(), d), 4.0, 15.0);
  s.gain = static_cast<float>(std::clamp(r.gain.at(u(), d), 0.5, 1.5));
  const double az = d * (u() - 0.5) * 0.8;
  s.light = Eigen::Vector3d(-0.3 + az, -0.6, -1.0).normalized();
  return s;
}

/// The sensor model at a difficulty: the Kinect v1 values at 1, noise-free
/// (quantisation aside) at 0; axial sigma, colour sigma and dropout rates scale with it.
inline kinect_v1_noise sensor_at(const kinect_v1_noise& base, double difficulty) {
  detail::check_difficulty(difficulty);
  kinect_v1_noise n = base;
  n.depth_noise_scale = base.depth_noise_scale * difficulty;
  n.colour_sigma = base.colour_sigma * difficulty;
  n.dropout_probability = std::min(1.0, base.dropout_probability * difficulty);
  n.edge_dropout_probability = std::min(1.0, base.edge_dropout_probability * difficulty);
  return n;
}

/// Draws repetition `rep` (0-based) of gesture `g` by person `s` as a complete
/// video spec named "<subject>_<gesture>_r<rep+1>".  The draw depends only on
/// (seed, subject, gesture, rep), so a dataset with fewer gestures or people has
/// the same videos for those it keeps.
inline sequence_spec sample_repetition(const variation_ranges& r, double difficulty, const subject_params& s, gesture g,
                                       int rep, std::uint64_t seed) {
  detail::check_difficulty(difficulty);
  std::mt19937_64 rng(mix({seed, 0x4E9ull, s.seed, static_cast<std::uint64_t>(g), static_cast<std::uint64_t>(rep)}));
  auto u = [&] { return detail::draw01(rng); };
  const double d = difficulty, half = 0.5 * std::min(1.0, d);
  sequence_spec q;
  q.name = s.id + "_" + std::string(to_string(g)) + "_r" + std::to_string(rep + 1);
  q.subject = s.id;
  q.body = s.body;
  q.stage = s.stage;
  q.stage.distance_m = std::clamp(s.stage.distance_m + r.distance_jitter_m.at(u(), d), 0.9, 3.5);
  q.stage.lateral_m = s.stage.lateral_m + r.lateral_jitter_m.at(u(), d);
  q.wall_distance_m = std::max(s.wall_distance_m, q.stage.distance_m + 0.5);
  q.light = s.light;
  q.gain = s.gain;
  q.room_seed = mix({s.seed, 77});
  q.noise_seed = rng();
  performance& p = q.motion;
  p.kind = g;
  p.hand = s.dominant;
  p.seed = rng();
  p.speed = std::max(0.3, s.speed * r.speed_repetition.at(u(), d));
  p.amplitude = std::clamp(s.amplitude * r.amplitude_repetition.at(u(), d), 0.3, 2.0);
  p.clockwise = u() < r.clockwise_probability * 2 * half;
  p.two_handed = g == gesture::rotation && u() < r.two_handed_probability * 2 * half;
  p.cycles = (g == gesture::flexion || g == gesture::rotation || g == gesture::push) &&
                     u() < r.two_cycles_probability * std::min(1.0, d)
                 ? 2
                 : 1;
  const double ph = r.start_phase_rad.at(u(), d);
  p.start_phase_rad = g == gesture::ring ? -std::numbers::pi / 2 + ph : 0.4 * ph;  // ring starts near the top
  p.plane_yaw_rad = r.plane_yaw_rad.at(u(), d);
  p.idle_before_s = std::max(0.0, r.idle_s.at(u(), d));
  p.idle_after_s = std::max(0.0, r.idle_s.at(u(), d));
  p.raise_s = std::max(0.2, r.raise_s.at(u(), d));
  p.tremor_m = s.tremor_m;
  p.tremor_hz = s.tremor_hz;
  p.wobble_m = std::max(0.0, r.wobble_m.at(u(), d)) * std::min(1.0, d);
  p.sway_m = std::max(0.0, r.sway_m.at(u(), d)) * std::min(1.0, d);
  return q;
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_VARIATION_HPP
