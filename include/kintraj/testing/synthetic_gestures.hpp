#ifndef KINTRAJ_TESTING_SYNTHETIC_GESTURES_HPP
#define KINTRAJ_TESTING_SYNTHETIC_GESTURES_HPP

/// \file
/// A small synthetic gesture dataset for examples and tests: each "video" is a set
/// of noisy trajectories of a hand drawing one of four shapes (circle, swipe,
/// helix, wave) at a random orientation, size and speed, plus still background
/// tracks.  Positions in metres at 30 fps, Kinect-like noise.

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "kintraj/core/trajectory.hpp"

namespace kintraj::testing {

/// The class names, in label order.
inline std::vector<std::string> synthetic_gesture_names() { return {"circle", "swipe", "helix", "wave"}; }

/// One video of gesture `g` (index into synthetic_gesture_names()), seeded:
/// `hand_tracks` trajectories of 40-70 frames on the moving hand (offsets of a few
/// cm), `background_tracks` near-still ones, i.i.d. Gaussian noise of `noise_m`.
inline std::vector<trajectory> synthetic_gesture_video(int g, std::uint64_t seed, int hand_tracks = 12,
                                                       int background_tracks = 4, double noise_m = 0.003) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n01(0, 1);
  const Eigen::Quaterniond q = Eigen::Quaterniond(1 + 0.3 * n01(rng), 0.3 * n01(rng), 0.3 * n01(rng), 0.3 * n01(rng)).normalized();
  const double size = 0.12 + 0.08 * u(rng), w = 2 * M_PI / (30 + 20 * u(rng)), phase = 2 * M_PI * u(rng);
  const Eigen::Vector3d centre(0.3 * n01(rng), 0.2 * n01(rng), 2.2 + 0.3 * n01(rng));
  auto shape = [&](double t) -> Eigen::Vector3d {
    const double a = w * t + phase;
    switch (g) {
      case 0: return {size * std::cos(a), size * std::sin(a), 0};
      case 1: return {1.5 * size * std::sin(a), 0, 0};
      case 2: return {0.7 * size * std::cos(2 * a), 0.7 * size * std::sin(2 * a), 0.6 * size * a};
      default: return {0.6 * size * a, 0.5 * size * std::sin(3 * a), 0};
    }
  };
  std::vector<trajectory> out;
  for (int k = 0; k < hand_tracks + background_tracks; ++k) {
    trajectory t;
    t.id = k;
    t.start_frame = static_cast<int>(10 * u(rng));
    const int len = 40 + static_cast<int>(30 * u(rng));
    const Eigen::Vector3d offset = 0.03 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d still = centre + 0.4 * Eigen::Vector3d(n01(rng), n01(rng), 0.2 * n01(rng));
    for (int i = 0; i < len; ++i) {
      const Eigen::Vector3d noise = noise_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      t.points.push_back(k < hand_tracks ? Eigen::Vector3d(centre + q * (shape(t.start_frame + i) + offset) + noise)
                                         : Eigen::Vector3d(still + noise));
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace kintraj::testing

#endif  // KINTRAJ_TESTING_SYNTHETIC_GESTURES_HPP
