#ifndef KINTRAJ_FLOW_FLOW_METRICS_HPP
#define KINTRAJ_FLOW_FLOW_METRICS_HPP

/// \file
/// Scene-flow accuracy against ground truth (the protocol of /work/shared/data/README.md:
/// Huguet & Devernay 2007; Quiroga et al. 2013, 2014).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/scene_flow_field.hpp"

namespace kintraj::flow {

/// Errors over the scored pixels (mask != 0).  Error statistics are over the scored pixels
/// that have an estimate; `density` is the fraction of scored pixels that have one.
struct scene_flow_metrics {
  double epe3d_mm = 0;        ///< mean |v - v_gt|, millimetres
  double rms_of_px = 0;       ///< RMS of |u - u_gt| of the implied image-plane flow, pixels
  double mean_of_px = 0;      ///< mean of |u - u_gt| (the 2-D end-point error), pixels
  double p99_of_px = 0;       ///< 99th percentile of |u - u_gt| (nearest rank), pixels
  double aae_deg = 0;         ///< mean angle between (u, v, 1) and (u_gt, v_gt, 1), degrees
  double rms_vz_mm = 0;       ///< RMS of vz - vz_gt, millimetres
  double outliers_5cm = 0;    ///< fraction with |v - v_gt| > 5 cm
  double density = 0;         ///< fraction of scored pixels with an estimate
  std::size_t scored = 0;     ///< pixels with mask != 0 and ground truth
};

/// Scores `est` against `gt` (scene flows) and `gt_of` (the true image-plane flow) on the
/// pixels where `mask != 0`; the implied image-plane flow of `est` is
/// `to_optical_flow(est, depth_t, camera)`.  Throws `invalid_argument` on size mismatches.
inline scene_flow_metrics score_scene_flow(const scene_flow_field& est, const scene_flow_field& gt,
                                           const optical_flow_field& gt_of, const image<std::uint8_t>& mask,
                                           const image<float>& depth_t, const pinhole_camera<double>& camera) {
  const int w = gt.width(), h = gt.height();
  if (est.width() != w || est.height() != h || mask.width() != w || mask.height() != h || depth_t.width() != w ||
      depth_t.height() != h || gt_of.u.width() != w || gt_of.u.height() != h)
    throw invalid_argument("score_scene_flow: estimate, ground truth, mask and depth must have one size");
  const optical_flow_field of = to_optical_flow(est, depth_t, camera);
  scene_flow_metrics m;
  std::size_t n = 0, n5 = 0;
  double e3 = 0, eo = 0, ea = 0, ez = 0, e2 = 0;
  std::vector<float> e2d;  // |u - u_gt| per scored pixel, for the percentile
  constexpr double rad2deg = 57.29577951308232;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask(x, y) || !gt.valid(x, y) || std::isnan(gt_of.u(x, y))) continue;
      ++m.scored;
      const bool has = est.valid(x, y) && std::isfinite(est.vx(x, y)) && std::isfinite(est.vy(x, y)) &&
                       std::isfinite(est.vz(x, y)) && !std::isnan(of.u(x, y));
      if (!has) continue;
      ++n;
      const double d = (est(x, y) - gt(x, y)).cast<double>().norm();
      e3 += d;
      n5 += d > 0.05 ? 1 : 0;
      const double du = of.u(x, y) - gt_of.u(x, y), dv = of.v(x, y) - gt_of.v(x, y);
      eo += du * du + dv * dv;
      e2 += std::sqrt(du * du + dv * dv);
      e2d.push_back(static_cast<float>(std::sqrt(du * du + dv * dv)));
      const double u = of.u(x, y), v = of.v(x, y), ug = gt_of.u(x, y), vg = gt_of.v(x, y);
      const double c = (u * ug + v * vg + 1) / std::sqrt((u * u + v * v + 1) * (ug * ug + vg * vg + 1));
      ea += std::acos(std::min(1.0, std::max(-1.0, c))) * rad2deg;
      const double dz = est.vz(x, y) - gt.vz(x, y);
      ez += dz * dz;
    }
  if (n > 0) {
    m.epe3d_mm = 1e3 * e3 / static_cast<double>(n);
    m.rms_of_px = std::sqrt(eo / static_cast<double>(n));
    m.mean_of_px = e2 / static_cast<double>(n);
    // Nearest rank: the smallest error that at least 99 % of the pixels do not exceed.
    const std::size_t k = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1;
    std::nth_element(e2d.begin(), e2d.begin() + static_cast<std::ptrdiff_t>(k), e2d.end());
    m.p99_of_px = e2d[k];
    m.aae_deg = ea / static_cast<double>(n);
    m.rms_vz_mm = 1e3 * std::sqrt(ez / static_cast<double>(n));
    m.outliers_5cm = static_cast<double>(n5) / static_cast<double>(n);
  }
  m.density = m.scored ? static_cast<double>(n) / static_cast<double>(m.scored) : 0.0;
  return m;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_FLOW_METRICS_HPP
