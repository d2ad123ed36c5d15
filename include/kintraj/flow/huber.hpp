#ifndef KINTRAJ_FLOW_HUBER_HPP
#define KINTRAJ_FLOW_HUBER_HPP

/// \file
/// The Huber penalty: quadratic near zero, linear in |r| beyond `delta`.

#include <cmath>
#include <concepts>

#include "kintraj/flow/concepts.hpp"

namespace kintraj {

/// Huber (Huber 1964; ceres::HuberLoss(a = delta)) on the squared residual s = r^2:
///   rho(s) = s                          for s <= delta^2,
///   rho(s) = 2 delta sqrt(s) - delta^2  otherwise;
///   rho'(s) = min(1, delta / sqrt(s)).
/// Convex in r, C1 at s = delta^2.
template <std::floating_point T = float>
struct huber {
  T delta = T(1e-2);  ///< residual at which the quadratic becomes linear (> 0)
  T value(T s) const noexcept { return s <= delta * delta ? s : 2 * delta * std::sqrt(s) - delta * delta; }
  T weight(T s) const noexcept { return s <= delta * delta ? T(1) : delta / std::sqrt(s); }
};

template <std::floating_point T>
inline constexpr bool is_convex_penalty_v<huber<T>> = true;

static_assert(Penalty<huber<float>> && Penalty<huber<double>, double>);

}  // namespace kintraj

#endif  // KINTRAJ_FLOW_HUBER_HPP
