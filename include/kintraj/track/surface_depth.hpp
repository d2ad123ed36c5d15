#ifndef KINTRAJ_TRACK_SURFACE_DEPTH_HPP
#define KINTRAJ_TRACK_SURFACE_DEPTH_HPP

/// \file
/// `surface_depth`: the depth of a frame at a sub-pixel position, interpolated over
/// the surface its nearest pixel sees, so a point at a depth edge never reads a blend
/// of foreground and background.

#include <array>
#include <cmath>
#include <limits>

#include "kintraj/core/image.hpp"

namespace kintraj::track {

/// The depth (metres) at (u, v) of the surface that the pixel nearest to (u, v) sees.
///
/// With the bilinear weights w_k of the four pixels around (u, v), their depths z_k and z_n the
/// depth of the nearest pixel: the result is sum_S w_k z_k / sum_S w_k over
/// S = {k : w_k > 0, |z_k - z_n| <= band * z_n}, the neighbours on the nearest pixel's surface.
/// Where the four lie on one surface this is plain bilinear interpolation; at a depth edge it
/// never blends the two sides (a blend would let a tracked point slide along z a little every
/// frame without ever tripping an occlusion test).  NaN when the nearest pixel has no depth or
/// (u, v) is outside the image or not finite.
inline double surface_depth(const image<float>& depth_m, double u, double v, double band = 0.02) noexcept {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(u >= 0 && v >= 0 && u <= depth_m.width() - 1.0 && v <= depth_m.height() - 1.0)) return nan;
  const double zn = depth_m(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  if (!std::isfinite(zn)) return nan;
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const int x1 = x0 + 1 < depth_m.width() ? x0 + 1 : x0;
  const int y1 = y0 + 1 < depth_m.height() ? y0 + 1 : y0;
  const double ax = u - x0, ay = v - y0;
  const std::array<double, 4> w = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  const std::array<double, 4> z = {depth_m(x0, y0), depth_m(x1, y0), depth_m(x0, y1), depth_m(x1, y1)};
  double sw = 0, swz = 0;
  for (int k = 0; k < 4; ++k) {
    if (!(w[k] > 0) || !std::isfinite(z[k]) || std::abs(z[k] - zn) > band * zn) continue;
    sw += w[k];
    swz += w[k] * z[k];
  }
  return sw > 0 ? swz / sw : zn;
}

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_SURFACE_DEPTH_HPP
