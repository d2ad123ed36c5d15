#ifndef KINTRAJ_PIPELINE_FEATURE_SPEC_HPP
#define KINTRAJ_PIPELINE_FEATURE_SPEC_HPP

/// \file
/// The feature spec: which per-window features of a track (`track_feature`) are put side by
/// side in a descriptor row, how tracks are grouped into channels by id (`channel_map`), and
/// everything else that decides a video's descriptors (`feature_spec`, with its cache key).
/// `describe_tracks` turns a video's trajectories into its `learn::video_features`;
/// `feature_rows` does it for one group of tracks.  `kintraj_gesture` (eval, train, predict,
/// extract, demo) and the online recogniser (`describe_parts`) both describe through here.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/kinematics/body_frame.hpp"
#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/mirror.hpp"
#include "kintraj/kinematics/motion_normalisation.hpp"
#include "kintraj/kinematics/path.hpp"
#include "kintraj/learn/bow_classifier.hpp"

namespace kintraj::pipeline {

/// One per-window feature of a track.  Camera coordinates: `kin` (the paper's 8 scalars,
/// `kinematics::paper_descriptor`, metres) and `tshape` (Wang et al.'s trajectory shape,
/// `kinematics::displacement_shape<5>`).  Body frame (`kinematics::estimate_body_frame`, so
/// they need skeleton joints): `bkin` (the 8 scalars), `pos` (`centroid`), `disp`
/// (`displacement`), `shape` (`displacement_shape<5>`).
enum class track_feature { kin, tshape, bkin, pos, disp, shape };

/// Every `track_feature`, in declaration order.
inline constexpr track_feature all_track_features[] = {track_feature::kin,  track_feature::tshape, track_feature::bkin,
                                                       track_feature::pos,  track_feature::disp,   track_feature::shape};

/// The name of `f` ("kin", "tshape", ...), as `--features` and model files spell it.
inline const char* to_string(track_feature f) noexcept {
  switch (f) {
    case track_feature::kin: return "kin";
    case track_feature::tshape: return "tshape";
    case track_feature::bkin: return "bkin";
    case track_feature::pos: return "pos";
    case track_feature::disp: return "disp";
    case track_feature::shape: return "shape";
  }
  return "?";
}

/// The feature named `name`, or nullopt.
inline std::optional<track_feature> track_feature_from_string(std::string_view name) noexcept {
  for (const track_feature f : all_track_features)
    if (name == to_string(f)) return f;
  return std::nullopt;
}

/// True for the features computed in the body frame (bkin, pos, disp, shape).
constexpr bool in_body_frame(track_feature f) noexcept { return f != track_feature::kin && f != track_feature::tshape; }

/// The fewest points a window needs for `f` (its functor's `min_points`).
constexpr int min_points(track_feature f) noexcept {
  switch (f) {
    case track_feature::kin:
    case track_feature::bkin: return kinematics::paper_descriptor::min_points;
    case track_feature::tshape:
    case track_feature::shape: return kinematics::displacement_shape<5>::min_points;
    case track_feature::pos: return kinematics::centroid::min_points;
    case track_feature::disp: return kinematics::displacement::min_points;
  }
  return 1;
}

/// The features of a comma-separated list ("kin,tshape"), in order; empty names are skipped.
/// Throws `invalid_argument` naming an unknown feature, or when the list has none.
inline std::vector<track_feature> parse_features(const std::string& list) {
  std::vector<track_feature> out;
  for (std::size_t at = 0; at <= list.size();) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string name = list.substr(at, comma - at);
    at = comma + 1;
    if (name.empty()) continue;
    const auto f = track_feature_from_string(name);
    if (!f) throw invalid_argument("unknown feature '" + name + "' (expected kin, tshape, bkin, pos, disp, shape)");
    out.push_back(*f);
  }
  if (out.empty()) throw invalid_argument("no features in '" + list + "'");
  return out;
}

/// Track id -> channel: "all" (one channel, every track) or groups of id ranges separated by
/// '/', each a comma-separated list of ids and ranges "a-b" (inclusive): "0-3/4-7/8,10".
/// A track whose id is in no group belongs to no channel.
struct channel_map {
  std::vector<std::vector<std::pair<long long, long long>>> groups;  ///< empty: "all"

  /// Parses `spec`; throws `invalid_argument` ("channels: ...") on a bad id or no group.
  explicit channel_map(const std::string& spec) {
    if (spec == "all") return;
    for (const auto& g : split(spec, '/')) {
      groups.emplace_back();
      for (const auto& r : split(g, ',')) {
        const auto d = r.find('-', 1);
        const long long a = id(r.substr(0, d));
        const long long b = d == std::string::npos ? a : id(r.substr(d + 1));
        groups.back().emplace_back(a, b);
      }
    }
    if (groups.empty()) throw invalid_argument("channels: no groups in '" + spec + "'");
  }
  /// The number of channels (1 for "all").
  std::size_t count() const noexcept { return groups.empty() ? 1 : groups.size(); }
  /// The channel of track `id` (the first group holding it), or -1 for none.
  int of(long long id) const noexcept {
    if (groups.empty()) return 0;
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (const auto& [a, b] : groups[g])
        if (id >= a && id <= b) return static_cast<int>(g);
    return -1;
  }

