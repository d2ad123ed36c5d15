#ifndef KINTRAJ_FLOW_CHARBONNIER_HPP
#define KINTRAJ_FLOW_CHARBONNIER_HPP

/// \file
/// The Charbonnier penalty, a smooth L1 (Quiroga et al. 2013, Eq. 1).

#include <cmath>
#include <concepts>

#include "kintraj/flow/concepts.hpp"

namespace kintraj {

/// Charbonnier: rho(s) = 2 eps^2 (sqrt(1 + s / eps^2) - 1), rho'(s) = (1 + s / eps^2)^(-1/2),
/// on the squared residual s = r^2.  For |r| >> eps it behaves as 2 eps |r| (an L1 of slope
/// 2 eps); the same shape as ceres::SoftLOneLoss(a = eps).  Convex in r.
template <std::floating_point T = float>
struct charbonnier {
  T eps = T(1e-3);  ///< transition scale, in residual units (> 0)
  // 2 eps^2 (sqrt(1 + q) - 1) == 2 s / (sqrt(1 + q) + 1) with q = s / eps^2: no cancellation near 0.
  T value(T s) const noexcept { return 2 * s / (std::sqrt(1 + s / (eps * eps)) + 1); }
  T weight(T s) const noexcept { return 1 / std::sqrt(1 + s / (eps * eps)); }
};

template <std::floating_point T>
inline constexpr bool is_convex_penalty_v<charbonnier<T>> = true;

static_assert(Penalty<charbonnier<float>> && Penalty<charbonnier<double>, double>);

}  // namespace kintraj

#endif  // KINTRAJ_FLOW_CHARBONNIER_HPP
