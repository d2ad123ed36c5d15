#ifndef KINTRAJ_FLOW_SCENE_FLOW_ENERGY_HPP
#define KINTRAJ_FLOW_SCENE_FLOW_ENERGY_HPP

/// \file
/// `scene_flow_energy<Terms...>`: the energy as a composition of data terms and one
/// regulariser (Quiroga et al. 2013, Eq. 2: E = E_D + E_M + E_R).

#include <array>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "kintraj/core/image.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/pyramid.hpp"

namespace kintraj::flow {

namespace detail {
template <class T>
constexpr int residual_count_of() {
  if constexpr (DataTerm<T>) return T::residual_count;
  else return 0;
}
}  // namespace detail

/// The energy E(v) = sum over data terms D of sum_x D.weight (or D.level_weight(level)) * rho_D(r_D(x; v)^2)
///                 + R.weight * sum_x omega(x) rho_R(|grad v(x)|^2)
/// for terms that each model `DataTerm` or `Regulariser` (exactly one regulariser).
/// Terms are held by value in `terms`, in the order given.
template <class... Terms>
struct scene_flow_energy {
  static_assert(((DataTerm<Terms> || Regulariser<Terms>) && ...),
                "every term of scene_flow_energy must model DataTerm or Regulariser");
  static_assert(((Regulariser<Terms> ? 1 : 0) + ... + 0) == 1, "scene_flow_energy needs exactly one Regulariser");

  std::tuple<Terms...> terms;

  scene_flow_energy() = default;
  explicit scene_flow_energy(Terms... t) : terms(std::move(t)...) {}

  /// Residuals per pixel over all data terms (the solver stores one linearisation per channel).
  static constexpr int residual_channels = (detail::residual_count_of<Terms>() + ... + 0);

  /// The `I`-th term.
  template <std::size_t I>
  auto& term() noexcept { return std::get<I>(terms); }
  template <std::size_t I>
  const auto& term() const noexcept { return std::get<I>(terms); }

  /// The regulariser.
  auto& regulariser() noexcept { return std::get<regulariser_index()>(terms); }
  const auto& regulariser() const noexcept { return std::get<regulariser_index()>(terms); }

  /// Calls f(term, first_channel) for each data term, in order; `first_channel` is a
  /// compile-time constant (std::integral_constant) giving its first residual channel.
  template <class F>
  void for_each_data_term(F&& f) {
    for_each_impl(std::forward<F>(f), std::index_sequence_for<Terms...>{}, *this);
  }
  template <class F>
  void for_each_data_term(F&& f) const {
    for_each_impl(std::forward<F>(f), std::index_sequence_for<Terms...>{}, *this);
  }

  /// The (non-linearised) energy at one pyramid level for the flow planes (vx, vy, vz)
  /// of that level's size.  Data terms count at pixels of frame t with depth; the
  /// regulariser at every pixel (forward differences, none across the far border), on
  /// v - offset where `offset` is given (the solver's rigid prior: o = T(X) - X).
  double evaluate(const level_data& lvl, const image<float>& vx, const image<float>& vy, const image<float>& vz,
                  const std::array<image<float>, 3>* offset = nullptr) const {
    double data = 0, reg = 0;
    const auto& R = regulariser();
    const int w = lvl.width(), h = lvl.height();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3f v(vx(x, y), vy(x, y), vz(x, y));
        pixel_state px;
        if (make_pixel_state(lvl, x, y, v, px)) {
          for_each_data_term([&](const auto& term, auto) {
            using T = std::remove_cvref_t<decltype(term)>;
            std::array<linear_residual, T::residual_count> res;
            if (!term.linearise(lvl, px, res.data())) return;
            float tw = term.weight;
            if constexpr (requires { term.level_weight(lvl); }) tw = static_cast<float>(term.level_weight(lvl));
            for (const auto& r : res) data += tw * term.penalty.value(r.r * r.r);
          });
        }
        auto r = [&](int c, int xx, int yy) {
          const image<float>& p = c == 0 ? vx : (c == 1 ? vy : vz);
          return offset ? p(xx, yy) - (*offset)[static_cast<std::size_t>(c)](xx, yy) : p(xx, yy);
        };
        float s = 0;
        for (int c = 0; c < 3; ++c) {
          if (x + 1 < w) s += sq(r(c, x + 1, y) - r(c, x, y));
          if (y + 1 < h) s += sq(r(c, x, y + 1) - r(c, x, y));
        }
        reg += R.weight * R.edge_weight(lvl, x, y) * R.penalty.value(s);
      }
    return data + reg;
  }

 private:
  static constexpr float sq(float a) noexcept { return a * a; }
  static constexpr std::size_t regulariser_index() {
    constexpr std::array<bool, sizeof...(Terms)> is_reg{Regulariser<Terms>...};
    for (std::size_t i = 0; i < is_reg.size(); ++i)
      if (is_reg[i]) return i;
    return 0;
  }
  template <std::size_t I>
  static constexpr int first_channel() {
    constexpr std::array<int, sizeof...(Terms)> counts{detail::residual_count_of<Terms>()...};
    int c = 0;
    for (std::size_t i = 0; i < I; ++i) c += counts[i];
    return c;
  }
  template <class F, std::size_t... I, class Self>
  static void for_each_impl(F&& f, std::index_sequence<I...>, Self& self) {
    auto one = [&]<std::size_t K>(std::integral_constant<std::size_t, K>) {
      using T = std::tuple_element_t<K, std::tuple<Terms...>>;
      if constexpr (DataTerm<T>) f(std::get<K>(self.terms), std::integral_constant<int, first_channel<K>()>{});
    };
    (one(std::integral_constant<std::size_t, I>{}), ...);
  }
};

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_SCENE_FLOW_ENERGY_HPP
