#ifndef KINTRAJ_PIPELINE_ONLINE_RECOGNIZER_HPP
#define KINTRAJ_PIPELINE_ONLINE_RECOGNIZER_HPP

/// \file
/// Online gesture recognition over any frame source: the scene flow of each new
/// frame pair feeds a streaming dense tracker; every N frames the track parts inside
/// a sliding window (default 2 s) are described and classified by a trained
/// `bow_classifier`, giving a (frame, label, score) decision or "no gesture".
/// docs/capture.md describes the method and its measured accuracy and latency.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/scene_flow_solver.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/path.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/pipeline/feature_spec.hpp"
#include "kintraj/pipeline/model_file.hpp"
#include "kintraj/pipeline/track_video.hpp"
#include "kintraj/pipeline/video_tracker.hpp"

namespace kintraj::pipeline {

/// How trajectories become descriptors: the `descriptor` section of a model file, with the
/// keys `kintraj_gesture train` writes (so its one-channel models serve online too).
struct descriptor_settings {
  kinematics::kinematic_params kin{};  ///< kin.fps is also the frame rate of the stream
  int window = 0;                      ///< descriptor window L (0: each part whole)
  int stride = 5;                      ///< its stride, frames
  std::string channels = "all";        ///< only "all": dense tracks carry no joint identity
  /// Per-window features side by side: "kin" (the paper's 8 scalars) and optionally
  /// "tshape" (displacement_shape<5> in camera coordinates), as `kintraj_gesture`'s
  /// `--features`; the body-frame features need skeleton joints and are refused.
  std::string features = "kin";
  double depth_sigma_frames = 0;       ///< kinematics::smooth_depth before the features (0: off)

  /// The same settings as a `feature_spec` (feature_spec.hpp): one pyramid level, no
  /// motion normalisation.
  feature_spec spec() const {
    feature_spec s;
    s.kin = kin;
    s.window = window;
    s.stride = stride;
    s.channels = channels;
    s.features = features;
    s.depth_sigma_frames = depth_sigma_frames;
    return s;
  }

