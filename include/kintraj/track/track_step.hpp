#ifndef KINTRAJ_TRACK_TRACK_STEP_HPP
#define KINTRAJ_TRACK_TRACK_STEP_HPP

/// \file
/// The vocabulary the tracking policies share: a tracked point, one proposed step
/// of it from frame t to frame t+1, why a track stops and why a finished one is rejected.

#include <limits>
#include <string_view>

#include <Eigen/Core>

namespace kintraj::track {

/// Where a track is in one frame: its 3-D point (metres, camera frame) and its
/// pixel (pixels, centres at integer coordinates).
struct track_point {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();
};

/// One proposed step of a track from frame t to frame t+1, as the tracker hands it
/// to the pruning policy.
///  - `previous`: P_t;
///  - `predicted`: P_t + d, the point the scene flow alone predicts (Wang 2011, Eq. 1 lifted to 3-D);
///  - `next`: what the motion policy made of it (its pixel in frame t+1 and its point);
///  - `inside`: `next.pixel` lies in frame t+1 (and the predicted point in front of the camera);
///  - `observed_depth_m`: the depth of frame t+1 at `next.pixel` on the surface its nearest pixel
///    sees (`surface_depth`), NaN where missing or outside;
///  - `fb_error_m`: |d_forward + d_backward(next.pixel)|, the forward-backward round-trip
///    error in metres; NaN when no backward flow was given or it has no value there.
struct track_step {
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();
  track_point next;
  bool inside = false;
  double observed_depth_m = std::numeric_limits<double>::quiet_NaN();
  double fb_error_m = std::numeric_limits<double>::quiet_NaN();
};

/// Why a live track stops (or `none`: it goes on).
enum class stop_reason {
  none,           ///< keeps going
  left_image,     ///< its next pixel is outside frame t+1
  missing_depth,  ///< frame t+1 has no depth at its next pixel
  occluded,       ///< the observed depth differs from the predicted one by more than the jump threshold
  inconsistent,   ///< forward-backward round trip error above threshold
  no_flow,        ///< the scene flow has no (majority-valid) estimate around its pixel
  crowded,        ///< another, older track reached the same grid cell (one track per cell)
  complete,       ///< reached the maximum length L
  end_of_stream,  ///< `finish()` or a restart flushed it
};

/// The verdict on a finished track.
enum class verdict {
  accepted,
  too_short,  ///< fewer steps than the minimum length
  static_track,  ///< spread of its points below the threshold (Wang 2011, Sec. 2.2: static trajectories)
  erratic,    ///< one step too large, absolutely or relative to the whole length (Wang 2011, Sec. 2.2)
};

/// A short English name for a stop reason (for reports and logs).
constexpr std::string_view to_string(stop_reason r) noexcept {
  switch (r) {
    case stop_reason::none: return "none";
    case stop_reason::left_image: return "left_image";
    case stop_reason::missing_depth: return "missing_depth";
    case stop_reason::occluded: return "occluded";
    case stop_reason::inconsistent: return "inconsistent";
    case stop_reason::no_flow: return "no_flow";
    case stop_reason::crowded: return "crowded";
    case stop_reason::complete: return "complete";
    case stop_reason::end_of_stream: return "end_of_stream";
  }
  return "unknown";
}

/// A short English name for a verdict.
constexpr std::string_view to_string(verdict v) noexcept {
  switch (v) {
    case verdict::accepted: return "accepted";
    case verdict::too_short: return "too_short";
    case verdict::static_track: return "static";
    case verdict::erratic: return "erratic";
  }
  return "unknown";
}

}  // namespace kintraj::track

#endif  // KINTRAJ_TRACK_TRACK_STEP_HPP
