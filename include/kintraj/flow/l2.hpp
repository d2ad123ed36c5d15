#ifndef KINTRAJ_FLOW_L2_HPP
#define KINTRAJ_FLOW_L2_HPP

/// \file
/// The quadratic (least-squares) penalty.

#include <concepts>

#include "kintraj/flow/concepts.hpp"

namespace kintraj {

/// Least squares: rho(s) = s, rho'(s) = 1 on the squared residual s = r^2 (ceres::TrivialLoss).
/// Convex; not robust (one outlier can pull the estimate arbitrarily far).
template <std::floating_point T = float>
struct l2 {
  T value(T s) const noexcept { return s; }
  T weight(T) const noexcept { return T(1); }
};

template <std::floating_point T>
inline constexpr bool is_convex_penalty_v<l2<T>> = true;

static_assert(Penalty<l2<float>> && Penalty<l2<double>, double>);

}  // namespace kintraj

#endif  // KINTRAJ_FLOW_L2_HPP
