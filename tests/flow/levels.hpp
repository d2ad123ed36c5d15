#ifndef KINTRAJ_TESTS_FLOW_LEVELS_HPP
#define KINTRAJ_TESTS_FLOW_LEVELS_HPP

// Hand-made pyramid levels for the data-term derivative tests.

#include <cmath>
#include <functional>

#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/pyramid.hpp"

namespace kintraj::test_levels {

/// A single full-resolution level whose four planes are given by functions of the pixel
/// (derivative planes filled as the pyramid does).
inline flow::level_data make_level(int w, int h, const std::function<float(int, int)>& I1,
                                   const std::function<float(int, int)>& Z1, const std::function<float(int, int)>& I2,
                                   const std::function<float(int, int)>& Z2) {
  flow::level_data L;
  L.camera = {100.f, 100.f, (w - 1) / 2.f, (h - 1) / 2.f, 1000.f};
  L.I1 = image<float>(w, h);
  L.Z1 = image<float>(w, h);
  L.I2 = image<float>(w, h);
  L.Z2 = image<float>(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      L.I1(x, y) = I1(x, y);
      L.Z1(x, y) = Z1(x, y);
      L.I2(x, y) = I2(x, y);
      L.Z2(x, y) = Z2(x, y);
    }
  flow::detail::finish_level(L);
  return L;
}

/// Central-difference derivative of residual k of `term` at pixel (x, y) and flow v, step h (metres).
template <class Term>
Eigen::RowVector3f numeric_jacobian(const Term& term, const flow::level_data& L, int x, int y,
                                    const Eigen::Vector3f& v, int k, float h) {
  Eigen::RowVector3f J;
  for (int i = 0; i < 3; ++i) {
    flow::linear_residual rp[Term::residual_count], rm[Term::residual_count];
    flow::pixel_state pp, pm;
    Eigen::Vector3f vp = v, vm = v;
    vp[i] += h;
    vm[i] -= h;
    flow::make_pixel_state(L, x, y, vp, pp);
    flow::make_pixel_state(L, x, y, vm, pm);
    term.linearise(L, pp, rp);
    term.linearise(L, pm, rm);
    J[i] = (rp[k].r - rm[k].r) / (2 * h);
  }
  return J;
}

}  // namespace kintraj::test_levels

#endif