  /// The settings of `s`, refusing (a `file_error` naming `file`) the body-frame features, a
  /// temporal pyramid and motion normalisation: the descriptors would silently differ from
  /// the training ones.
  static descriptor_settings from_spec(const feature_spec& s, const std::filesystem::path& file) {
    for (const track_feature f : s.parsed_features())
      if (in_body_frame(f))
        throw file_error(file, "features '" + s.features + "': '" + to_string(f) +
                                   "' needs skeleton joints; online recognition describes dense tracks with kin and tshape only");
    if (s.normalise)
      throw file_error(file, "trained with --normalise on: online recognition has no whole video to take the scale and "
                             "tempo from; train the model with --normalise off");
    if (s.pyramid != 1)
      throw file_error(file, "trained with --pyramid " + std::to_string(s.pyramid) +
                                 ": online recognition describes a sliding window without a temporal pyramid; train with --pyramid 1");
    descriptor_settings d;
    d.kin = s.kin;
    d.window = s.window;
    d.stride = s.stride;
    d.channels = s.channels;
    d.features = s.features;
    d.depth_sigma_frames = s.depth_sigma_frames;
    return d;
  }
};

/// A classifier and the settings of its descriptors, as one model file holds them.
struct online_model {
  learn::bow_classifier classifier;
  descriptor_settings descriptors;
  /// The `tracking` section (tracking_section.hpp): the tracker settings the training videos
  /// were tracked with, for a recogniser to track as they were (`online_params::tracking`);
  /// nullopt when the file has none.
  std::optional<video_tracking_params> tracking;
};

/// Saves `m` (atomically) as a gesture model file (model_file.hpp), with the `tracking`
/// section when `m.tracking` is set.
inline void save_online_model(const std::filesystem::path& path, const online_model& m) {
  save_gesture_model(path, m.classifier, m.descriptors.spec(), m.tracking);
}

/// Loads a model file written by `save_online_model` or `kintraj_gesture train` (with its
/// `tracking` section when it has one).
inline online_model load_online_model(const std::filesystem::path& path) {
  gesture_model g = load_gesture_model(path);
  online_model m{std::move(g.classifier), descriptor_settings::from_spec(g.descriptors, path), std::move(g.tracking)};
  if (m.classifier.channel_count() != 1 || m.descriptors.channels != "all")
    throw file_error(path, "online recognition needs a one-channel model (--channels all): dense tracks have no joint ids");
  return m;
}

/// The parameters of online recognition (a plain aggregate).
struct online_params {
  double window_s = 2.0;   ///< sliding window, seconds (frames: round(window_s * fps))
  int every_frames = 10;   ///< a decision after every N-th frame
  /// A track part counts when it has at least this many points inside the window...
  int min_part_points = 8;
  /// ...and moves there: lateral RMS spread (`lateral_spread_m`) >= this, metres.
  double min_spread_m = 0.02;
  int min_parts = 15;  ///< fewer counting parts in the window: "no gesture" (too little motion)
  /// Best SVM score below this: "no gesture" (rejected).  -inf: never reject.
  double min_score = -std::numeric_limits<double>::infinity();
  /// Flow and tracker: the library's one tracker default (video_tracker.hpp), as
  /// `track_video` uses to cut the training windows (`training_windows`).
  video_tracking_params tracking{};
  /// Throws `invalid_argument` on a non-positive window or N, or min_part_points < 4.
  void validate() const {
    if (!(window_s > 0 && std::isfinite(window_s))) throw invalid_argument("online_params: window_s must be > 0");
    if (every_frames < 1) throw invalid_argument("online_params: every_frames must be >= 1");
    if (min_part_points < 4) throw invalid_argument("online_params: min_part_points must be >= 4");
    if (min_parts < 1) throw invalid_argument("online_params: min_parts must be >= 1");
    if (!(min_spread_m >= 0)) throw invalid_argument("online_params: min_spread_m must be >= 0");
  }
  /// Window length in frames at `fps`, at least 2.
  int window_frames(double fps) const { return std::max(2, static_cast<int>(std::lround(window_s * fps))); }
};

/// Why a decision is what it is.
enum class decision_kind { gesture, too_little_motion, rejected };

inline const char* to_string(decision_kind k) noexcept {
  switch (k) {
    case decision_kind::gesture: return "gesture";
    case decision_kind::too_little_motion: return "too_little_motion";
    case decision_kind::rejected: return "rejected";
  }
  return "?";
}

/// One decision: the window [first_frame, frame] of the stream was classified.
struct online_decision {
  int frame = 0;        ///< last frame of the window (0-based index in the stream)
  int first_frame = 0;  ///< first frame of the window
  double time_s = std::numeric_limits<double>::quiet_NaN();  ///< timestamp of `frame` (NaN if unknown)
  int label = -1;       ///< class index, -1 = no gesture
  double score = std::numeric_limits<double>::quiet_NaN();  ///< SVM decision value of the best class
  std::size_t parts = 0;  ///< counting track parts in the window
  decision_kind kind = decision_kind::too_little_motion;
  /// The label's name in `classes`, or "none".
  std::string name(const std::vector<std::string>& classes) const {
    return label >= 0 && label < static_cast<int>(classes.size()) ? classes[static_cast<std::size_t>(label)] : std::string("none");
  }
};

/// RMS lateral spread of points, metres: the spread of their viewing rays (X/Z, Y/Z),
///   s = mean(Z) sqrt(1/n sum |r_i - mean r|^2),  r_i = (X_i / Z_i, Y_i / Z_i),
/// i.e. the image-plane motion at the points' depth.  Unlike the 3-D spread it ignores
/// motion along the rays, so the sensor's axial noise (sigma_z ~ 1.6 cm at 3 m on a
/// Kinect v1, Nguyen et al. 2012) does not make still points look as if they moved.
inline double lateral_spread_m(std::span<const Eigen::Vector3d> points) {
  if (points.empty()) return 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double z = 0;
  for (const auto& p : points) {
    mean += p.head<2>() / p.z();
    z += p.z();
  }
  const double n = static_cast<double>(points.size());
  mean /= n;
  double ss = 0;
  for (const auto& p : points) ss += (p.head<2>() / p.z() - mean).squaredNorm();
  return z / n * std::sqrt(ss / n);
}

/// The parts of `tracks` inside frames [first, last]: track k covers frames
/// start_frame .. start_frame + size - 1; its clip to the window is kept when it has at
/// least `min_points` points and a lateral spread (`lateral_spread_m`) >= `min_spread_m`
/// (a part that does not move inside the window says nothing about the gesture there).
/// Tracks that straddle an edge of the window count with their inside part only.
inline std::vector<trajectory> window_parts(const std::vector<trajectory>& tracks, int first, int last, int min_points,
                                            double min_spread_m) {
  std::vector<trajectory> out;
  for (const auto& t : tracks) {
    const int n = static_cast<int>(t.points.size());
    const int a = std::max(first, t.start_frame), b = std::min(last, t.start_frame + n - 1);
    if (b - a + 1 < min_points) continue;
    const auto i0 = static_cast<std::ptrdiff_t>(a - t.start_frame), i1 = static_cast<std::ptrdiff_t>(b - t.start_frame + 1);
    const std::span<const Eigen::Vector3d> inside(t.points.data() + i0, static_cast<std::size_t>(i1 - i0));
    if (!(lateral_spread_m(inside) >= min_spread_m)) continue;
    trajectory w;
    w.id = t.id;
    w.start_frame = a;
    w.points.assign(inside.begin(), inside.end());
    if (static_cast<int>(t.pixels.size()) == n) w.pixels.assign(t.pixels.begin() + i0, t.pixels.begin() + i1);
    out.push_back(std::move(w));
  }
  return out;
}

/// One-channel features of track parts (per part or per descriptor window of it): the
/// features of `d.features` side by side, after `d.depth_sigma_frames` of depth smoothing
/// (`feature_rows` of `d.spec()` over all the parts, whatever `d.channels`).  Throws
/// `invalid_argument` on an unknown feature or a body-frame one (dense tracks have no joints).
inline learn::video_features describe_parts(const std::vector<trajectory>& input, const descriptor_settings& d) {
  const feature_spec s = d.spec();
  for (const track_feature f : s.parsed_features())
    if (in_body_frame(f))
      throw invalid_argument(std::string("describe_parts: '") + to_string(f) + "' needs skeleton joints (expected kin, tshape)");
  learn::video_features v;
  v.channels.push_back(std::move(feature_rows(s, kinematics::smooth_depth(input, s.depth_sigma_frames), {}).front()));
  return v;
}

/// Training samples for online recognition cut from one labelled video of `frames` frames
/// whose trajectories are `tracks`: the windows the recogniser would see, ending at frames
/// N-1, 2N-1, ... (N = p.every_frames) and at the last frame, keeping those with at least
/// p.min_parts counting parts (the others would be "no gesture" online).
inline std::vector<learn::video_features> training_windows(const std::vector<trajectory>& tracks, int frames, const online_params& p,
                                                    const descriptor_settings& d) {
  p.validate();
  const int w = p.window_frames(d.kin.fps);
  std::vector<learn::video_features> out;
  for (int end = p.every_frames - 1; end < frames + p.every_frames - 1; end += p.every_frames) {
    const int last = std::min(end, frames - 1);
    const auto parts = window_parts(tracks, last - w + 1, last, p.min_part_points, p.min_spread_m);
    if (static_cast<int>(parts.size()) >= p.min_parts) out.push_back(describe_parts(parts, d));
    if (last == frames - 1) break;
  }
  return out;
}

/// Recognises gestures in a stream, one frame at a time.
///
/// For each pushed frame t: a `video_tracker` with `p.tracking` (the scene flow from t-1 to t,
/// `Energy` with the solver of the preset, advances the dense tracker, exactly as `track_video`
/// does on a recorded video); finished tracks are kept while they reach into the
/// window.  After every N-th frame (frame index t with (t + 1) % N == 0) the window is frames
/// [t - W + 1, t] (W = round(window_s * fps), fps = the model's kin.fps); its parts are the
/// clips of the finished *and the live* tracks (`window_parts`): a track counts as soon as it
/// has min_part_points points in the window, so the decision does not wait for tracks to end.
/// Fewer than min_parts parts: "no gesture" (too_little_motion); else the classifier's label
/// with its SVM score, "no gesture" (rejected) when the score is below min_score.
/// Frames must keep one size (else `invalid_argument`).  Not thread-safe.
template <class Energy = flow::default_energy>
class online_recognizer {
 public:
  online_recognizer(online_model model, online_params p = {})
      : online_recognizer(std::move(model), p, flow::make_default_energy(p.tracking.flow_preset)) {}
  online_recognizer(online_model model, online_params p, Energy energy)
      : model_(std::move(model)), params_(p), tracker_(p.tracking, std::move(energy)) {
    params_.validate();
    if (model_.classifier.channel_count() != 1)
      throw invalid_argument("online_recognizer: the model must have one channel, it has " +
                             std::to_string(model_.classifier.channel_count()));
    window_ = params_.window_frames(model_.descriptors.kin.fps);
  }

