#ifndef KINTRAJ_FLOW_GEMAN_MCCLURE_HPP
#define KINTRAJ_FLOW_GEMAN_MCCLURE_HPP

/// \file
/// The Geman-McClure penalty: bounded, strongly redescending.

#include <concepts>

#include "kintraj/flow/concepts.hpp"

namespace kintraj {

/// Geman-McClure (Geman & McClure 1987), normalised to rho'(0) = 1, on s = r^2:
///   rho(s) = a^2 s / (a^2 + s),  rho'(s) = a^4 / (a^2 + s)^2.
/// Bounded by a^2 (a gross outlier costs at most a^2); not convex in r.
template <std::floating_point T = float>
struct geman_mcclure {
  T a = T(1e-2);  ///< scale, in residual units (> 0)
  T value(T s) const noexcept { return a * a * s / (a * a + s); }
  T weight(T s) const noexcept {
    const T d = a * a + s;
    return a * a * a * a / (d * d);
  }
};

static_assert(Penalty<geman_mcclure<float>> && Penalty<geman_mcclure<double>, double>);
static_assert(!is_convex_penalty_v<geman_mcclure<float>>);

}  // namespace kintraj

#endif  // KINTRAJ_FLOW_GEMAN_MCCLURE_HPP
