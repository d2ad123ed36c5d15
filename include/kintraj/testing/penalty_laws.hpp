#ifndef KINTRAJ_TESTING_PENALTY_LAWS_HPP
#define KINTRAJ_TESTING_PENALTY_LAWS_HPP

/// \file
/// A law checker for models of `kintraj::Penalty`, for users' own penalties
/// (after ceres' AssertLossFunctionIsValid).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "kintraj/flow/concepts.hpp"

namespace kintraj::testing {

/// The outcome of `check_penalty_laws`: `ok` when every law holds, else `message`
/// names the first law that failed and where.
struct penalty_law_report {
  bool ok = true;
  std::string message;
};

/// Checks the `Penalty` laws on a grid of squared residuals s in [0, s_max]
/// (`samples` points, geometric spacing so that both the quadratic core and the tail
/// are probed):
///   rho(0) = 0;  rho'(0) = 1;  rho'(s) > 0;  rho'(s_{i+1}) <= rho'(s_i) (non-increasing);
///   (rho(s + h) - rho(s - h)) / 2h == rho'(s)  (central differences, relative tolerance `tol`).
/// `tol` defaults to 1e-2 for float and 1e-6 for double.
template <std::floating_point T, class P>
  requires Penalty<P, T>
penalty_law_report check_penalty_laws(const P& p, T s_max, int samples = 200, T tol = T(-1)) {
  if (tol < 0) tol = std::is_same_v<T, float> ? T(1e-2) : T(1e-6);
  std::ostringstream msg;
  auto fail = [&](const std::string& what) { return penalty_law_report{false, what}; };
  const T v0 = static_cast<T>(p.value(T(0))), w0 = static_cast<T>(p.weight(T(0)));
  if (!(std::abs(v0) <= std::numeric_limits<T>::epsilon())) {
    msg << "rho(0) = " << v0 << ", expected 0";
    return fail(msg.str());
  }
  if (!(std::abs(w0 - 1) <= tol)) {
    msg << "rho'(0) = " << w0 << ", expected 1";
    return fail(msg.str());
  }
  std::vector<T> s(static_cast<std::size_t>(samples));
  const T s_min = s_max * T(1e-6);
  for (int i = 0; i < samples; ++i)
    s[static_cast<std::size_t>(i)] = s_min * std::pow(s_max / s_min, T(i) / T(samples - 1));
  T previous = w0;
  for (const T si : s) {
    const T w = static_cast<T>(p.weight(si));
    if (!(w > 0)) {
      msg << "rho'(" << si << ") = " << w << ", expected > 0";
      return fail(msg.str());
    }
    if (!(w <= previous * (1 + std::numeric_limits<T>::epsilon() * 8))) {
      msg << "rho' increases: rho'(" << si << ") = " << w << " > " << previous;
      return fail(msg.str());
    }
    previous = w;
    // Central differences, using a step that keeps s - h >= 0 and a rounding error << tol.
    const T h = si * (std::is_same_v<T, float> ? T(1e-2) : T(1e-4));
    const T numeric = (static_cast<T>(p.value(si + h)) - static_cast<T>(p.value(si - h))) / (2 * h);
    if (!(std::abs(numeric - w) <= tol * std::max(std::abs(w), T(1e-3)))) {
      msg << "rho'(" << si << ") = " << w << " but (rho(s+h) - rho(s-h)) / 2h = " << numeric;
      return fail(msg.str());
    }
  }
  return {};
}

}  // namespace kintraj::testing

#endif  // KINTRAJ_TESTING_PENALTY_LAWS_HPP
