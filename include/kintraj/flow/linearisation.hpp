#ifndef KINTRAJ_FLOW_LINEARISATION_HPP
#define KINTRAJ_FLOW_LINEARISATION_HPP

/// \file
/// What a data term is handed at a pixel (`pixel_state`) and what it returns
/// (`linear_residual`): the vocabulary of the `DataTerm` concept.

#include <cmath>

#include <Eigen/Core>

#include "kintraj/flow/pyramid.hpp"

namespace kintraj::flow {

/// A pixel x of frame t at the current estimate v0 (all at one pyramid level):
///   X = back_project(x, Z_t(x)),  P = X + v0,  w = W(x; v0) = project(P),
///   J_w_v = d W / d v = J_uv_X(P)  (Quiroga et al. 2013, Eq. 4, chain rule through the projection).
struct pixel_state {
  int x = 0, y = 0;                                    ///< level pixel
  Eigen::Vector3f X = Eigen::Vector3f::Zero();         ///< metres, camera of frame t
  Eigen::Vector3f v = Eigen::Vector3f::Zero();         ///< v0, metres per frame
  Eigen::Vector3f P = Eigen::Vector3f::Zero();         ///< X + v0
  Eigen::Vector2f w = Eigen::Vector2f::Zero();         ///< warped position, level pixels
  Eigen::Matrix<float, 2, 3> J_w_v = Eigen::Matrix<float, 2, 3>::Zero();  ///< pixels per metre
};

/// One residual linearised at v0: r(v) ~= r + J_r_v (v - v0).
struct linear_residual {
  float r = 0.f;
  Eigen::RowVector3f J_r_v = Eigen::RowVector3f::Zero();
};

/// Fills `out` for pixel (x, y) of `lvl` at estimate `v`; false where frame t has no
/// depth there or the moved point P is not in front of the camera (P.z <= 1 mm).
inline bool make_pixel_state(const level_data& lvl, int x, int y, const Eigen::Vector3f& v, pixel_state& out) noexcept {
  const float z = lvl.Z1(x, y);
  if (std::isnan(z)) return false;
  out.x = x;
  out.y = y;
  out.X = lvl.camera.back_project(static_cast<float>(x), static_cast<float>(y), z);
  out.v = v;
  out.P = out.X + v;
  if (!(out.P.z() > 1e-3f)) return false;
  out.w = lvl.camera.project(out.P);
  out.J_w_v = lvl.camera.J_uv_X(out.P);
  return true;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_LINEARISATION_HPP
