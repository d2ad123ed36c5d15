#ifndef KINTRAJ_PIPELINE_MODEL_FILE_HPP
#define KINTRAJ_PIPELINE_MODEL_FILE_HPP

/// \file
/// The gesture model file: one format, read and written here only.  `kintraj_gesture train`
/// writes it, `kintraj_gesture predict` and the online recogniser (`load_online_model`) read
/// it, and a library user rebuilds a saved model's descriptors from it with
/// `describe_tracks(tracks, load_gesture_model(path).descriptors)`.  An OpenCV FileStorage
/// file (YAML, XML or JSON by extension; docs/formats.md, "Model file"):
///
///     kintraj_model: 1     the classifier's own format (learn::bow_classifier::save)
///     classifier: {...}    codebooks, standardisers, SVMs
///     model_format: 2      the version of the sections below (`model_format_version`)
///     descriptor: {...}    the feature_spec: fps, sigma_frames, step_m, min_speed_mps,
///                          min_height_m, compress_tails, window, stride, channels, features,
///                          pyramid, normalise, depth_sigma_frames
///     tracking: {...}      optional: the tracker of the training videos (tracking_section.hpp)
///
/// Version 1 is every file written before `model_format` existed (no such key): it reads as
/// version 2 with the defaults of the keys older writers left out: features `kin`, pyramid 1,
/// normalise off, depth_sigma_frames 0, channels `all`.  A file of a later version is refused
/// with a `file_error` naming it.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include <opencv2/core/persistence.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/pipeline/feature_spec.hpp"
#include "kintraj/pipeline/tracking_section.hpp"
#include "kintraj/pipeline/video_tracker.hpp"

