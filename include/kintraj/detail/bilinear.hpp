#ifndef KINTRAJ_DETAIL_BILINEAR_HPP
#define KINTRAJ_DETAIL_BILINEAR_HPP

/// \file
/// The solver's inner-loop bilinear sampler (float, no optional, NaN outside).

#include <algorithm>
#include <limits>

#include "kintraj/core/image.hpp"

namespace kintraj::detail {

/// Bilinear sample of `im` at (x, y), pixel centres at integers.  NaN when (x, y) is
/// outside [0, w-1] x [0, h-1] or not finite; any NaN among the four neighbours
/// propagates (so a warp that touches a missing depth stays missing).
inline float bilinear(const image<float>& im, float x, float y) noexcept {
  const float xmax = static_cast<float>(im.width() - 1), ymax = static_cast<float>(im.height() - 1);
  if (!(x >= 0.f && y >= 0.f && x <= xmax && y <= ymax)) return std::numeric_limits<float>::quiet_NaN();
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, im.width() - 1), y1 = std::min(y0 + 1, im.height() - 1);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  const float* r0 = im.row(y0);
  const float* r1 = im.row(y1);
  return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x1]);
}

}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_BILINEAR_HPP
