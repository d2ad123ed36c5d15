#ifndef KINTRAJ_CORE_SCENE_FLOW_FIELD_HPP
#define KINTRAJ_CORE_SCENE_FLOW_FIELD_HPP

/// \file
/// `scene_flow_field`: a dense 3-D motion field, three float planes.

#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/image.hpp"

namespace kintraj {

/// The 3-D displacement, metres per frame in the camera frame of frame t, of the
/// point seen at each pixel of frame t.  Planar storage (one plane per component)
/// so solver loops vectorise.  NaN in all three planes = no estimate (no depth).
struct scene_flow_field {
  image<float> vx, vy, vz;

  scene_flow_field() = default;
  /// A field of `w x h` pixels, every component NaN (no estimate yet).
  scene_flow_field(int w, int h)
      : vx(w, h, std::numeric_limits<float>::quiet_NaN()),
        vy(w, h, std::numeric_limits<float>::quiet_NaN()),
        vz(w, h, std::numeric_limits<float>::quiet_NaN()) {}

  int width() const noexcept { return vx.width(); }
  int height() const noexcept { return vx.height(); }
  bool empty() const noexcept { return vx.empty(); }
  bool valid(int x, int y) const noexcept { return !std::isnan(vx(x, y)); }

  Eigen::Vector3f operator()(int x, int y) const noexcept { return {vx(x, y), vy(x, y), vz(x, y)}; }
  void set(int x, int y, const Eigen::Vector3f& v) noexcept {
    vx(x, y) = v.x();
    vy(x, y) = v.y();
    vz(x, y) = v.z();
  }
};

/// The image-plane (optical) flow that a scene flow implies: for a pixel x of
/// frame t with depth Z, u = project(back_project(x, Z) + v) - x.  NaN where
/// either the flow or the depth is missing or the moved point is behind the camera.
struct optical_flow_field {
  image<float> u, v;  ///< pixels
};

inline optical_flow_field to_optical_flow(const scene_flow_field& sf, const image<float>& depth_m,
                                          const pinhole_camera<double>& cam) {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  optical_flow_field of{image<float>(sf.width(), sf.height(), nan), image<float>(sf.width(), sf.height(), nan)};
  for (int y = 0; y < sf.height(); ++y)
    for (int x = 0; x < sf.width(); ++x) {
      const double z = depth_m(x, y);
      if (std::isnan(z) || !sf.valid(x, y)) continue;
      const Eigen::Vector3d P = cam.back_project(x, y, z) + sf(x, y).cast<double>();
      if (!(P.z() > 0)) continue;
      const Eigen::Vector2d p = cam.project(P);
      of.u(x, y) = static_cast<float>(p.x() - x);
      of.v(x, y) = static_cast<float>(p.y() - y);
    }
  return of;
}

}  // namespace kintraj

#endif  // KINTRAJ_CORE_SCENE_FLOW_FIELD_HPP
