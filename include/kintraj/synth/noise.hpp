#ifndef KINTRAJ_SYNTH_NOISE_HPP
#define KINTRAJ_SYNTH_NOISE_HPP

/// \file
/// The Kinect v1 sensor model applied to a noise-free rendering: axial noise
/// (Nguyen, Izadi, Lovell 2012), disparity quantisation (Khoshelham, Elberink 2012),
/// projector shadows and holes at depth edges, random dropouts, 8-bit colour noise.
/// All draws are counter-based (kintraj/synth/random.hpp): a pure function of the key.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/detail/openmp.hpp"
#include "kintraj/synth/random.hpp"

namespace kintraj::synth {

/// The Kinect v1 depth and colour noise model.  Defaults are the published values.
///
/// Axial noise (Nguyen et al. 2012, fitted for 10 deg < theta < 60 deg and
/// 0.5 m < z < 3 m; the angle term is the same paper's correction near grazing):
///   sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2   [m].
/// Quantisation: the sensor measures disparity in steps of 1/8 pixel, so depth takes
/// the values z_k = 1 / (k q), k integer, whose spacing is q z^2 with
/// q = 2.85e-3 1/m (Khoshelham & Elberink 2012: a step of 2.85e-3 z^2 m).
/// Nguyen's sigma is what a real sensor outputs, quantisation included, so the
/// Gaussian added before quantising has variance sigma_z^2 - (q z^2)^2 / 12
/// (Sheppard's correction), and the output spread matches sigma_z.
struct kinect_v1_noise {
  double sigma_0_m = 0.0012;          ///< Nguyen axial model, constant term [m]
  double sigma_2_per_m = 0.0019;      ///< Nguyen axial model, quadratic coefficient [1/m]
  double sigma_z0_m = 0.4;            ///< Nguyen axial model, offset [m]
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

  /// sigma_z(z, theta) in metres (Nguyen 2012, with the angle term), times depth_noise_scale.
  double axial_sigma(double z_m, double theta_rad = 0) const noexcept {
    const double t = std::clamp(theta_rad, 0.0, std::numbers::pi / 2 - 1e-3);
    const double angle = sigma_angle_m / std::sqrt(z_m) * t * t / ((std::numbers::pi / 2 - t) * (std::numbers::pi / 2 - t));
    return depth_noise_scale * (sigma_0_m + sigma_2_per_m * (z_m - sigma_z0_m) * (z_m - sigma_z0_m) + angle);
  }

  /// The spacing of depth levels near z: q z^2 metres (Khoshelham & Elberink 2012).
  double quantisation_step(double z_m) const noexcept { return disparity_step_per_m * z_m * z_m; }

