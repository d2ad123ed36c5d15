#ifndef KINTRAJ_FLOW_BRIGHTNESS_CONSTANCY_HPP
#define KINTRAJ_FLOW_BRIGHTNESS_CONSTANCY_HPP

/// \file
/// The brightness-constancy data term (Quiroga et al. 2013, Eq. 3).

#include <cmath>

#include "kintraj/detail/bilinear.hpp"
#include "kintraj/flow/charbonnier.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/pyramid.hpp"

namespace kintraj::flow {

/// weight * Psi_b(|I_{t+1}(W(x; v)) - I_t(x)|^2), one residual per pixel:
///   r = I_{t+1}(W(x; v0)) - I_t(x),
///   J_r_v = [d I_{t+1}/dx, d I_{t+1}/dy](W) * J_uv_X(X + v0)   (1x2 times 2x3).
/// Off where W leaves the image or frame t has no depth.  Units: intensity in [0, 1].
template <class P = charbonnier<float>>
  requires Penalty<P>
struct brightness_constancy {
  static constexpr int residual_count = 1;
  P penalty{};         ///< Psi_b, on squared intensity differences
  float weight = 1.f;  ///< multiplies the term

  bool linearise(const level_data& lvl, const pixel_state& px, linear_residual* out) const noexcept {
    const float I2 = kintraj::detail::bilinear(lvl.I2, px.w.x(), px.w.y());
    if (std::isnan(I2)) return false;
    const float gx = kintraj::detail::bilinear(lvl.I2x, px.w.x(), px.w.y());
    const float gy = kintraj::detail::bilinear(lvl.I2y, px.w.x(), px.w.y());
    out[0].r = I2 - lvl.I1(px.x, px.y);
    out[0].J_r_v = gx * px.J_w_v.row(0) + gy * px.J_w_v.row(1);
    return true;
  }
};

static_assert(DataTerm<brightness_constancy<>>);

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_BRIGHTNESS_CONSTANCY_HPP
