#ifndef KINTRAJ_FLOW_CONCEPTS_HPP
#define KINTRAJ_FLOW_CONCEPTS_HPP

/// \file
/// The scene-flow concept family: robust penalties, data terms and regularisers.
///
/// The energy (Quiroga et al. 2013, Eq. 2; docs/scene_flow.md) is a sum of terms, each a
/// model of `DataTerm` or `Regulariser` and each holding a `Penalty`; the solver
/// (`scene_flow_solver`) only sees these concepts, so terms can be added, dropped or
/// replaced without touching it.

#include <concepts>
#include <type_traits>

namespace kintraj {

/// A robust penalty on a squared residual s = r^2 >= 0 (ceres::LossFunction convention):
///   p.value(s) == rho(s),  p.weight(s) == rho'(s)  (the IRLS weight).
/// Laws (checked by kintraj/testing/penalty_laws.hpp): rho(0) = 0, rho'(0) = 1,
/// rho'(s) > 0, rho' non-increasing in s, and value' == weight.
template <class P, class T = float>
concept Penalty = std::floating_point<T> && std::copy_constructible<P> && requires(const P& p, T s) {
  { p.value(s) } -> std::convertible_to<T>;
  { p.weight(s) } -> std::convertible_to<T>;
};

/// True when rho(r^2) is convex in the residual r (so IRLS on it has a unique minimiser
/// for a linear residual).  Each convex model specialises it; the default is false.
template <class P>
inline constexpr bool is_convex_penalty_v = false;

namespace flow {

struct level_data;
struct pixel_state;
struct linear_residual;

/// A data term: a sum over pixels of weight * rho(r_k(v)^2) for its `residual_count`
/// residuals r_k, each linearised at the current estimate v0:
///   r_k(v) ~= r_k(v0) + J_r_v (v - v0)    (J_r_v = d r_k / d v, 1x3).
/// `d.linearise(level, px, out)` writes `residual_count` `linear_residual`s for the pixel
/// `px` (its point X, the estimate v0, the warped position W(x; v0) and d W / d v) and
/// returns false where the term is off at that pixel (e.g. a missing depth).
/// Laws (tests/flow/*): J_r_v equals the central-difference derivative of the residual;
/// the residuals are those of the non-linearised term at v0 (the energy evaluation uses them).
/// Optional abilities, detected with `requires`: `d.begin_pair(frame_t, frame_t1)` (once per
/// pair, at full resolution, e.g. to match features) and `d.begin_level(level)` (once per
/// pyramid level, e.g. to rasterise matches or precompute derivative images), and
/// `d.level_weight(level)` (the weight to use at that level instead of `d.weight`, e.g. a
/// matching term that guides the coarse levels and fades at the fine ones).
template <class D>
concept DataTerm = std::copy_constructible<D> &&
    requires(const D& d, const level_data& lvl, const pixel_state& px, linear_residual* out) {
      requires std::integral<std::remove_cvref_t<decltype(D::residual_count)>>;
      requires(D::residual_count > 0);
      requires Penalty<std::remove_cvref_t<decltype(d.penalty)>>;
      { d.weight } -> std::convertible_to<float>;
      { d.linearise(lvl, px, out) } -> std::same_as<bool>;
    };

/// A regulariser: weight * sum over pixels of omega(x) rho(|grad vx|^2 + |grad vy|^2 + |grad vz|^2),
/// with `r.edge_weight(level, x, y)` = omega(x) >= 0 (e.g. exp(-alpha |grad Z_t(x)|),
/// Quiroga et al. 2013, Eq. 7) and `r.penalty` a `Penalty`.
/// Laws: 0 <= omega <= 1 and omega is 1 on a constant depth map.
template <class R>
concept Regulariser = std::copy_constructible<R> && requires(const R& r, const level_data& lvl, int x, int y) {
  requires Penalty<std::remove_cvref_t<decltype(r.penalty)>>;
  { r.weight } -> std::convertible_to<float>;
  { r.edge_weight(lvl, x, y) } -> std::convertible_to<float>;
};

}  // namespace flow
}  // namespace kintraj

#endif  // KINTRAJ_FLOW_CONCEPTS_HPP
