#ifndef KINTRAJ_SYNTH_NOISE_HPP
#define KINTRAJ_SYNTH_NOISE_HPP

/// \file
/// The Kinect v1 sensor model applied to a noise-free rendering: axial noise
/// (Nguyen, Izadi, Lovell 2012), disparity quantisation (Khoshelham, Elberink 2012),
/// projector shadows and holes at depth edges, random dropouts, 8-bit colour noise.
/// All draws are counter-based (kintraj/synth/random.hpp): a pure function of the key.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/synth/random.hpp"

namespace kintraj::synth {

/// The Kinect v1 depth and colour noise model.  Defaults are the published values.
///
/// Axial noise (Nguyen et al. 2012, Eq. 6, fitted for 10 deg < theta < 60 deg and
/// 0.5 m < z < 3 m; the angle term is the same paper's correction near grazing):
///   sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2   [m].
/// Quantisation: the sensor measures disparity in steps of 1/8 pixel, so depth takes
/// the values z_k = 1 / (k q), k integer, whose spacing is q z^2 with
/// q = 2.85e-3 1/m (Khoshelham & Elberink 2012, Eq. 10: 2.85e-3 z^2 m).
/// Nguyen's sigma is what a real sensor outputs, quantisation included, so the
/// Gaussian added before quantising has variance sigma_z^2 - (q z^2)^2 / 12
/// (Sheppard's correction), and the output spread matches sigma_z.
struct kinect_v1_noise {
  double sigma_0_m = 0.0012;          ///< Nguyen Eq. 6 constant term [m]
  double sigma_2_per_m = 0.0019;      ///< Nguyen Eq. 6 quadratic coefficient [1/m]
  double sigma_z0_m = 0.4;            ///< Nguyen Eq. 6 offset [m]
  double sigma_angle_m = 0.0001;      ///< Nguyen angle term coefficient [m^1.5]
  double disparity_step_per_m = 2.85e-3;  ///< q: depth levels 1 / (k q)  [1/m]
  double baseline_m = 0.075;          ///< IR projector to IR camera, along +x (projector shadows)
  double min_depth_m = 0.5;           ///< nearer returns nothing (Kinect v1 near limit)
  double max_depth_m = 4.5;           ///< farther returns nothing
  double max_incidence_rad = 1.35;    ///< surfaces seen more obliquely (77 deg) return nothing
  double edge_jump_m = 0.05;          ///< a depth step larger than this between neighbours is an edge
  double edge_dropout_probability = 0.4;  ///< chance that a pixel next to an edge is a hole
  double dropout_probability = 0.002;     ///< chance that any pixel is a hole
  double colour_sigma = 2.0;          ///< colour noise, 8-bit levels per channel
  double depth_noise_scale = 1.0;     ///< multiplies sigma_z (0 = no axial noise; quantisation stays)

  /// Throws `invalid_argument` on negative or non-finite parameters or probabilities outside [0, 1].
  void validate() const {
    const double v[] = {sigma_0_m, sigma_2_per_m, sigma_z0_m, sigma_angle_m, disparity_step_per_m, baseline_m,
                        min_depth_m, max_depth_m, max_incidence_rad, edge_jump_m, colour_sigma, depth_noise_scale};
    for (const double x : v)
      if (!(x >= 0 && std::isfinite(x))) throw invalid_argument("kinect_v1_noise: parameters must be finite and >= 0");
    for (const double p : {edge_dropout_probability, dropout_probability})
      if (!(p >= 0 && p <= 1)) throw invalid_argument("kinect_v1_noise: probabilities must lie in [0, 1]");
    if (!(max_depth_m > min_depth_m)) throw invalid_argument("kinect_v1_noise: max_depth_m must exceed min_depth_m");
  }

  /// sigma_z(z, theta) in metres (Nguyen 2012, Eq. 6 with the angle term), times depth_noise_scale.
  double axial_sigma(double z_m, double theta_rad = 0) const noexcept {
    const double t = std::clamp(theta_rad, 0.0, std::numbers::pi / 2 - 1e-3);
    const double angle = sigma_angle_m / std::sqrt(z_m) * t * t / ((std::numbers::pi / 2 - t) * (std::numbers::pi / 2 - t));
    return depth_noise_scale * (sigma_0_m + sigma_2_per_m * (z_m - sigma_z0_m) * (z_m - sigma_z0_m) + angle);
  }

  /// The spacing of depth levels near z: q z^2 metres (Khoshelham 2012, Eq. 10).
  double quantisation_step(double z_m) const noexcept { return disparity_step_per_m * z_m * z_m; }

  /// The depth level nearest in disparity: 1 / (round(1 / (z q)) q); z itself when q = 0.
  double quantise(double z_m) const noexcept {
    if (disparity_step_per_m <= 0) return z_m;
    const double k = std::max(1.0, std::round(1.0 / (z_m * disparity_step_per_m)));
    return 1.0 / (k * disparity_step_per_m);
  }

