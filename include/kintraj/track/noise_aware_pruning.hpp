#ifndef KINTRAJ_TRACK_NOISE_AWARE_PRUNING_HPP
#define KINTRAJ_TRACK_NOISE_AWARE_PRUNING_HPP

/// \file
/// `noise_aware_pruning`: `trajectory_pruning` with its absolute static threshold replaced by a
/// test against the sensor's own noise at the track's depth (core/sensor_noise.hpp), combined
/// with Wang's image-space test.  docs/trajectories.md, "Noise-aware static test".

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/track/concepts.hpp"
#include "kintraj/core/sensor_noise.hpp"
#include "kintraj/track/track_step.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/track/trajectory_pruning.hpp"

namespace kintraj::track {

/// Is a track a static surface point seen through sensor noise?  Static unless one of:
///   - image: the variance of its pixel positions exceeds `min_pixel_variance_px2` on x or on y
///     (Wang et al. 2011's test and threshold, sqrt 3 px^2; skipped when the track has no pixels);
///   - depth: its depths z_1..z_n, smoothed in time by a Gaussian of `smoothing_sigma_frames`
///     (the smoothing the kinematic descriptors apply, docs/kinematics.md), spread more than
///     the sensor's noise allows.  With G the smoothing matrix and C = I - 11^T / n (centring),
///     s = C G z; for a static point z = mu + e, e ~ N(0, sigma^2 I) with sigma =
///     noise.sigma_m(median z), so |s|^2 / sigma^2 = e^T M e / sigma^2, M = G^T C G, has mean
///     tr M and variance 2 tr M^2.  Satterthwaite's approximation |s|^2 / sigma^2 ~ g chi^2_nu,
///     g = tr M^2 / tr M, nu = (tr M)^2 / tr M^2, with the chi-square quantile of Wilson and
///     Hilferty (1931) at the one-sided normal quantile `z_score`, gives the threshold: a static
///     track passes it with probability 1 - Phi(z_score) (1e-3 at 3.09).  A track without
///     pixels has each of x, y and z tested so (lateral motion cannot be seen in the image).
/// NaN points, fewer than two points or a track that never moves are static.
/// The per-frame noise is assumed independent (Kinect v1 speckle decorrelates between frames;
/// the renderer draws it so); `sigma` is the sensor's noise per pixel, an upper bound for the
/// bilinear depth read, so the test errs towards calling a point static.
struct noise_static_test {
  sensor_noise noise{};                  ///< axial noise model (Kinect v1 by default)
  double z_score = 3.09;                 ///< one-sided normal quantile: 1e-3 of static tracks pass
  double smoothing_sigma_frames = 1.5;   ///< time smoothing before the depth test, frames (kinematics' default)
  double min_pixel_variance_px2 = 1.7320508075688772;  ///< Wang 2011: sqrt 3 px^2 per image axis

  /// Throws `invalid_argument` on a bad noise model or negative / NaN parameters.
  void validate() const {
    noise.validate();
    for (const double x : {z_score, smoothing_sigma_frames, min_pixel_variance_px2})
      if (!(x >= 0 && std::isfinite(x))) throw invalid_argument("noise_static_test: parameters must be finite and >= 0");
  }

  /// The largest |s|^2 / sigma^2 a static track of n points passes with probability
  /// Phi(z_score) (see the class comment); 0 for n < 2.
  double depth_threshold(std::size_t n) const {
    if (n < 2) return 0;
    const Eigen::MatrixXd M = spread_matrix(n);
    const double t1 = M.trace(), t2 = (M * M).trace();
    if (!(t1 > 0 && t2 > 0)) return 0;
    const double g = t2 / t1, nu = t1 * t1 / t2;
    const double h = 2 / (9 * nu);
    const double c = 1 - h + z_score * std::sqrt(h);
    return g * nu * c * c * c;
  }

