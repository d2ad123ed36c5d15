#ifndef KINTRAJ_FLOW_LIFT_OPTICAL_FLOW_HPP
#define KINTRAJ_FLOW_LIFT_OPTICAL_FLOW_HPP

/// \file
/// Lifting an image-plane flow to scene flow through two depth maps (the baseline every
/// optical-flow peer is scored with).

#include <cmath>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/detail/bilinear.hpp"

namespace kintraj::flow {

/// v(x) = back_project(x + u(x), Z_{t+1}(x + u(x))) - back_project(x, Z_t(x)), with bilinear
/// Z_{t+1}; NaN where u is NaN, either depth is missing or x + u leaves the image.
inline scene_flow_field lift_optical_flow(const optical_flow_field& of, const rgbd_frame& t, const rgbd_frame& t1) {
  const int w = t.width(), h = t.height();
  if (of.u.width() != w || of.u.height() != h || of.v.width() != w || of.v.height() != h || t1.width() != w ||
      t1.height() != h)
    throw invalid_argument("lift_optical_flow: flow and frames must have one size");
  scene_flow_field sf(w, h);
  const auto ca = t.camera.cast<float>(), cb = t1.camera.cast<float>();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = t.depth_m(x, y), u = of.u(x, y), v = of.v(x, y);
      if (std::isnan(z) || std::isnan(u) || std::isnan(v)) continue;
      const float x2 = static_cast<float>(x) + u, y2 = static_cast<float>(y) + v;
      const float z2 = kintraj::detail::bilinear(t1.depth_m, x2, y2);
      if (std::isnan(z2)) continue;
      sf.set(x, y, cb.back_project(x2, y2, z2) - ca.back_project(static_cast<float>(x), static_cast<float>(y), z));
    }
  return sf;
}

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_LIFT_OPTICAL_FLOW_HPP
