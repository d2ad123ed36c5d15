#ifndef KINTRAJ_CORE_SENSOR_NOISE_HPP
#define KINTRAJ_CORE_SENSOR_NOISE_HPP

/// \file
/// `sensor_noise`: the axial (depth) noise of an RGB-D sensor as a function of depth, the
/// yardstick of the noise-aware static test (track/noise_aware_pruning.hpp) and motion region (flow/motion_region.hpp), and
/// `estimate_noise_scale`, which measures how noisy a given sensor is against it from two
/// frames of a mostly static scene.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"

namespace kintraj {

/// Axial depth noise of a Kinect v1 (structured light), standard deviation in metres:
///   sigma_z(z) = scale * (sigma_0_m + sigma_2_per_m * (z - z0_m)^2)
/// (Nguyen, Izadi, Lovell 2012, fitted for 0.5 m < z < 3 m; their incidence-angle term is left
/// out: a track does not know the angle at which it sees its surface).  The defaults are the
/// model `synth::kinect_v1_noise::axial_sigma` renders (tests/core/sensor_noise.cpp checks the
/// two agree at normal incidence), so the renderer and the tracker use the same sensor.
/// 1.1 cm at 2.6 m; Khoshelham & Elberink 2012's 1.425e-3 z^2 gives 0.96 cm there.
/// `scale` multiplies the whole model: 1 for a Kinect v1, measured for another sensor or
/// recording by `estimate_noise_scale`.
struct sensor_noise {
  double sigma_0_m = 0.0012;      ///< constant term, metres (Nguyen 2012)
  double sigma_2_per_m = 0.0019;  ///< quadratic coefficient, 1/metre (Nguyen 2012)
  double z0_m = 0.4;              ///< offset of the quadratic, metres (Nguyen 2012)
  double scale = 1.0;             ///< multiplies sigma_z (dimensionless)

  /// Throws `invalid_argument` unless every coefficient is finite and >= 0 and scale > 0.
  void validate() const {
    for (const double x : {sigma_0_m, sigma_2_per_m, z0_m})
      if (!(x >= 0 && std::isfinite(x))) throw invalid_argument("sensor_noise: coefficients must be finite and >= 0");
    if (!(scale > 0 && std::isfinite(scale))) throw invalid_argument("sensor_noise: scale must be finite and > 0");
  }

  /// sigma_z(z) in metres, for a depth z in metres.
  double sigma_m(double z_m) const noexcept {
    return scale * (sigma_0_m + sigma_2_per_m * (z_m - z0_m) * (z_m - z0_m));
  }
};

/// How noisy the depth of two frames of a (mostly) static scene is against `model`: the
/// factor s such that s * model.sigma_m(z) is the axial noise of these frames.
///
/// Each pixel measured in both frames gives r = (Z_b - Z_a) / (sqrt 2 * model.sigma_m(Z_a)),
/// which for a static surface has unit variance when the model is right.  Moving pixels and
/// depth edges are outliers, removed by clipping: a first estimate from the 90 % of r^2
/// nearest zero (their mean divided by 0.6232, the mean square of a unit Gaussian cut at its
/// central 90 %), then three rounds of s^2 = mean(r^2 over |r| < 2.5 s) / 0.9113 (the mean
/// square of a unit Gaussian cut at +-2.5).  So any fraction below about half of moving pixels
/// whose depth changes by more than a few noise deviations leaves the estimate unbiased.
/// The noise must be independent from frame to frame and the camera fixed.  Where the
/// quantisation step exceeds the noise (Kinect v1 at small noise and far range) static pixels
/// repeat their value and the estimate is low.
/// Returns 0 when fewer than 100 pixels are measured in both frames.
/// Throws `invalid_argument` when the frames differ in size.
inline double estimate_noise_scale(const rgbd_frame& a, const rgbd_frame& b, const sensor_noise& model = {}) {
  model.validate();
  if (a.width() != b.width() || a.height() != b.height())
    throw invalid_argument("estimate_noise_scale: frames differ in size");
  std::vector<double> r2;
  r2.reserve(static_cast<std::size_t>(a.width()) * static_cast<std::size_t>(a.height()));
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const double za = a.depth_m(x, y), zb = b.depth_m(x, y);
      if (!(std::isfinite(za) && std::isfinite(zb) && za > 0 && zb > 0)) continue;
      const double s = std::sqrt(2.0) * model.sigma_m(za);
      r2.push_back((zb - za) * (zb - za) / (s * s));
    }
  if (r2.size() < 100) return 0;
  const std::size_t keep = r2.size() * 9 / 10;
  std::nth_element(r2.begin(), r2.begin() + static_cast<std::ptrdiff_t>(keep), r2.end());
  double sum = 0;
  for (std::size_t i = 0; i < keep; ++i) sum += r2[i];
  // E[x^2 | |x| < c] for a unit Gaussian: 1 - 2 c phi(c) / P(|x| < c); 0.6232 at c = 1.6449
  // (P = 0.9), 0.9113 at c = 2.5.
  double s2 = sum / static_cast<double>(keep) / 0.6232;
  for (int round = 0; round < 3 && s2 > 0; ++round) {
    double in = 0;
    std::size_t count = 0;
    for (const double x : r2)
      if (x < 6.25 * s2) in += x, ++count;
    if (count == 0) break;
    s2 = in / static_cast<double>(count) / 0.9113;
  }
  return std::sqrt(s2);
}

}  // namespace kintraj

#endif  // KINTRAJ_CORE_SENSOR_NOISE_HPP