  /// The standard deviation of the Gaussian added before quantising, so that the
  /// quantised output has spread axial_sigma: sqrt(max(0, sigma_z^2 - step^2 / 12)).
  double added_sigma(double z_m, double theta_rad = 0) const noexcept {
    const double s = axial_sigma(z_m, theta_rad), q = quantisation_step(z_m);
    return std::sqrt(std::max(0.0, s * s - q * q / 12.0));
  }
};

/// Streams of the counter-based draws (so depth and colour noise never share a number).
enum class noise_stream : std::uint64_t { depth = 1, dropout = 2, edge = 3, colour = 4 };

/// Applies the depth model in place to a noise-free depth image (metres, NaN =
/// nothing hit), in this order: holes where the surface is seen at more than
/// max_incidence from `cos_incidence` (|n . ray| per pixel, same size), projector
/// shadows (a pixel whose projector ray is blocked by a nearer pixel to its right,
/// Kinect's projector sitting `baseline_m` along +x), holes next to depth edges,
/// random dropouts, then z <- quantise(z + added_sigma(z, theta) g) and holes
/// outside [min_depth_m, max_depth_m].  `key` selects the draws (mix seed and frame).
inline void apply_depth_noise(const kinect_v1_noise& m, image<float>& depth, const image<float>& cos_incidence,
                              const pinhole_camera<double>& cam, std::uint64_t key) {
  m.validate();
  if (!depth.same_size(cos_incidence)) throw invalid_argument("apply_depth_noise: depth and cos_incidence differ in size");
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  const int w = depth.width(), h = depth.height();
  const image<float> clean = clone(depth);
  const double fb = cam.fx * m.baseline_m;
  const double cos_max = std::cos(m.max_incidence_rad);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y) {
    // Projector column of pixel u: p(u) = u - f b / z(u).  Scanning right to left,
    // u is shadowed when a pixel to its right reaches a smaller projector column.
    double min_p = std::numeric_limits<double>::infinity();
    for (int x = w - 1; x >= 0; --x) {
      const float z = clean(x, y);
      if (std::isnan(z)) continue;
      const double p = x - fb / z;
      if (p > min_p + 0.5) depth(x, y) = nan;
      min_p = std::min(min_p, p);
    }
    for (int x = 0; x < w; ++x) {
      const float z = clean(x, y);
      if (std::isnan(z) || std::isnan(depth(x, y))) continue;
      const std::uint64_t pix = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(w) + static_cast<std::uint64_t>(x);
      const float ci = cos_incidence(x, y);
      if (!(ci > cos_max)) {
        depth(x, y) = nan;
        continue;
      }
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (!clean.contains(xx, yy)) continue;
          const float zn = clean(xx, yy);
          if (std::isnan(zn) || std::abs(zn - z) > m.edge_jump_m) {
            edge = true;
            break;
          }
        }
      if (edge && uniform01(mix({key, pix, std::uint64_t(noise_stream::edge)})) < m.edge_dropout_probability) {
        depth(x, y) = nan;
        continue;
      }
      if (uniform01(mix({key, pix, std::uint64_t(noise_stream::dropout)})) < m.dropout_probability) {
        depth(x, y) = nan;
        continue;
      }
      const double theta = std::acos(std::clamp(static_cast<double>(ci), 0.0, 1.0));
      const double g = gaussian_approx(mix({key, pix, std::uint64_t(noise_stream::depth)}));
      const double zn = m.quantise(z + m.added_sigma(z, theta) * g);
      depth(x, y) = (zn >= m.min_depth_m && zn <= m.max_depth_m) ? static_cast<float>(zn) : nan;
    }
  }
}

/// Converts linear colour in 8-bit units (three floats per pixel, R G B) to `rgb8`
/// with additive noise colour_sigma * g per channel, rounded and clamped to [0, 255].
inline void apply_colour_noise(const kinect_v1_noise& m, const image<float>& r, const image<float>& g,
                               const image<float>& b, image<rgb8>& out, std::uint64_t key) {
  m.validate();
  if (!r.same_size(g) || !r.same_size(b)) throw invalid_argument("apply_colour_noise: channel planes differ in size");
  if (!out.same_size(r)) out = image<rgb8>(r.width(), r.height());
  const int w = r.width(), h = r.height();
  const double s = m.colour_sigma;
  auto q = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint64_t pix = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(w) + static_cast<std::uint64_t>(x);
      const std::uint64_t k = mix({key, pix, std::uint64_t(noise_stream::colour)});
      out(x, y) = s > 0 ? rgb8{q(r(x, y) + s * gaussian_approx(k)), q(g(x, y) + s * gaussian_approx(k + 1)),
                               q(b(x, y) + s * gaussian_approx(k + 2))}
                        : rgb8{q(r(x, y)), q(g(x, y)), q(b(x, y))};
    }
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_NOISE_HPP
