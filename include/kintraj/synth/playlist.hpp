#ifndef KINTRAJ_SYNTH_PLAYLIST_HPP
#define KINTRAJ_SYNTH_PLAYLIST_HPP

/// \file
/// `synth::playlist`: several rendered videos played one after another as one stream
/// (a person performing gestures in a row, with rest between them), and the ground
/// truth of when each gesture is played.  For testing online recognition.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/synth/dataset.hpp"
#include "kintraj/synth/gesture.hpp"
#include "kintraj/synth/variation.hpp"
#include "kintraj/synth/video.hpp"

namespace kintraj::synth {

/// When one gesture is played in a stream: frames [first_frame, last_frame] show the
/// motion (raise, the gesture, lower; for flexion the gesture alone), rest elsewhere.
struct played_gesture {
  gesture kind = gesture::ring;
  int first_frame = 0;
  int last_frame = 0;
};

/// The videos of `specs` played in order as one `kintraj::SizedFrameSource`: frame k of video j
/// is stream frame o_j + k (o_j = frames of the videos before it), with timestamp
/// (o_j + k) / fps.  All specs must share size and fps (so the camera).
class playlist {
 public:
  explicit playlist(const std::vector<sequence_spec>& specs) {
    if (specs.empty()) throw invalid_argument("playlist: no videos");
    for (const auto& s : specs) {
      if (s.width != specs.front().width || s.height != specs.front().height || s.fps != specs.front().fps)
        throw invalid_argument("playlist: video '" + s.name + "' differs in size or fps from '" + specs.front().name + "'");
      videos_.emplace_back(s);
      offsets_.push_back(total_);
      total_ += videos_.back().size();
      const performance& m = s.motion;
      const double start = m.idle_before_s, end = m.duration_s() - m.idle_after_s;
      played_.push_back({m.kind, offsets_.back() + static_cast<int>(std::lround(start * s.fps)),
                         offsets_.back() + std::min(videos_.back().size() - 1, static_cast<int>(std::lround(end * s.fps)))});
    }
  }

  /// The next frame, or nullopt after the last frame of the last video.
  std::optional<rgbd_frame> next() {
    while (current_ < videos_.size()) {
      if (std::optional<rgbd_frame> f = videos_[current_].next()) {
        f->timestamp_s = (offsets_[current_] + videos_[current_].position() - 1) / fps();
        return f;
      }
      ++current_;
    }
    return std::nullopt;
  }
  /// All frames of all videos.
  int size() const noexcept { return total_; }
  void rewind() noexcept {
    for (auto& v : videos_) v.rewind();
    current_ = 0;
  }
  double fps() const noexcept { return videos_.front().spec().fps; }
  const std::vector<video>& videos() const noexcept { return videos_; }
  /// Where each video's gesture is played, in order.
  const std::vector<played_gesture>& played() const noexcept { return played_; }

 private:
  std::vector<video> videos_;
  std::vector<int> offsets_;
  std::vector<played_gesture> played_;
  std::size_t current_ = 0;
  int total_ = 0;
};

static_assert(kintraj::SizedFrameSource<playlist>);

/// One person of dataset `o` (subject index `subject`) performing `gestures` in a row:
/// repetition `rep` of each, drawn as `make_dataset` draws it, but all staged where the
/// first one stands (distance, lateral position, wall) so the person does not jump between
/// gestures, and with `idle_s` of rest before and after each gesture.  Adjacent videos meet
/// at the rest pose; only the small sway and tremor phases change there.
inline std::vector<sequence_spec> gesture_sequence(const dataset_options& o, int subject, const std::vector<gesture>& gestures,
                                                   int rep = 0, double idle_s = 1.0) {
  o.validate();
  if (gestures.empty()) throw invalid_argument("gesture_sequence: no gestures");
  if (subject < 0 || rep < 0) throw invalid_argument("gesture_sequence: subject and rep must be >= 0");
  if (!(idle_s >= 0 && std::isfinite(idle_s))) throw invalid_argument("gesture_sequence: idle_s must be >= 0");
  const subject_params person = sample_subject(o.ranges, o.variation(), o.seed, subject);
  const kinect_v1_noise sensor = sensor_at(o.sensor, o.noise());
  std::vector<sequence_spec> out;
  for (const gesture g : gestures) {
    sequence_spec q = sample_repetition(o.ranges, o.variation(), person, g, rep, o.seed);
    if (!out.empty()) {
      q.stage = out.front().stage;
      q.wall_distance_m = out.front().wall_distance_m;
    }
    q.motion.idle_before_s = q.motion.idle_after_s = idle_s;
    q.name = person.id + "_seq" + std::to_string(out.size() + 1) + "_" + std::string(to_string(g));
    apply_rendering(o, sensor, q);
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_PLAYLIST_HPP