  /// The depth level nearest in disparity: 1 / (round(1 / (z q)) q); z itself when q = 0.
  double quantise(double z_m) const noexcept {
    if (disparity_step_per_m <= 0) return z_m;
    const double k = std::max(1.0, std::floor(1.0 / (z_m * disparity_step_per_m) + 0.5));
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
enum class noise_stream : std::uint64_t { depth = 1, holes = 2, colour = 3 };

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
  const std::uint64_t k_hole = mix({key, std::uint64_t(noise_stream::holes)});
  const double p_edge = m.edge_dropout_probability * 4294967296.0, p_drop = m.dropout_probability * 4294967296.0;
  const float jump = static_cast<float>(m.edge_jump_m);
  const std::uint64_t k_depth = mix({key, std::uint64_t(noise_stream::depth)});
  // The angle term's factor theta^2 / (pi/2 - theta)^2 tabulated over cos(theta) in
  // [cos_max, 1]: acos per pixel would dominate the cost.  Per-pixel arithmetic in
  // float (the same formulas as axial_sigma, added_sigma and quantise).
  constexpr int table_size = 512;
  std::array<float, table_size + 2> angle_factor;
  for (int i = 0; i <= table_size + 1; ++i) {
    const double t = std::acos(std::min(1.0, cos_max + (1 - cos_max) * i / table_size));
    const double c = std::min(t, std::numbers::pi / 2 - 1e-3);
    angle_factor[static_cast<std::size_t>(i)] = static_cast<float>(c * c / ((std::numbers::pi / 2 - c) * (std::numbers::pi / 2 - c)));
  }
  const float to_table = static_cast<float>(table_size / std::max(1e-9, 1 - cos_max));
  const float s_scale = static_cast<float>(m.depth_noise_scale), s0 = static_cast<float>(m.sigma_0_m),
              s2 = static_cast<float>(m.sigma_2_per_m), z0 = static_cast<float>(m.sigma_z0_m),
              sa = static_cast<float>(m.sigma_angle_m), q = static_cast<float>(m.disparity_step_per_m),
              zmin = static_cast<float>(m.min_depth_m), zmax = static_cast<float>(m.max_depth_m);
  KINTRAJ_OMP_PARALLEL_FOR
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
      // An edge pixel: some 8-neighbour is missing or differs by more than edge_jump_m.
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= h) continue;
        const float* r = clean.row(yy);
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx)
          edge |= !(std::abs(r[xx] - z) <= jump);
      }
      // One hash decides both holes: low 32 bits the edge hole, high 32 bits the dropout.
      const std::uint64_t hole = splitmix64(counter_key(k_hole, pix));
      if ((edge && static_cast<double>(hole & 0xFFFFFFFFu) < p_edge) || static_cast<double>(hole >> 32) < p_drop) {
        depth(x, y) = nan;
        continue;
      }
      const float c = (std::min(ci, 1.f) - static_cast<float>(cos_max)) * to_table;
      const int i0 = std::clamp(static_cast<int>(c), 0, table_size);
      const float af = angle_factor[static_cast<std::size_t>(i0)] +
                       (c - i0) * (angle_factor[static_cast<std::size_t>(i0) + 1] - angle_factor[static_cast<std::size_t>(i0)]);
      const float dz = z - z0;
      const float sigma = s_scale * (s0 + s2 * dz * dz + sa * af / std::sqrt(z));
      const float step = q * z * z;
      const float var = sigma * sigma - step * step * (1.f / 12.f);
      const float g = static_cast<float>(gaussian_approx(counter_key(k_depth, pix)));
      float zn = z + (var > 0 ? std::sqrt(var) : 0.f) * g;
      if (q > 0) zn = 1.f / (std::max(1.f, std::floor(1.f / (zn * q) + 0.5f)) * q);
      depth(x, y) = (zn >= zmin && zn <= zmax) ? zn : nan;
    }
  }
}

/// Converts linear colour in 8-bit units (three floats per pixel, R G B) to `rgb8`
/// with additive noise colour_sigma * g per channel, rounded and clamped to
/// [0, 255]; g has zero mean and unit variance (triangular: the sum of two uniforms).
inline void apply_colour_noise(const kinect_v1_noise& m, const image<float>& r, const image<float>& g,
                               const image<float>& b, image<rgb8>& out, std::uint64_t key) {
  m.validate();
  if (!r.same_size(g) || !r.same_size(b)) throw invalid_argument("apply_colour_noise: channel planes differ in size");
  if (!out.same_size(r)) out = image<rgb8>(r.width(), r.height());
  const int w = r.width(), h = r.height();
  const double s = m.colour_sigma;
  const std::uint64_t k_colour = mix({key, std::uint64_t(noise_stream::colour)});
  auto q = [](double v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0) + 0.5); };
  KINTRAJ_OMP_PARALLEL_FOR
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint64_t pix = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(w) + static_cast<std::uint64_t>(x);
      // One hash per pixel: six 10-bit uniforms, two per channel; their sum is
      // triangular, scaled to unit variance: g = sqrt(6) (u1 + u2 - 1).
      const std::uint64_t hh = splitmix64(counter_key(k_colour, pix));
      auto tri = [hh](int c) {
        constexpr double inv = 1.0 / 1024.0;
        const double u1 = (static_cast<double>((hh >> (20 * c)) & 1023u) + 0.5) * inv;
        const double u2 = (static_cast<double>((hh >> (20 * c + 10)) & 1023u) + 0.5) * inv;
        return 2.449489742783178 * (u1 + u2 - 1.0);
      };
      out(x, y) = s > 0 ? rgb8{q(r(x, y) + s * tri(0)), q(g(x, y) + s * tri(1)), q(b(x, y) + s * tri(2))}
                        : rgb8{q(r(x, y)), q(g(x, y)), q(b(x, y))};
    }
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_NOISE_HPP