  /// Pushes the next frame; returns a decision after every N-th frame.
  std::optional<online_decision> push(rgbd_frame frame) {
    auto sink = [&](trajectory&& t) { finished_.push_back(std::move(t)); };
    const double stamp = frame.timestamp_s;
    tracker_.push(std::move(frame), sink);
    const int t = frames_++;
    while (!finished_.empty() && finished_.front().start_frame + static_cast<int>(finished_.front().size()) - 1 < t - window_ + 1)
      finished_.pop_front();
    if ((t + 1) % params_.every_frames != 0) return std::nullopt;
    return decide(t, stamp);
  }

  /// The track parts of the current window (for drawing).
  std::vector<trajectory> window_tracks() const { return parts(frames_ - 1); }
  /// Live tracks of the tracker (oldest first), in the pixels of its working size
  /// (video_tracker::working_size; `window_tracks` gives the input's).
  const std::vector<trajectory>& live() const noexcept { return tracker_.live(); }
  int frames() const noexcept { return frames_; }
  int window_frames() const noexcept { return window_; }
  const online_model& model() const noexcept { return model_; }
  const online_params& params() const noexcept { return params_; }
  const std::vector<std::string>& class_names() const noexcept { return model_.classifier.class_names(); }

 private:
  std::vector<trajectory> parts(int t) const {
    std::vector<trajectory> all(finished_.begin(), finished_.end());
    for (const trajectory& l : tracker_.live()) all.push_back(tracker_.in_input_pixels(l));  // the input's pixels, as finished ones
    return window_parts(all, t - window_ + 1, t, params_.min_part_points, params_.min_spread_m);
  }

