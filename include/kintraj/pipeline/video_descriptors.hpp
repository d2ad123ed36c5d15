#ifndef KINTRAJ_PIPELINE_VIDEO_DESCRIPTORS_HPP
#define KINTRAJ_PIPELINE_VIDEO_DESCRIPTORS_HPP

/// \file
/// One video's descriptors, as `kintraj_gesture` computes them for `eval`, `train` and
/// `extract`: the settings (`video_descriptor_params`, with the feature presets), the
/// channels (`channel_map`), the features side by side (`describe_video`), the text an
/// extraction folder's settings.txt holds (`extraction_settings`) and the whole unit of work
/// of `extract` for one video (`extract_video`).  Shared by the program and the Python module
/// (`kintraj.extract_video`), so both give the same numbers for the same settings.  The
/// descriptors' layout in a file is `features_to_array` (pipeline/extraction.hpp).

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/kinematics/body_frame.hpp"
#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/motion_normalisation.hpp"
#include "kintraj/kinematics/path.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/pipeline/extraction.hpp"
#include "kintraj/pipeline/rgbd_provider.hpp"
#include "kintraj/pipeline/video_source.hpp"
#include "kintraj/pipeline/video_tracker.hpp"

namespace kintraj::pipeline {

namespace detail_descriptors {
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, sep);)
    if (!x.empty()) out.push_back(x);
  return out;
}
inline long long channel_id(const std::string& v) {
  std::size_t used = 0;
  long long x = 0;
  try {
    x = std::stoll(v, &used);
  } catch (...) {
    used = 0;
  }
  if (used != v.size() || v.empty() || x < -(1LL << 53) || x > (1LL << 53))
    throw invalid_argument("--channels: '" + v + "' is not an integer in [" + std::to_string(-(1LL << 53)) + ", " +
                           std::to_string(1LL << 53) + "]");
  return x;
}
}  // namespace detail_descriptors

/// Track id -> channel: "all" (one channel) or groups of id ranges "0-3/4-7/8" (skeleton
/// joints).  Throws `invalid_argument` ("--channels: ...") on a malformed spec.
struct channel_map {
  std::vector<std::vector<std::pair<long long, long long>>> groups;  ///< empty: "all"

  explicit channel_map(const std::string& spec) {
    if (spec == "all") return;
    for (const auto& g : detail_descriptors::split(spec, '/')) {
      groups.emplace_back();
      for (const auto& r : detail_descriptors::split(g, ',')) {
        const auto d = r.find('-', 1);
        const long long a = detail_descriptors::channel_id(r.substr(0, d));
        const long long b = d == std::string::npos ? a : detail_descriptors::channel_id(r.substr(d + 1));
        groups.back().emplace_back(a, b);
      }
    }
    if (groups.empty()) throw invalid_argument("--channels: no groups in '" + spec + "'");
  }
  std::size_t count() const { return groups.empty() ? 1 : groups.size(); }
  /// The channel of track `id`, or -1 when no group holds it.
  int of(long long id) const {
    if (groups.empty()) return 0;
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (const auto& [a, b] : groups[g])
        if (id >= a && id <= b) return static_cast<int>(g);
    return -1;
  }
};

/// Everything that turns a video's trajectories into its descriptors (`kintraj_gesture`'s
/// learning options; docs/learning.md).  The defaults are the `dense` feature preset.
struct video_descriptor_params {
  kinematics::kinematic_params kin{};  ///< kin.fps: the frame rate the descriptors assume
  int window = 0;                      ///< descriptor window L, frames (0: whole tracks)
  int stride = 5;                      ///< its stride, frames
  int pyramid = 1;                     ///< temporal-pyramid levels (channels per group: 2^levels - 1)
  std::string channels = "all";        ///< `channel_map` spec
  /// Per-window features side by side: kin (the paper's 8 scalars), tshape
  /// (displacement_shape<5> in camera coordinates), and in the body frame bkin, pos, disp,
  /// shape (kinematics/body_frame.hpp).
  std::string features = "kin,tshape";
  double depth_sigma_frames = 3;       ///< kinematics::smooth_depth before all features (0: off)
  bool normalise = false;              ///< kin: per-video scale and tempo first (motion_normalisation.hpp)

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

  /// Checks the features' names and the numbers; throws `invalid_argument` naming the option.
  void validate() const {
    const auto names = detail_descriptors::split(features, ',');
    if (names.empty()) throw invalid_argument("--features: no features in '" + features + "'");
    for (const auto& n : names)
      if (n != "kin" && n != "tshape" && n != "bkin" && n != "pos" && n != "disp" && n != "shape")
        throw invalid_argument("--features: unknown feature '" + n + "' (expected kin, tshape, bkin, pos, disp, shape)");
    (void)channel_map(channels);
    if (!(kin.fps > 0)) throw invalid_argument("--fps must be > 0");
    if (!(kin.step_m > 0)) throw invalid_argument("--step must be > 0");
    if (!(kin.smoothing_sigma_frames >= 0)) throw invalid_argument("--sigma must be >= 0");
    if (!(depth_sigma_frames >= 0)) throw invalid_argument("--depth-sigma must be >= 0");
    if (window < 0 || stride < 1) throw invalid_argument("--window-frames: needs L >= 0 and STRIDE >= 1");
    if (pyramid < 1 || pyramid > 4) throw invalid_argument("--pyramid: expected 1 to 4 levels");
  }

