#ifndef KINTRAJ_TRACK_MEDIAN_FLOW_MOTION_HPP
#define KINTRAJ_TRACK_MEDIAN_FLOW_MOTION_HPP

/// \file
/// `median_flow_motion`: a point moves by the per-component median of the scene
/// flow around its pixel (Wang et al. 2011, Eq. 1, lifted to 3-D).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/track/concepts.hpp"
#include "kintraj/track/surface_depth.hpp"
#include "kintraj/track/track_step.hpp"

namespace kintraj::track {

/// How the 3-D point of a track is kept consistent with its pixel after a step.
enum class depth_update {
  /// P_{t+1} = back_project(x_{t+1}, Z_{t+1}(x_{t+1})): the point is put back on the
  /// surface that frame t+1 observes along the ray of its new pixel x_{t+1} = project(P_t + d)
  /// (`surface_depth`: interpolated over the surface its nearest pixel sees; unchanged without depth).
  /// The flow's error along the ray is removed every frame, so it does not accumulate
  /// (docs/trajectories.md measures it).  The default.
  observed,
  /// P_{t+1} = P_t + d: trust the flow; the depth maps only serve the pruning checks.
  flow,
};

/// P_{t+1} = P_t + med(v)|_{window around x_t}, x_{t+1} = project(P_{t+1}) (Wang 2011, Eq. 1,
/// with the optical flow replaced by the scene flow v as in Castillo et al.).
///
/// The window is `window x window` pixels centred on the pixel nearest x_t, clipped to the
/// image; the median is taken per component over the pixels with an estimate (all three
/// components finite) and is defined only when they are a strict majority of the window's
/// in-image pixels (so a track at the edge of a hole in the flow stops rather than follows a
/// minority).  An even count takes the mean of the two middle values.
struct median_flow_motion {
  int window = 3;                            ///< odd, 1 to 15 pixels (Wang: 3)
  depth_update update = depth_update::observed;

  static constexpr int max_window = 15;

  /// The median displacement at pixel `px` of `flow`; nullopt outside the field or
  /// without a majority of estimates.  Throws `invalid_argument` on a bad window.
  std::optional<Eigen::Vector3d> displacement(const scene_flow_field& flow, const Eigen::Vector2f& px) const {
    if (window < 1 || window > max_window || window % 2 == 0)
      throw invalid_argument("median_flow_motion: window must be odd and in [1, 15], got " + std::to_string(window));
    if (!(std::isfinite(px.x()) && std::isfinite(px.y()))) return std::nullopt;
    const long cx = std::lround(px.x()), cy = std::lround(px.y());
    if (cx < 0 || cy < 0 || cx >= flow.width() || cy >= flow.height()) return std::nullopt;
    const int r = window / 2;
    const int x0 = std::max<int>(0, static_cast<int>(cx) - r), x1 = std::min<int>(flow.width() - 1, static_cast<int>(cx) + r);
    const int y0 = std::max<int>(0, static_cast<int>(cy) - r), y1 = std::min<int>(flow.height() - 1, static_cast<int>(cy) + r);

    std::array<float, max_window * max_window> bx, by, bz;
    std::size_t n = 0, total = 0;
    for (int y = y0; y <= y1; ++y) {
      const float* rx = flow.vx.row(y);
      const float* ry = flow.vy.row(y);
      const float* rz = flow.vz.row(y);
      for (int x = x0; x <= x1; ++x) {
        ++total;
        if (!(std::isfinite(rx[x]) && std::isfinite(ry[x]) && std::isfinite(rz[x]))) continue;
        bx[n] = rx[x];
        by[n] = ry[x];
        bz[n] = rz[x];
        ++n;
      }
    }
    if (2 * n <= total) return std::nullopt;
    return Eigen::Vector3d(median(bx.data(), n), median(by.data(), n), median(bz.data(), n));
  }

  /// The track's point and pixel in `next` after moving `p` by `d`; see `depth_update`.
  /// The pixel is NaN when P + d is not in front of the camera.
  track_point advance(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const rgbd_frame& next) const {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    track_point out;
    out.point = p + d;
    if (!(out.point.z() > 0) || !out.point.allFinite()) {
      out.pixel = Eigen::Vector2f(nan, nan);
      return out;
    }
    const Eigen::Vector2d uv = next.camera.project(out.point);
    out.pixel = uv.cast<float>();
    if (update == depth_update::observed) {
      // Back-project the float pixel that is stored, so project(point) == pixel holds exactly
      // up to double rounding.
      const double z = surface_depth(next.depth_m, out.pixel.x(), out.pixel.y());
      if (std::isfinite(z) && z > 0) out.point = next.camera.back_project(out.pixel.x(), out.pixel.y(), z);
    }
    return out;
  }

 private:
  static double median(float* v, std::size_t n) {
    const std::size_t mid = n / 2;
    std::nth_element(v, v + mid, v + n);
    const double hi = v[mid];
    if (n % 2 == 1) return hi;
    const double lo = *std::max_element(v, v + mid);
    return 0.5 * (lo + hi);
  }
};

static_assert(MotionPolicy<median_flow_motion>);

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_MEDIAN_FLOW_MOTION_HPP