namespace kintraj::pipeline {

/// The version of the model file's `descriptor` and `tracking` sections this build writes
/// (and the newest it reads).  1: files without a `model_format` key.
inline constexpr int model_format_version = 2;

/// A trained gesture model as one file holds it: the classifier, how trajectories became its
/// descriptors and, for models trained on RGB-D sequences, how those were tracked.
struct gesture_model {
  learn::bow_classifier classifier;
  feature_spec descriptors;                      ///< `describe_tracks(tracks, descriptors)` feeds `classifier`
  std::optional<video_tracking_params> tracking; ///< nullopt: the file has no `tracking` section
};

/// The version of the sections of `fs` (`model_format`; 1 when absent).  Throws `file_error`
/// naming `file` on a version this build cannot read.
inline int read_model_format(const cv::FileStorage& fs, const std::filesystem::path& file) {
  const cv::FileNode v = fs["model_format"];
  if (v.empty()) return 1;
  if (!v.isInt() || static_cast<int>(v) < 1)
    throw file_error(file, "bad 'model_format' (expected a positive integer)");
  const int version = static_cast<int>(v);
  if (version > model_format_version)
    throw file_error(file, "model format " + std::to_string(version) + " is newer than this build reads (up to " +
                               std::to_string(model_format_version) + "); use a newer kintraj or retrain the model");
  return version;
}

/// Writes `model_format` and the `descriptor` map of `s` at top level of `fs`.
inline void write_descriptor_section(cv::FileStorage& fs, const feature_spec& s) {
  fs << "model_format" << model_format_version;
  fs << "descriptor" << "{" << "fps" << s.kin.fps << "sigma_frames" << s.kin.smoothing_sigma_frames << "step_m" << s.kin.step_m
     << "min_speed_mps" << s.kin.min_speed_mps << "min_height_m" << s.kin.min_height_m << "compress_tails"
     << int(s.kin.compress_tails) << "window" << s.window << "stride" << s.stride << "channels" << s.channels << "features"
     << s.features << "pyramid" << s.pyramid << "normalise" << int(s.normalise) << "depth_sigma_frames" << s.depth_sigma_frames
     << "}";
}

/// The `descriptor` map of `fs` (of any version up to `model_format_version`).  Throws
/// `file_error` naming `file` when the section is missing, lacks a key its version always
/// has, or holds settings `describe_tracks` refuses.
inline feature_spec read_descriptor_section(const cv::FileStorage& fs, const std::filesystem::path& file) {
  const int version = read_model_format(fs, file);
  const cv::FileNode n = fs["descriptor"];
  if (n.empty() || !n.isMap())
    throw file_error(file, "no 'descriptor' section (train the model with kintraj_gesture train or pipeline::save_gesture_model)");
  const auto need = [&](const char* key) {
    const cv::FileNode k = n[key];
    if (k.empty()) throw file_error(file, std::string("'descriptor' section has no '") + key + "'");
    return k;
  };
  // Version 1 writers left these out (or some of them): the defaults they meant.
  const auto optional = [&](const char* key) {
    const cv::FileNode k = n[key];
    if (k.empty() && version >= 2) throw file_error(file, std::string("'descriptor' section has no '") + key + "'");
    return k;
  };
  feature_spec s;
  s.kin.fps = static_cast<double>(need("fps"));
  s.kin.smoothing_sigma_frames = static_cast<double>(need("sigma_frames"));
  s.kin.step_m = static_cast<double>(need("step_m"));
  s.kin.min_speed_mps = static_cast<double>(need("min_speed_mps"));
  s.kin.min_height_m = static_cast<double>(need("min_height_m"));
  s.kin.compress_tails = static_cast<int>(need("compress_tails")) != 0;
  s.window = static_cast<int>(need("window"));
  s.stride = static_cast<int>(need("stride"));
  if (const auto k = optional("channels"); !k.empty()) s.channels = static_cast<std::string>(k);
  if (const auto k = optional("features"); !k.empty()) s.features = static_cast<std::string>(k);
  if (const auto k = optional("pyramid"); !k.empty()) s.pyramid = static_cast<int>(k);
  if (const auto k = optional("normalise"); !k.empty()) s.normalise = static_cast<int>(k) != 0;
  if (const auto k = optional("depth_sigma_frames"); !k.empty()) s.depth_sigma_frames = static_cast<double>(k);
  const auto bad = [&](const std::string& why) { return file_error(file, "bad 'descriptor' section: " + why); };
  try {
    (void)parse_features(s.features);
    (void)channel_map(s.channels);
  } catch (const invalid_argument& e) {
    throw bad(e.what());
  }
  if (!(s.kin.fps > 0) || !(s.kin.step_m > 0)) throw bad("fps and step_m must be > 0");
  if (!(s.kin.smoothing_sigma_frames >= 0) || !(s.depth_sigma_frames >= 0)) throw bad("sigma_frames and depth_sigma_frames must be >= 0");
  if (s.window < 0 || s.stride < 1) throw bad("window must be >= 0 and stride >= 1");
  if (s.pyramid < 1 || s.pyramid > 4) throw bad("pyramid must be 1 to 4 levels");
  return s;
}

/// Writes the sections after the classifier's: `model_format`, `descriptor` and, when given,
/// `tracking` (the `extra` of `bow_classifier::save`).
inline void write_model_sections(cv::FileStorage& fs, const feature_spec& descriptors,
                                 const std::optional<video_tracking_params>& tracking) {
  write_descriptor_section(fs, descriptors);
  if (tracking) write_tracking_section(fs, *tracking);
}

/// Saves a model (atomically, `io::write_file_storage`; format by extension).
inline void save_gesture_model(const std::filesystem::path& path, const learn::bow_classifier& classifier,
                               const feature_spec& descriptors, const std::optional<video_tracking_params>& tracking = std::nullopt) {
  classifier.save(path, [&](cv::FileStorage& fs) { write_model_sections(fs, descriptors, tracking); });
}

/// Saves `m` (`save_gesture_model` of its parts).
inline void save_gesture_model(const std::filesystem::path& path, const gesture_model& m) {
  save_gesture_model(path, m.classifier, m.descriptors, m.tracking);
}

/// Loads a model file of any version up to `model_format_version`.  Throws `file_error`
/// naming `path` on a missing, unreadable, newer or malformed file.
inline gesture_model load_gesture_model(const std::filesystem::path& path) {
  gesture_model m;
  m.classifier = learn::bow_classifier::load(path, [&](const cv::FileStorage& fs) {
    m.descriptors = read_descriptor_section(fs, path);
    m.tracking = read_tracking_section(fs, path);
  });
  return m;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_MODEL_FILE_HPP
