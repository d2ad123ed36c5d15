#ifndef KINTRAJ_CORE_RGBD_FRAME_HPP
#define KINTRAJ_CORE_RGBD_FRAME_HPP

/// \file
/// One registered RGB-D frame: intensity, depth in metres, colour, camera, time.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/image.hpp"

namespace kintraj {

/// An 8-bit colour pixel in R, G, B order.
struct rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const rgb8&) const = default;
};

/// A registered RGB-D frame.
///
/// Invariants (checked by `validate`): `intensity` and `depth_m` have the same
/// size; `colour` is empty or of that size too; intensity in [0, 1]; depth in
/// metres, > 0 where measured and NaN where missing (never 0, never negative).
struct rgbd_frame {
  image<float> intensity;  ///< grey level in [0, 1] (ITU-R BT.601 luma of the colour)
  image<float> depth_m;    ///< metres along the optical axis; NaN = no measurement
  image<rgb8> colour;      ///< optional, for visualisation; may be empty
  pinhole_camera<double> camera;
  double timestamp_s = std::numeric_limits<double>::quiet_NaN();  ///< seconds, NaN if unknown

  int width() const noexcept { return intensity.width(); }
  int height() const noexcept { return intensity.height(); }

  /// Throws `invalid_argument` naming the broken invariant.
  void validate() const {
    camera.validate();
    if (intensity.empty()) throw invalid_argument("rgbd_frame: empty intensity image");
    if (!intensity.same_size(depth_m))
      throw invalid_argument("rgbd_frame: intensity is " + dims(intensity) + " but depth is " + dims(depth_m));
    if (!colour.empty() && !colour.same_size(intensity))
      throw invalid_argument("rgbd_frame: colour is " + dims(colour) + " but intensity is " + dims(intensity));
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (int y = 0; y < depth_m.height(); ++y) {
      // A branch-free pass over the row first (it vectorises: validation runs on every
      // solve); the pixel-by-pixel search below only runs to name a bad pixel.
      const float* zr = depth_m.row(y);
      const float* ir = intensity.row(y);
      const int w = depth_m.width();
      int bad = 0;
      for (int x = 0; x < w; ++x)  // NaN depth passes: NaN <= 0 and NaN == inf are false
        bad |= (zr[x] <= 0.f ? 1 : 0) | (zr[x] == inf ? 1 : 0) | (ir[x] >= 0.f ? 0 : 1) | (ir[x] <= 1.f ? 0 : 1);
      if (bad == 0) continue;
      for (int x = 0; x < depth_m.width(); ++x) {
        const float z = depth_m(x, y);
        if (!(std::isnan(z) || (z > 0 && std::isfinite(z))))
          throw invalid_argument("rgbd_frame: depth must be > 0 and finite, or NaN for missing; got " +
                                 std::to_string(z) + " at (" + std::to_string(x) + ", " + std::to_string(y) + ")");
        const float i = intensity(x, y);
        if (!(i >= 0.f && i <= 1.f))
          throw invalid_argument("rgbd_frame: intensity outside [0, 1] at (" + std::to_string(x) + ", " +
                                 std::to_string(y) + ")");
      }
    }
  }

  /// Number of pixels with a depth measurement.
  std::size_t valid_depth_count() const noexcept {
    std::size_t n = 0;
    for (int y = 0; y < depth_m.height(); ++y)
      for (int x = 0; x < depth_m.width(); ++x) n += std::isnan(depth_m(x, y)) ? 0 : 1;
    return n;
  }

 private:
  template <class T>
  static std::string dims(const image<T>& im) {
    return std::to_string(im.width()) + "x" + std::to_string(im.height());
  }
};

}  // namespace kintraj

#endif  // KINTRAJ_CORE_RGBD_FRAME_HPP