  /// True when the track is indistinguishable from a static point under the noise model.
  bool is_static(const trajectory& t) const {
    const std::size_t n = t.points.size();
    if (n < 2) return true;
    for (const auto& p : t.points)
      if (!p.allFinite()) return true;
    bool any_step = false;
    for (std::size_t i = 1; i < n && !any_step; ++i) any_step = t.points[i] != t.points[i - 1];
    if (!any_step) return true;
    if (t.pixels.size() == n) {
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      for (const auto& u : t.pixels) m += u.cast<double>();
      m /= static_cast<double>(n);
      Eigen::Vector2d v = Eigen::Vector2d::Zero();
      for (const auto& u : t.pixels) v += (u.cast<double>() - m).cwiseAbs2();
      v /= static_cast<double>(n);
      if (v.maxCoeff() > min_pixel_variance_px2) return false;
    }
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = t.points[i].z();
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(n / 2), z.end());
    const double sigma = noise.sigma_m(z[n / 2]);
    const double limit = depth_threshold(n) * sigma * sigma;
    const Eigen::MatrixXd CG = centred_smoothed(n);
    // Without pixels (e.g. skeleton joints) lateral motion is tested in 3-D, each axis against sigma_z.
    for (int axis = t.pixels.size() == n ? 2 : 0; axis < 3; ++axis) {
      Eigen::VectorXd c(static_cast<Eigen::Index>(n));
      for (std::size_t i = 0; i < n; ++i) c(static_cast<Eigen::Index>(i)) = t.points[i](axis);
      if ((CG * c).squaredNorm() > limit) return false;
    }
    return true;
  }

  /// G, the n x n time-smoothing matrix: row i holds exp(-(i - j)^2 / (2 sigma^2)) for
  /// |i - j| <= ceil(3 sigma), normalised to sum 1 (the identity when sigma = 0).
  Eigen::MatrixXd smoothing_matrix(std::size_t n) const {
    const auto N = static_cast<Eigen::Index>(n);
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, N);
    const double sg = smoothing_sigma_frames;
    const auto r = static_cast<Eigen::Index>(std::ceil(3 * sg));
    for (Eigen::Index i = 0; i < N; ++i) {
      double sum = 0;
      for (Eigen::Index j = std::max<Eigen::Index>(0, i - r); j <= std::min<Eigen::Index>(N - 1, i + r); ++j) {
        const double d = static_cast<double>(i - j);
        const double w = sg > 0 ? std::exp(-d * d / (2 * sg * sg)) : (i == j ? 1.0 : 0.0);
        G(i, j) = w;
        sum += w;
      }
      G.row(i) /= sum;
    }
    return G;
  }

  /// C G: the smoothed series minus its mean.
  Eigen::MatrixXd centred_smoothed(std::size_t n) const {
    const auto N = static_cast<Eigen::Index>(n);
    const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(N, N) - Eigen::MatrixXd::Constant(N, N, 1.0 / static_cast<double>(n));
    return C * smoothing_matrix(n);
  }

  /// M = G^T C G (C is idempotent and symmetric, so |C G e|^2 = e^T M e).
  Eigen::MatrixXd spread_matrix(std::size_t n) const {
    const Eigen::MatrixXd CG = centred_smoothed(n);
    return CG.transpose() * CG;
  }
};

/// `trajectory_pruning`'s stop rules, length and erratic test, with the static test replaced by
/// `noise_static_test` (`base.min_spread_m` is not used).
/// Judging: too_short (base.min_steps()), then static_track (static_test.is_static), then
/// base's erratic test.  Unlike `trajectory_pruning`, the verdict depends on the depth of the
/// track (the noise grows with it), so it is invariant under rigid motions that keep each
/// point's depth and pixel spread (rotations about the optical axis, translations at constant
/// depth), not under all of them.
struct noise_aware_pruning {
  trajectory_pruning base{};
  noise_static_test static_test{};

  int max_steps() const noexcept { return base.max_steps(); }
  int min_steps() const noexcept { return base.min_steps(); }

  /// Throws `invalid_argument` on a bad threshold of either part.
  void validate() const {
    base.validate();
    static_test.validate();
  }

  stop_reason check(const track_step& s) const noexcept { return base.check(s); }

  verdict judge(const trajectory& t) const {
    const std::size_t n = t.points.size();
    if (n == 0 || static_cast<long>(n) - 1 < min_steps()) return verdict::too_short;
    if (static_test.is_static(t)) return verdict::static_track;
    trajectory_pruning rest = base;
    rest.min_spread_m = 0;
    return rest.judge(t);
  }
};

static_assert(PruningPolicy<noise_aware_pruning>);

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_NOISE_AWARE_PRUNING_HPP
