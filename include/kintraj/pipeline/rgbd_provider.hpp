#ifndef KINTRAJ_PIPELINE_RGBD_PROVIDER_HPP
#define KINTRAJ_PIPELINE_RGBD_PROVIDER_HPP

/// \file
/// The trajectory provider of `sequence,subject,gesture` manifests: scene flow +
/// dense tracking over each RGB-D sequence folder (track_video).

#include <cmath>
#include <cstdio>
#include <optional>
#include <filesystem>
#include <string>
#include <vector>

#include "kintraj/detail/hash.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/sequence.hpp"
#include "kintraj/pipeline/track_video.hpp"
#include "kintraj/pipeline/video_source.hpp"

namespace kintraj::pipeline {

/// A hash of everything a sequence's trajectories depend on: the bytes of every frame
/// file, the camera file in use, and the tracking parameters.
inline std::string rgbd_sequence_key(const io::rgbd_sequence& seq, const video_tracking_params& p) {
  std::uint64_t h = detail::fnv1a_offset;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    h = file_hash(seq.files(i).colour, h);
    h = file_hash(seq.files(i).depth, h);
  }
  const auto& c = seq.camera();
  char b[160];
  std::snprintf(b, sizeof b, "rgbd:%016llx|n=%zu|cam=%.9g,%.9g,%.9g,%.9g,%.9g|", static_cast<unsigned long long>(h), seq.size(),
                c.fx, c.fy, c.cx, c.cy, c.depth_scale);
  return b + p.key();
}

/// Throws `file_error` naming the sequence when its frame rate is known (camera.yaml, the
/// caller, a sensor or timestamps; not assumed) and differs from `expected_fps` by more than
/// 1 %: speeds and windows computed at the wrong rate would be silently wrong.
inline void check_sequence_fps(const io::rgbd_sequence& seq, double expected_fps) {
  if (seq.fps_source().rfind("assumed", 0) == 0) return;
  if (std::abs(seq.fps() - expected_fps) <= 0.01 * expected_fps) return;
  char b[320];
  std::snprintf(b, sizeof b, "is recorded at %.6g fps (%s) but the descriptors are computed at %.6g fps; "
                "compute them at the recording's rate, or state the data's true rate if the folder's is wrong "
                "(kintraj_gesture --fps)", seq.fps(), seq.fps_source().c_str(), expected_fps);
  throw file_error(seq.folder(), b);
}

/// Sequence folders -> trajectories through scene flow and the dense tracker with `p`.
/// `options` chooses the layout and may override the camera (else the nearest camera.yaml)
/// and the frame rate.  A sequence with fewer than two frames is an error naming it, and so
/// is one recorded at another rate than `expected_fps` when that is given
/// (`check_sequence_fps`).
inline trajectory_provider rgbd_sequence_provider(video_tracking_params p = {}, io::sequence_options options = {},
                                                  std::optional<double> expected_fps = std::nullopt) {
  return {"rgbd-sequence",
          [p, options, expected_fps](const std::filesystem::path& dir) {
            io::rgbd_sequence seq(dir, options);
            seq.require_frames(2, "tracking");
            if (expected_fps) check_sequence_fps(seq, *expected_fps);
            return track_video(seq, p);
          },
          [p, options](const std::filesystem::path& dir) { return rgbd_sequence_key(io::rgbd_sequence(dir, options), p); }};
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_RGBD_PROVIDER_HPP
