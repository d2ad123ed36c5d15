#ifndef KINTRAJ_FLOW_LORENTZIAN_HPP
#define KINTRAJ_FLOW_LORENTZIAN_HPP

/// \file
/// The Lorentzian (Cauchy) penalty, a redescending-weight robust loss.

#include <cmath>
#include <concepts>

#include "kintraj/flow/concepts.hpp"

namespace kintraj {

/// Lorentzian / Cauchy (Black & Anandan 1996; ceres::CauchyLoss(a)) on s = r^2:
///   rho(s) = a^2 log(1 + s / a^2),  rho'(s) = 1 / (1 + s / a^2).
/// Not convex in r (|r| > a is in the concave part): use it after a convex warm-up.
template <std::floating_point T = float>
struct lorentzian {
  T a = T(1e-2);  ///< scale, in residual units (> 0)
  T value(T s) const noexcept { return a * a * std::log1p(s / (a * a)); }
  T weight(T s) const noexcept { return 1 / (1 + s / (a * a)); }
};

/// The Cauchy loss is the Lorentzian under Ceres' name.
template <std::floating_point T = float>
using cauchy = lorentzian<T>;

static_assert(Penalty<lorentzian<float>> && Penalty<lorentzian<double>, double>);
static_assert(!is_convex_penalty_v<lorentzian<float>>);

}  // namespace kintraj

#endif  // KINTRAJ_FLOW_LORENTZIAN_HPP
