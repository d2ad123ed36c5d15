#ifndef KINTRAJ_EXAMPLES_COMMON_TRACKING_OPTIONS_HPP
#define KINTRAJ_EXAMPLES_COMMON_TRACKING_OPTIONS_HPP

/// \file
/// The tracker options every program that tracks shares (kintraj_track, kintraj_gesture on
/// sequences, kintraj_online), mapped onto the library's one settings struct,
/// `pipeline::video_tracking_params` (pipeline/video_tracker.hpp), in one place: the same
/// names, meanings and defaults everywhere (README.md, "Options").

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <kintraj/core/error.hpp>
#include <kintraj/flow/motion_region.hpp>
#include <kintraj/pipeline/video_tracker.hpp>

#include "cli.hpp"

namespace kintraj::cli {

/// The option texts of `add_tracking_options`, applied by `apply_tracking_options`.
struct tracking_texts {
  std::string flow_preset, static_camera, static_test, region_noise;
};

/// Adds --flow-preset, --track-stride, --track-length, --min-spread, --static-test,
/// --static-camera and --region-noise to `app`; their defaults are the values `p` holds
/// (the library default, or a program's own, e.g. the demo's fixed camera).
inline void add_tracking_options(CLI::App& app, pipeline::video_tracking_params& p, tracking_texts& t) {
  t.flow_preset = flow::to_string(p.flow_preset);
  t.static_camera = p.static_camera ? "on" : "off";
  t.static_test = p.noise_aware ? "noise" : "spread";
  t.region_noise = p.static_camera && p.static_camera->noise ? "on" : "off";
  add_flow_preset(app, t.flow_preset);
  add_track_stride(app, p.sampling.stride_px);
  add_track_length(app, p.pruning.length);
  add_min_spread(app, p.pruning.min_spread_m);
  app.add_option("--static-test", t.static_test,
                 "noise: relative to the sensor noise at the track's depth (calibrated on frames 0 and 1); spread: --min-spread")
      ->check(one_of({"noise", "spread"}));
  app.add_option("--static-camera", t.static_camera, "Solve the flow only where the frames change (a fixed camera)")
      ->check(one_of({"on", "off"}));
  app.add_option("--region-noise", t.region_noise,
                 "Static-camera region threshold relative to the sensor noise (needs --static-camera on)")
      ->check(one_of({"on", "off"}));
}

/// Sets `p` from the texts (after parsing).  --region-noise on without the static camera is
/// a `usage_error`.
inline void apply_tracking_options(const tracking_texts& t, pipeline::video_tracking_params& p) {
  p.flow_preset = flow::preset_from_string(t.flow_preset);
  const bool region = t.static_camera == "on", region_noise = t.region_noise == "on";
  if (region_noise && !region) throw usage_error("--region-noise on needs --static-camera on");
  if (!region) {
    p.static_camera.reset();
  } else {
    if (!p.static_camera) p.static_camera = flow::motion_region_params{};
    p.static_camera->noise = region_noise ? std::optional<sensor_noise>(sensor_noise{}) : std::nullopt;
  }
  p.noise_aware = t.static_test == "noise" ? std::optional<track::noise_static_test>(track::noise_static_test{}) : std::nullopt;
  try {
    p.validate();
  } catch (const invalid_argument& e) {
    throw usage_error(e.what());
  }
}

}  // namespace kintraj::cli

#endif  // KINTRAJ_EXAMPLES_COMMON_TRACKING_OPTIONS_HPP
