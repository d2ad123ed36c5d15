#ifndef KINTRAJ_FLOW_EDGE_AWARE_SMOOTHNESS_HPP
#define KINTRAJ_FLOW_EDGE_AWARE_SMOOTHNESS_HPP

/// \file
/// The depth-edge-aware total-variation regulariser (Quiroga et al. 2013, Eqs. 6-7).

#include <algorithm>
#include <cmath>

#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/pyramid.hpp"

namespace kintraj::flow {

/// weight * omega(x) * Psi_r(|grad vx|^2 + |grad vy|^2 + |grad vz|^2) with
/// omega(x) = exp(-alpha |grad Z_t(x)|), so the flow may jump where the depth jumps.
/// Gradients of v are forward differences per level pixel (metres per frame per pixel);
/// grad Z_t is central differences (metres per pixel); omega = 1 where it is undefined
/// (missing depth), so the regulariser fills holes from all sides.
template <class P = charbonnier<float>>
  requires Penalty<P>
struct edge_aware_smoothness {
  P penalty{};         ///< Psi_r, on squared flow gradients
  float weight = 1.f;  ///< multiplies the term
  float alpha = 10.f;  ///< edge sensitivity, per (metre per pixel)

  float edge_weight(const level_data& lvl, int x, int y) const noexcept {
    const auto& Z = lvl.Z1;
    const int x0 = std::max(x - 1, 0), x1 = std::min(x + 1, Z.width() - 1);
    const int y0 = std::max(y - 1, 0), y1 = std::min(y + 1, Z.height() - 1);
    const float gx = x1 > x0 ? (Z(x1, y) - Z(x0, y)) / static_cast<float>(x1 - x0) : 0.f;
    const float gy = y1 > y0 ? (Z(x, y1) - Z(x, y0)) / static_cast<float>(y1 - y0) : 0.f;
    const float g = std::sqrt(gx * gx + gy * gy);
    return std::isnan(g) ? 1.f : std::exp(-alpha * g);
  }
};

static_assert(Regulariser<edge_aware_smoothness<>>);

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_EDGE_AWARE_SMOOTHNESS_HPP
