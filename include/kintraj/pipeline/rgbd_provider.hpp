#ifndef KINTRAJ_PIPELINE_RGBD_PROVIDER_HPP
#define KINTRAJ_PIPELINE_RGBD_PROVIDER_HPP

/// \file
/// The trajectory provider of `sequence,subject,gesture` manifests: scene flow +
/// dense tracking over each RGB-D sequence folder (track_video).

#include <cstdio>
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

/// Sequence folders -> trajectories through scene flow and the dense tracker with `p`.
/// `options` chooses the layout and may override the camera (else camera.yaml of the
/// folder or its parent).  A sequence with fewer than two frames is an error naming it.
inline trajectory_provider rgbd_sequence_provider(video_tracking_params p = {}, io::sequence_options options = {}) {
  return {"rgbd-sequence",
          [p, options](const std::filesystem::path& dir) {
            io::rgbd_sequence seq(dir, options);
            seq.require_frames(2, "tracking");
            return track_video(seq, p);
          },
          [p, options](const std::filesystem::path& dir) { return rgbd_sequence_key(io::rgbd_sequence(dir, options), p); }};
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_RGBD_PROVIDER_HPP