  /// Everything the descriptors depend on besides the input, as one line (the descriptor
  /// cache key and part of an extraction folder's settings).
  std::string key() const {
    char b[256];
    std::snprintf(b, sizeof b, "paper8|fps=%.9g|sigma=%.9g|step=%.9g|vmin=%.9g|hmin=%.9g|log=%d|win=%d:%d|ch=%s", kin.fps,
                  kin.smoothing_sigma_frames, kin.step_m, kin.min_speed_mps, kin.min_height_m, int(kin.compress_tails), window,
                  stride, channels.c_str());
    std::string k = b;
    if (features != "kin" || pyramid != 1) k += "|feat=" + features + "|pyr=" + std::to_string(pyramid);
    if (normalise) k += "|norm=extent,speed";
    if (depth_sigma_frames > 0) {
      std::snprintf(b, sizeof b, "|zsigma=%.9g", depth_sigma_frames);
      k += b;
    }
    return k;
  }
};

/// The per-window feature matrices of one group of tracks (one per pyramid cell), the parts
/// of `p.features` side by side; `body` are the same tracks in the body frame (used by the
/// body-frame features only).
inline std::vector<Eigen::MatrixXd> group_matrices(const std::vector<trajectory>& raw, const std::vector<trajectory>& body,
                                                   const video_descriptor_params& p) {
  const int cells = (1 << p.pyramid) - 1;
  const auto names = detail_descriptors::split(p.features, ',');
  std::vector<std::vector<Eigen::MatrixXd>> parts;
  // One minimum length for all parts, so that their rows describe the same windows.
  int min_points = 4;
  for (const auto& name : names)
    min_points = std::max(min_points, name == "kin" || name == "bkin" ? int(kinematics::paper_descriptor::min_points)
                                      : name == "shape" || name == "tshape" ? int(kinematics::displacement_shape<5>::min_points)
                                                                            : 1);
  auto add = [&](const auto& f, const std::vector<trajectory>& ts) {
    parts.push_back(kinematics::pyramid_descriptor_matrices(f, ts, p.window, p.stride, p.pyramid, min_points));
  };
  for (const auto& name : names) {
    if (name == "kin" && p.normalise) {
      const auto m = kinematics::estimate_motion_normaliser(raw, p.kin.fps, p.kin.smoothing_sigma_frames);
      kinematics::kinematic_params k = p.kin;
      k.fps = m.fps_for(p.kin.fps);
      add(kinematics::make_paper_descriptor(k), m.apply(raw));
    } else if (name == "kin") add(kinematics::make_paper_descriptor(p.kin), raw);
    else if (name == "tshape") add(kinematics::displacement_shape<5>{}, raw);
    else if (name == "bkin") add(kinematics::make_paper_descriptor(p.kin), body);
    else if (name == "pos") add(kinematics::centroid{}, body);
    else if (name == "disp") add(kinematics::displacement{}, body);
    else if (name == "shape") add(kinematics::displacement_shape<5>{}, body);
    else throw invalid_argument("--features: unknown feature '" + name + "' (expected kin, tshape, bkin, pos, disp, shape)");
  }
  if (parts.empty()) throw invalid_argument("--features: no features in '" + p.features + "'");
  std::vector<Eigen::MatrixXd> out;
  for (int c = 0; c < cells; ++c) {
    const auto cell = static_cast<std::size_t>(c);
    Eigen::Index cols = 0;
    for (const auto& x : parts) cols += x[cell].cols();
    Eigen::MatrixXd X(parts.front()[cell].rows(), cols);
    Eigen::Index at = 0;
    for (const auto& x : parts) {
      X.middleCols(at, x[cell].cols()) = x[cell];
      at += x[cell].cols();
    }
    out.push_back(std::move(X));
  }
  return out;
}

/// A video's descriptors: one channel per joint group (`p.channels`) and temporal-pyramid
/// cell (`p.pyramid`), in that order; with `p.depth_sigma_frames` > 0 every track's depth is
/// smoothed first (kinematics::smooth_depth).
inline learn::video_features describe_video(const std::vector<trajectory>& input, const video_descriptor_params& p) {
  const channel_map cm(p.channels);
  const std::vector<trajectory> tracks = kinematics::smooth_depth(input, p.depth_sigma_frames);
  bool needs_body = false;
  for (const auto& f : detail_descriptors::split(p.features, ',')) needs_body = needs_body || (f != "kin" && f != "tshape");
  const auto frame = needs_body ? kinematics::estimate_body_frame(tracks) : kinematics::body_frame{};
  std::vector<std::vector<trajectory>> by(cm.count()), by_body(cm.count());
  for (const auto& t : tracks)
    if (const int c = cm.of(t.id); c >= 0) {
      by[static_cast<std::size_t>(c)].push_back(t);
      if (needs_body) by_body[static_cast<std::size_t>(c)].push_back(frame.apply(t));
    }
  learn::video_features v;
  for (std::size_t g = 0; g < by.size(); ++g)
    for (auto& m : group_matrices(by[g], by_body[g], p)) v.channels.push_back(std::move(m));
  return v;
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
