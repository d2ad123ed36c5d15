#ifndef KINTRAJ_TESTS_KINEMATICS_SHAPES_HPP
#define KINTRAJ_TESTS_KINEMATICS_SHAPES_HPP

// Analytic curves sampled as trajectories, and random rigid motions, for the kinematics tests.

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "kintraj/core/trajectory.hpp"

namespace kintraj::testing_support {

/// Helix (r cos t, r sin t, c t) + (0, 0, 2) sampled every `ds` metres of arc, n points.
inline trajectory helix(double r, double c, double ds, int n) {
  trajectory t;
  const double L = std::sqrt(r * r + c * c);
  for (int i = 0; i < n; ++i) {
    const double u = i * ds / L;
    t.points.emplace_back(r * std::cos(u), r * std::sin(u), 2 + c * u);
  }
  return t;
}

/// A circle of radius r in a tilted plane, `dtheta` radians per frame, n points.
inline trajectory circle(double r, double dtheta, int n) {
  trajectory t;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int i = 0; i < n; ++i)
    t.points.push_back(R * Eigen::Vector3d(r * std::cos(i * dtheta), r * std::sin(i * dtheta), 0) + Eigen::Vector3d(0, 0, 2));
  return t;
}

/// A jittery random walk (smooth drift plus noise), seeded.
inline trajectory wiggle(unsigned seed, int n = 60) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  trajectory t;
  Eigen::Vector3d p(0, 0, 2), v(0.01, 0.005, 0);
  for (int i = 0; i < n; ++i) {
    v += 0.003 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    p += v;
    t.points.push_back(p + 0.002 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
  return t;
}

/// A seeded random rotation and translation applied to every point.
inline trajectory rigidly_moved(const trajectory& t, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
  const Eigen::Vector3d shift(g(rng), g(rng), 3 + g(rng));
  trajectory out = t;
  for (auto& p : out.points) p = q * p + shift;
  return out;
}

inline trajectory scaled(const trajectory& t, double s) {
  trajectory out = t;
  for (auto& p : out.points) p *= s;
  return out;
}

}  // namespace kintraj::testing_support

#endif
