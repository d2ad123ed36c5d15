#ifndef KINTRAJ_PIPELINE_TRACK_VIDEO_HPP
#define KINTRAJ_PIPELINE_TRACK_VIDEO_HPP

/// \file
/// The RGB-D -> 3D+t trajectories pipeline: the scene flow between consecutive
/// frames of any frame source, fed to a dense tracker (the seed paper's Sec. 2).

#include <concepts>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/pipeline/video_tracker.hpp"
#include "kintraj/track/dense_tracker.hpp"

namespace kintraj::pipeline {

/// One frame of `track_video`, as its observer sees it (every reference is valid during the
/// call only).  `frame`, `flow` and `live` are at the tracker's working size (the input shrunk
/// to `video_tracking_params::max_width`); the trajectories `track_video` returns are in the
/// pixels of `input_size`.
struct video_step {
  std::size_t index;                       ///< frame index in the video, from 0
  const rgbd_frame& frame;                 ///< the frame, at the working size
  const scene_flow_field* flow;            ///< the flow into it (nullptr for the first frame)
  const std::vector<trajectory>& live;     ///< the tracks alive after it (empty after frame 0)
  const track::tracker_statistics& statistics;  ///< the tracker's counts so far
  flow::frame_size input_size;             ///< the size of the frames as the source gives them
};

/// Observer of the pipeline: called after each frame.  Used for progress, figures and videos.
using video_observer = std::function<void(const video_step&)>;

/// Precomputed scene flows: `flows(i)` is the flow from frame i - 1 to frame i (i >= 1), on
/// frame i - 1's pixels.
using flow_reader = std::function<scene_flow_field(std::size_t)>;

}  // namespace kintraj::pipeline

namespace kintraj::detail {
/// The loop of every `track_video`: each frame of `source` through `tracker` (solving the
/// flow, or reading it from `flows`), the observer after each.
template <class Tracker, class Source>
std::vector<trajectory> run_video(Tracker& tracker, Source& source, const pipeline::video_observer& observe,
                                  const pipeline::flow_reader* flows) {
  std::vector<trajectory> out;
  auto sink = [&](trajectory&& t) { out.push_back(std::move(t)); };
  std::optional<rgbd_frame> frame = source.next();
  if (!frame) throw invalid_argument("track_video: the video has no frames");
  for (std::size_t i = 0; frame; frame = source.next(), ++i) {
    const scene_flow_field* v = flows && i > 0 ? tracker.push(std::move(*frame), (*flows)(i), sink) : tracker.push(std::move(*frame), sink);
    if (observe) {
      const track::tracker_statistics st = tracker.statistics();
      observe(pipeline::video_step{i, tracker.last_frame(), v, tracker.live(), st, tracker.input_size()});
    }
  }
  tracker.finish(sink);
  return out;
}
}  // namespace kintraj::detail

namespace kintraj::pipeline {

/// The accepted trajectories of every frame `source` yields, in the order they finish, with
/// the scene flow of `energy` (any `scene_flow_energy<Terms...>`) and the solver of the preset,
/// through `video_tracker` (video_tracker.hpp, which says what each setting does).
/// Frames must share one size (a change throws `invalid_argument`); a source with fewer
/// than two frames throws `invalid_argument` (no motion can be seen in it).  A frame with
/// no depth at any pixel ends no video: the step from it has no flow, tracks resume after it.
template <kintraj::FrameSource Source, class Energy>
  requires(!std::same_as<std::remove_cvref_t<Energy>, video_tracking_params> && !std::is_convertible_v<Energy, flow_reader>)
std::vector<trajectory> track_video(Source& source, Energy energy, const video_tracking_params& p = {},
                                    const video_observer& observe = {}) {
  video_tracker<Energy> tracker(p, std::move(energy));
  return kintraj::detail::run_video(tracker, source, observe, nullptr);
}

/// `track_video` with the default energy of `p.flow_preset` (flow::make_default_energy).
template <kintraj::FrameSource Source>
std::vector<trajectory> track_video(Source& source, const video_tracking_params& p = {},
                                    const video_observer& observe = {}) {
  return track_video(source, flow::make_default_energy(p.flow_preset), p, observe);
}

/// `track_video` with precomputed scene flows (`flows(i)`, frame i - 1 to i) instead of the
/// solver: the same tracker, pruning and noise calibration (`p.flow_preset`, `warm_start` and
/// `static_camera` do not apply).  A flow of another size than the frames throws
/// `invalid_argument`.
template <kintraj::FrameSource Source>
std::vector<trajectory> track_video(Source& source, const flow_reader& flows, const video_tracking_params& p = {},
                                    const video_observer& observe = {}) {
  video_tracker<> tracker(p);
  return kintraj::detail::run_video(tracker, source, observe, &flows);
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_TRACK_VIDEO_HPP