 private:
  static std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    for (std::size_t at = 0; at < s.size();) {
      const std::size_t end = std::min(s.find(sep, at), s.size());
      if (end > at) out.push_back(s.substr(at, end - at));
      at = end + 1;
    }
    return out;
  }
  /// An integer id in [-2^53, 2^53] (checked as a double before any cast, so that a huge
  /// value cannot overflow); the text as std::stod reads it, all of it.
  static long long id(const std::string& v) {
    constexpr double lim = 9007199254740992.0;  // 2^53
    double x = std::nan("");
    try {
      std::size_t used = 0;
      x = std::stod(v, &used);
      if (used != v.size()) x = std::nan("");
    } catch (...) {
    }
    if (!std::isfinite(x)) throw invalid_argument("channels: '" + v + "' is not a finite number");
    if (x != std::floor(x) || x < -lim || x > lim)
      throw invalid_argument("channels: '" + v + "' is not an integer in [-9007199254740992, 9007199254740992]");
    return static_cast<long long>(x);
  }
};

/// Everything that decides a video's descriptors besides its trajectories (a plain aggregate;
/// the defaults are the paper's descriptor on whole tracks, one channel).
struct feature_spec {
  kinematics::kinematic_params kin{};  ///< the kinematics of kin and bkin (kin.fps: the data's frame rate)
  int window = 0;                      ///< descriptor windows of L frames (0: each track whole)
  int stride = 5;                      ///< the windows' stride, frames
  int pyramid = 1;                     ///< temporal pyramid levels (channels per group: 2^pyramid - 1)
  std::string channels = "all";        ///< `channel_map` spec
  std::string features = "kin";        ///< `parse_features` list, side by side in this order
  double depth_sigma_frames = 0;       ///< kinematics::smooth_depth before all features (0: off)
  /// kin only: each group's tracks rescaled to a nominal size and tempo first
  /// (kinematics/motion_normalisation.hpp).
  bool normalise = false;

  /// The features of `features` (`parse_features`).
  std::vector<track_feature> parsed_features() const { return parse_features(features); }

  /// The common minimum window length of the features, so that their rows describe the same
  /// windows: max(4, min_points(f) for every feature f).
  int min_points() const {
    int n = 4;
    for (const track_feature f : parsed_features()) n = std::max(n, pipeline::min_points(f));
    return n;
  }

  /// The chi2 kernel weight of each channel of `describe_tracks` (`learn::classifier_params::
  /// channel_weights`): 1 / (2^pyramid - 1) for every cell, so that each joint group's cells
  /// weigh as much as one channel; all 1 without a pyramid.  Unweighted, a 2-level pyramid's
  /// 12 channels on MSRC-12 gave kernel values near e^-12 and chance accuracy.
  std::vector<double> channel_weights() const {
    const int cells = (1 << pyramid) - 1;
    return std::vector<double>(channel_map(channels).count() * static_cast<std::size_t>(cells), 1.0 / cells);
  }

  /// The sign pattern of each channel of `describe_tracks` under a mirror (tracks ->
  /// `kinematics::mirror_x(tracks)`): describe_tracks(mirror_x(t), s).channels[c] equals
  /// describe_tracks(t, s).channels[c] with column j times parity[c](j) (the law of
  /// tests/pipeline/feature_spec.cpp), for `learn::classifier_params::mirror`.  Defined for
  /// camera-frame features (kin: the torsion mean negated; tshape: every x) on one channel,
  /// every pyramid cell alike (depth smoothing and `normalise` commute with the mirror);
  /// nullopt for body-frame features and for several channels (joint groups), whose mirror
  /// swaps the left and right joints instead.  Throws `invalid_argument` on a bad feature list.
  std::optional<std::vector<Eigen::VectorXd>> mirror_parity() const {
    if (channel_map(channels).count() != 1) return std::nullopt;
    std::vector<Eigen::VectorXd> parts;
    for (const track_feature f : parsed_features()) switch (f) {
        case track_feature::kin: parts.push_back(kinematics::mirror_parity<kinematics::paper_descriptor>()); break;
        case track_feature::tshape: parts.push_back(kinematics::mirror_parity<kinematics::displacement_shape<5>>()); break;
        default: return std::nullopt;  // body frame
      }
    Eigen::Index n = 0;
    for (const auto& p : parts) n += p.size();
    Eigen::VectorXd row(n);
    n = 0;
    for (const auto& p : parts) row.segment(n, p.size()) = p, n += p.size();
    return std::vector<Eigen::VectorXd>(static_cast<std::size_t>((1 << pyramid) - 1), row);
  }

