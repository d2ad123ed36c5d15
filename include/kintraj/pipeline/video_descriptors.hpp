#ifndef KINTRAJ_PIPELINE_VIDEO_DESCRIPTORS_HPP
#define KINTRAJ_PIPELINE_VIDEO_DESCRIPTORS_HPP

/// \file
/// One video's descriptors, as `kintraj_gesture` computes them for `eval`, `train` and
/// `extract`: the settings (`video_descriptor_params`: a pipeline::feature_spec with the
/// feature presets), the descriptors (`describe_video` = feature_spec.hpp's describe_tracks), the text an
/// extraction folder's settings.txt holds (`extraction_settings`) and the whole unit of work
/// of `extract` for one video (`extract_video`).  Shared by the program and the Python module
/// (`kintraj.extract_video`), so both give the same numbers for the same settings.  The
/// descriptors' layout in a file is `features_to_array` (pipeline/extraction.hpp).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/bow/encoding.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/pipeline/extraction.hpp"
#include "kintraj/pipeline/feature_spec.hpp"
#include "kintraj/pipeline/rgbd_provider.hpp"
#include "kintraj/pipeline/video_source.hpp"
#include "kintraj/pipeline/video_tracker.hpp"

namespace kintraj::pipeline {

/// Everything that turns a video's trajectories into its descriptors (`kintraj_gesture`'s
/// learning options; docs/learning.md).  The defaults are the `dense` feature preset.
struct video_descriptor_params : feature_spec {
  /// The `dense` feature preset: per window the paper's 8 scalars (kin) beside the trajectory
  /// shape in camera coordinates (tshape), after 3 frames of depth smoothing.
  video_descriptor_params() {
    features = "kin,tshape";
    depth_sigma_frames = 3;
  }

  /// The presets of `--feature-preset`: dense (the default), paper (the 8 scalars of the raw
  /// tracks), skeleton (30-frame windows, joint groups, body-frame features).  Throws
  /// `invalid_argument` on another name.
  static video_descriptor_params preset(std::string_view name) {
    video_descriptor_params p;
    if (name == "paper") {
      p.features = "kin";
      p.depth_sigma_frames = 0;
    } else if (name == "skeleton") {
      p.window = 30;
      p.stride = 5;
      p.channels = "0-3/4-7/8-11/12-19";
      p.features = "bkin,pos,disp,shape";
      p.depth_sigma_frames = 0;
    } else if (name != "dense") {
      throw invalid_argument("feature preset '" + std::string(name) + "': expected dense, paper or skeleton");
    }
    return p;
  }

  /// The codebook size k each preset's classifier uses by default (skeleton 100, else 250).
  static int default_codebook(std::string_view preset_name) { return preset_name == "skeleton" ? 100 : 250; }

  /// The word assignment each preset's classifier uses by default: soft (kernel codebook,
  /// bow::soft_histogram at `classifier_params::soft_sigma` = 1 standardised unit) for the dense
  /// preset, hard for paper and skeleton.  Soft votes keep the histograms of videos with few tracks
  /// (a far or small person) from being a handful of isolated words: at difficulty 2 the demo gains
  /// 78.4% -> 83.2% (docs/results.md, "Robust recognition"), and a leave-one-subject-out search
  /// inside every training fold preferred soft to hard in all five folds.  paper and skeleton keep
  /// the assignment they were measured with.
  static bow::assignment default_encoding(std::string_view preset_name) {
    return preset_name == "dense" ? bow::assignment::soft : bow::assignment::hard;
  }

  /// Checks the features' names and the numbers; throws `invalid_argument` naming the option.
  void validate() const {
    try {
      (void)parse_features(features);
    } catch (const invalid_argument& e) {
      throw invalid_argument(std::string("--features: ") + e.what());
    }
    try {
      (void)channel_map(channels);
    } catch (const invalid_argument& e) {
      throw invalid_argument(std::string("--") + e.what());  // "channels: ..."
    }
    if (!(kin.fps > 0)) throw invalid_argument("--fps must be > 0");
    if (!(kin.step_m > 0)) throw invalid_argument("--step must be > 0");
    if (!(kin.smoothing_sigma_frames >= 0)) throw invalid_argument("--sigma must be >= 0");
    if (!(depth_sigma_frames >= 0)) throw invalid_argument("--depth-sigma must be >= 0");
    if (window < 0 || stride < 1) throw invalid_argument("--window-frames: needs L >= 0 and STRIDE >= 1");
    if (pyramid < 1 || pyramid > 4) throw invalid_argument("--pyramid: expected 1 to 4 levels");
  }

  // key(): feature_spec's, the descriptor cache key and part of an extraction folder's settings.
};

/// A video's descriptors: one channel per joint group (`p.channels`) and temporal-pyramid
/// cell (`p.pyramid`), in that order; with `p.depth_sigma_frames` > 0 every track's depth is
/// smoothed first (kinematics::smooth_depth).
inline learn::video_features describe_video(const std::vector<trajectory>& input, const video_descriptor_params& p) {
  return describe_tracks(input, p);
}

/// The trajectory provider of one video: a tracks CSV file (io::read_trajectories) or an
/// RGB-D sequence folder (scene flow + the dense tracker with `tracking`, refusing a
/// recording at another rate than `fps`), as a manifest of that kind would use.
inline trajectory_provider video_provider(const std::filesystem::path& video, const video_tracking_params& tracking, double fps) {
  std::error_code ec;
  if (std::filesystem::is_directory(video, ec)) return rgbd_sequence_provider(tracking, {}, fps);
  if (std::filesystem::is_regular_file(video, ec)) return tracks_file_provider();
  throw file_error(video, "video not found (expected a tracks CSV file or an RGB-D sequence folder)");
}

/// The settings an extraction folder is made with (its settings.txt, items separated by
/// '|'): the trajectory provider, everything the descriptors depend on and, for sequences,
/// the tracker's settings.
inline std::string extraction_settings(const video_descriptor_params& p, const trajectory_provider& provider,
                                       const video_tracking_params& tracking) {
  std::string s = "kintraj_extraction=1|provider=" + provider.name + "|" + p.key();
  if (provider.name == "rgbd-sequence") s += "|" + tracking.key();
  return s;
}

/// One video's extraction, the unit of work of `pipeline::extract` as `kintraj_gesture
/// extract` runs it: its trajectories (`video_provider`), then `describe_video`, computed on
/// one thread with OpenMP regions serial (`for_each_video`), as `extract` computes each video,
/// so the numbers equal those of an extraction folder made with the same settings whatever
/// the caller's OpenMP setting.  `tracks`, when given, receives the number of trajectories.
/// Throws `file_error` naming the video (or the file in it) that cannot be read,
/// `invalid_argument` on bad settings.
inline learn::video_features extract_video(const std::filesystem::path& video, const video_descriptor_params& p,
                                           const video_tracking_params& tracking = {}, std::size_t* tracks = nullptr) {
  p.validate();
  tracking.validate();
  const auto provider = video_provider(video, tracking, p.kin.fps);
  learn::video_features v;
  for_each_video(1, 1, [&](std::size_t) {
    const auto t = provider.tracks(video);
    if (tracks) *tracks = t.size();
    v = describe_video(t, p);
  });
  return v;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_VIDEO_DESCRIPTORS_HPP
