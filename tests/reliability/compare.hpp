#ifndef KINTRAJ_TESTS_RELIABILITY_COMPARE_HPP
#define KINTRAJ_TESTS_RELIABILITY_COMPARE_HPP

// Bitwise and tolerance comparison of results, for the determinism and thread-safety tests.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "kintraj/core/scene_flow_field.hpp"

namespace kintraj::reliability {

/// Same size and every float of every plane identical bit for bit (NaN payloads included).
inline bool bit_identical(const image<float>& a, const image<float>& b) {
  if (!a.same_size(b)) return false;
  for (int y = 0; y < a.height(); ++y)
    if (std::memcmp(a.row(y), b.row(y), sizeof(float) * static_cast<std::size_t>(a.width())) != 0) return false;
  return true;
}
inline bool bit_identical(const scene_flow_field& a, const scene_flow_field& b) {
  return bit_identical(a.vx, b.vx) && bit_identical(a.vy, b.vy) && bit_identical(a.vz, b.vz);
}

/// The largest |a - b| over pixels where both have an estimate; +inf when the sizes or
/// the sets of valid pixels differ.
inline double max_difference(const scene_flow_field& a, const scene_flow_field& b) {
  if (a.width() != b.width() || a.height() != b.height()) return INFINITY;
  double m = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (a.valid(x, y) != b.valid(x, y)) return INFINITY;
      if (a.valid(x, y)) m = std::max(m, static_cast<double>((a(x, y) - b(x, y)).cwiseAbs().maxCoeff()));
    }
  return m;
}

}  // namespace kintraj::reliability

#endif
