#ifndef KINTRAJ_FLOW_DEPTH_CONSTANCY_HPP
#define KINTRAJ_FLOW_DEPTH_CONSTANCY_HPP

/// \file
/// The depth-constancy data term (Quiroga et al. 2013, Eq. 5, with the typo corrected).

#include <cmath>

#include "kintraj/detail/bilinear.hpp"
#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/pyramid.hpp"

namespace kintraj::flow {

/// weight * Psi_d(|Z_{t+1}(W(x; v)) - (Z_t(x) + vz(x))|^2): the depth seen at the warped
/// pixel in frame t+1 must be the depth of the moved point.  The seed paper writes
/// Z_t(W(x; v)); that compares frame t with itself and is a typo (docs/scene_flow.md).
///   r = Z_{t+1}(W(x; v0)) - (Z_t(x) + vz0) = Z_{t+1}(W) - P.z,
///   J_r_v = [d Z_{t+1}/dx, d Z_{t+1}/dy](W) * J_uv_X(P) - (0, 0, 1).
/// Off where either depth is missing (including the neighbours the bilinear sample and its
/// derivative use) or W leaves the image.  Units: metres.
///
/// Depth edges (`max_slope` > 0; off by default, on in the presets): the term is off where
/// |grad Z_{t+1}(W)| f / Z_{t+1}(W) > max_slope, the tangent of the surface's slant seen from
/// the camera (f the level's focal length, so the test means the same at every level): there
/// the bilinear sample straddles a depth edge and its derivative is the edge's, not the
/// surface's, so the linearisation is meaningless (docs/scene_flow.md, "Depth edges").
template <class P = charbonnier<float>>
  requires Penalty<P>
struct depth_constancy {
  static constexpr int residual_count = 1;
  P penalty{};         ///< Psi_d, on squared depth differences (m^2)
  float weight = 1.f;  ///< lambda in the paper
  float max_slope = 0.f;  ///< depth-edge test: largest slant tangent kept (0 = off)

  bool linearise(const level_data& lvl, const pixel_state& px, linear_residual* out) const noexcept {
    const float Z2 = kintraj::detail::bilinear(lvl.Z2, px.w.x(), px.w.y());
    const float gx = kintraj::detail::bilinear(lvl.Z2x, px.w.x(), px.w.y());
    const float gy = kintraj::detail::bilinear(lvl.Z2y, px.w.x(), px.w.y());
    if (std::isnan(Z2) || std::isnan(gx) || std::isnan(gy)) return false;
    if (max_slope > 0.f && std::sqrt(gx * gx + gy * gy) * lvl.camera.fx > max_slope * Z2) return false;
    out[0].r = Z2 - px.P.z();
    out[0].J_r_v = gx * px.J_w_v.row(0) + gy * px.J_w_v.row(1);
    out[0].J_r_v.z() -= 1.f;
    return true;
  }
};

static_assert(DataTerm<depth_constancy<>>);

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_DEPTH_CONSTANCY_HPP