  online_decision decide(int t, double stamp) const {
    online_decision d;
    d.frame = t;
    d.first_frame = std::max(0, t - window_ + 1);
    d.time_s = stamp;
    const auto p = parts(t);
    d.parts = p.size();
    if (static_cast<int>(p.size()) < params_.min_parts) return d;
    const learn::prediction r = model_.classifier.predict(describe_parts(p, model_.descriptors));
    d.score = r.scores(r.label);
    if (d.score < params_.min_score) {
      d.kind = decision_kind::rejected;
      return d;
    }
    d.label = r.label;
    d.kind = decision_kind::gesture;
    return d;
  }

  online_model model_;
  online_params params_;
  video_tracker<Energy> tracker_;
  std::deque<trajectory> finished_;
  int frames_ = 0;
  int window_ = 2;
};

/// Runs `r` over `source` (at most `max_frames` frames; unbounded sources stop there),
/// calling `on_decision(const online_decision&)` for each decision; returns the frames pushed.
template <kintraj::FrameSource Source, class Energy, class OnDecision>
std::size_t recognise(Source& source, online_recognizer<Energy>& r, OnDecision&& on_decision,
                      std::size_t max_frames = std::numeric_limits<std::size_t>::max()) {
  std::size_t n = 0;
  while (n < max_frames) {
    std::optional<rgbd_frame> f = source.next();
    if (!f) break;
    ++n;
    if (const auto d = r.push(std::move(*f))) on_decision(*d);
  }
  return n;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_ONLINE_RECOGNIZER_HPP
