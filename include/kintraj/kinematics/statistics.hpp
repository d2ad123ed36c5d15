#ifndef KINTRAJ_KINEMATICS_STATISTICS_HPP
#define KINTRAJ_KINEMATICS_STATISTICS_HPP

/// \file
/// `statistics<S>`: mean and standard deviation of a kinematic series, with an
/// optional log compression of heavy tails (docs/kinematics.md).

#include <algorithm>
#include <cmath>

#include "kintraj/kinematics/concepts.hpp"

namespace kintraj::kinematics {

/// Signed log compression c(x) = sign(x) log(1 + scale |x|): linear near 0, log in the
/// tails; `scale` makes the argument dimensionless (for curvature and torsion the
/// resampling step, so scale * kappa is the turning angle per step).
inline double log_compress(double x, double scale) noexcept { return std::copysign(std::log1p(scale * std::abs(x)), x); }

/// The (mean, standard deviation) of the valid samples of `series` (population
/// standard deviation), after `log_compress(., scale)` when `scale > 0`.  A series
/// with no valid samples gives (0, 0).  A `KinematicFeature` of dimension 2, and a
/// `MirrorSymmetricFeature` when `S` is a `MirrorSymmetricSeries` (`log_compress` is odd).
template <KinematicSeries S>
struct statistics {
  static constexpr int dimension = 2;
  static constexpr int min_points = 1;
  S series{};
  double scale = 0;  ///< > 0: compress heavy tails with log_compress(x, scale)

  /// The mean takes the series' mirror sign, the standard deviation keeps its sign.
  static Eigen::Vector2d mirror_parity()
    requires MirrorSymmetricSeries<S>
  {
    return {static_cast<double>(S::mirror_sign), 1.0};
  }

  Eigen::Vector2d operator()(const trajectory& t) const {
    const feature_series s = series(t);
    if (s.values.empty()) return Eigen::Vector2d::Zero();
    double sum = 0, sum2 = 0;
    for (double x : s.values) {
      const double y = scale > 0 ? log_compress(x, scale) : x;
      sum += y;
      sum2 += y * y;
    }
    const double n = static_cast<double>(s.values.size());
    const double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
  }
};

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_STATISTICS_HPP