  /// The descriptor cache key (besides the input's): it changes with every field above, and
  /// its text is the one `kintraj_gesture` has always written, so that existing caches and
  /// extraction folders stay valid.  The first part is cut to 255 characters as it always
  /// was (only a channel spec of over 150 characters reaches that).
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

/// The per-window feature rows of one group of tracks: one matrix per temporal-pyramid cell
/// (2^s.pyramid - 1, `kinematics::pyramid_descriptor_matrices`), each row the features of
/// `s.features` side by side for one window of at least `s.min_points()` points.  `camera`:
/// the tracks in camera coordinates; `body`: the same tracks in the body frame, in the same
/// order (needed only by body-frame features; else may be empty).  No depth smoothing here.
/// Throws `invalid_argument` on a bad feature list, or when `body` does not match `camera`
/// though a body-frame feature needs it.
inline std::vector<Eigen::MatrixXd> feature_rows(const feature_spec& s, const std::vector<trajectory>& camera,
                                                 const std::vector<trajectory>& body) {
  const std::vector<track_feature> names = s.parsed_features();
  const int min_points = s.min_points();
  for (const track_feature f : names)
    if (in_body_frame(f) && body.size() != camera.size())
      throw invalid_argument(std::string("feature_rows: '") + to_string(f) + "' needs the tracks in the body frame (" +
                             std::to_string(body.size()) + " body tracks for " + std::to_string(camera.size()) + ")");
  std::vector<std::vector<Eigen::MatrixXd>> parts;
  auto add = [&](const auto& f, const std::vector<trajectory>& ts) {
    parts.push_back(kinematics::pyramid_descriptor_matrices(f, ts, s.window, s.stride, s.pyramid, min_points));
  };
  for (const track_feature f : names) switch (f) {
      case track_feature::kin:
        if (s.normalise) {
          const auto m = kinematics::estimate_motion_normaliser(camera, s.kin.fps, s.kin.smoothing_sigma_frames);
          kinematics::kinematic_params k = s.kin;
          k.fps = m.fps_for(s.kin.fps);
          add(kinematics::make_paper_descriptor(k), m.apply(camera));
        } else {
          add(kinematics::make_paper_descriptor(s.kin), camera);
        }
        break;
      case track_feature::tshape: add(kinematics::displacement_shape<5>{}, camera); break;
      case track_feature::bkin: add(kinematics::make_paper_descriptor(s.kin), body); break;
      case track_feature::pos: add(kinematics::centroid{}, body); break;
      case track_feature::disp: add(kinematics::displacement{}, body); break;
      case track_feature::shape: add(kinematics::displacement_shape<5>{}, body); break;
    }
  const int cells = (1 << s.pyramid) - 1;
  std::vector<Eigen::MatrixXd> out;
  for (int c = 0; c < cells; ++c) {
    const auto cell = static_cast<std::size_t>(c);
    Eigen::Index cols = 0;
    for (const auto& p : parts) cols += p[cell].cols();
    Eigen::MatrixXd X(parts.front()[cell].rows(), cols);
    Eigen::Index at = 0;
    for (const auto& p : parts) {
      X.middleCols(at, p[cell].cols()) = p[cell];
      at += p[cell].cols();
    }
    out.push_back(std::move(X));
  }
  return out;
}

/// A video's descriptors: its tracks' depth smoothed (`s.depth_sigma_frames`), grouped by id
/// into the channels of `s.channels` (`channel_map`; tracks in no group are dropped), and per
/// group the `feature_rows`, group by group and within a group pyramid cell by cell.  The
/// body frame of body-frame features is estimated once from all the (smoothed) tracks.
/// Throws `invalid_argument` on a bad spec (or from `kinematics::estimate_body_frame`).
inline learn::video_features describe_tracks(const std::vector<trajectory>& input, const feature_spec& s) {
  const channel_map cm(s.channels);
  const std::vector<trajectory> tracks = kinematics::smooth_depth(input, s.depth_sigma_frames);
  bool needs_body = false;
  for (const track_feature f : s.parsed_features()) needs_body = needs_body || in_body_frame(f);
  const auto frame = needs_body ? kinematics::estimate_body_frame(tracks) : kinematics::body_frame{};
  std::vector<std::vector<trajectory>> by(cm.count()), by_body(cm.count());
  for (const auto& t : tracks)
    if (const int c = cm.of(t.id); c >= 0) {
      by[static_cast<std::size_t>(c)].push_back(t);
      if (needs_body) by_body[static_cast<std::size_t>(c)].push_back(frame.apply(t));
    }
  learn::video_features v;
  for (std::size_t g = 0; g < by.size(); ++g)
    for (auto& m : feature_rows(s, by[g], by_body[g])) v.channels.push_back(std::move(m));
  return v;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_FEATURE_SPEC_HPP
