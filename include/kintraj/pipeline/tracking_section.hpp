#ifndef KINTRAJ_PIPELINE_TRACKING_SECTION_HPP
#define KINTRAJ_PIPELINE_TRACKING_SECTION_HPP

/// \file
/// The `tracking` section of a model file (`kintraj_gesture train` on sequences writes it,
/// `predict --sequence` reads it): the tracker settings the model's descriptors were made
/// with, so a video is tracked at prediction time as it was at training time.
/// docs/formats.md, "Model file".

#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core/persistence.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/sensor_noise.hpp"
#include "kintraj/flow/motion_region.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/pipeline/video_tracker.hpp"
#include "kintraj/track/noise_aware_pruning.hpp"

namespace kintraj::pipeline {

/// Writes the `tracking` map at top level of `fs`: flow_preset, static_camera, stride_px,
/// length, min_spread_m, noise_aware, region_noise, seed_test, max_width, and with the seed test its
/// seed_z_score and seed_changed_frames (the settings a program exposes, and the seed test's
/// rule, whose default changed; the others are the library's defaults, see
/// `read_tracking_section`).
inline void write_tracking_section(cv::FileStorage& fs, const video_tracking_params& p) {
  fs << "tracking" << "{" << "flow_preset" << flow::to_string(p.flow_preset) << "static_camera" << int(p.static_camera.has_value())
     << "stride_px" << p.sampling.stride_px << "length" << p.pruning.length << "min_spread_m" << p.pruning.min_spread_m
     << "noise_aware" << int(p.noise_aware.has_value()) << "region_noise" << int(p.static_camera && p.static_camera->noise)
     << "seed_test" << int(p.seed_test.has_value()) << "max_width" << p.max_width;
  if (p.seed_test) fs << "seed_z_score" << p.seed_test->z_score << "seed_changed_frames" << p.seed_test->changed_frames;
  fs << "}";
}

/// The settings of the `tracking` map of `fs` over the library's defaults, or nullopt when the
/// file has none.  Models older than `noise_aware`, `region_noise` and `seed_test` used the
/// absolute static test, no noise-aware region and no seed-pixel test, and read so; models with
/// the seed test but without `seed_z_score` / `seed_changed_frames` used its first rule
/// (z_score 3.09, any one frame that differs) and read so; models without `max_width` tracked
/// frames at their own size and read as 0.  Throws `file_error` naming `file` on a bad
/// preset name or values the tracker refuses.
inline std::optional<video_tracking_params> read_tracking_section(const cv::FileStorage& fs, const std::filesystem::path& file) {
  const cv::FileNode t = fs["tracking"];
  if (t.empty()) return std::nullopt;
  video_tracking_params p;
  try {
    p.flow_preset = flow::preset_from_string(static_cast<std::string>(t["flow_preset"]));
    if (static_cast<int>(t["static_camera"]) != 0) {
      p.static_camera = flow::motion_region_params{};
      if (!t["region_noise"].empty() && static_cast<int>(t["region_noise"]) != 0) p.static_camera->noise = sensor_noise{};
    }
    p.sampling.stride_px = static_cast<int>(t["stride_px"]);
    p.pruning.length = static_cast<int>(t["length"]);
    p.pruning.min_spread_m = static_cast<double>(t["min_spread_m"]);
    p.max_width = t["max_width"].empty() ? 0 : static_cast<int>(t["max_width"]);
    if (t["noise_aware"].empty() || static_cast<int>(t["noise_aware"]) == 0) p.noise_aware.reset();
    if (t["seed_test"].empty() || static_cast<int>(t["seed_test"]) == 0) p.seed_test.reset();
    else {
      p.seed_test->z_score = t["seed_z_score"].empty() ? 3.09 : static_cast<double>(t["seed_z_score"]);
      p.seed_test->changed_frames = t["seed_changed_frames"].empty() ? 1 : static_cast<int>(t["seed_changed_frames"]);
    }
    p.validate();
  } catch (const invalid_argument& e) {
    throw file_error(file, std::string("bad 'tracking' section: ") + e.what());
  }
  return p;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_TRACKING_SECTION_HPP
