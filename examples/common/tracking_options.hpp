#ifndef KINTRAJ_EXAMPLES_COMMON_TRACKING_OPTIONS_HPP
#define KINTRAJ_EXAMPLES_COMMON_TRACKING_OPTIONS_HPP

/// \file
/// The tracker options every program that tracks shares (kintraj_track, kintraj_gesture on
/// sequences, kintraj_online), mapped onto the library's one settings struct,
/// `pipeline::video_tracking_params` (pipeline/video_tracker.hpp), in one place: the same
/// names, meanings and defaults everywhere (README.md, "Options").

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <kintraj/core/error.hpp>
#include <kintraj/flow/motion_region.hpp>
#include <kintraj/pipeline/video_tracker.hpp>

#include "cli.hpp"

namespace kintraj::cli {

/// The option texts of `add_tracking_options`, applied by `apply_tracking_options`.
struct tracking_texts {
  std::string flow_preset, static_camera, static_test, region_noise, seed_test;
};

/// Adds --flow-preset, --track-stride, --track-length, --min-spread, --static-test,
/// --static-camera, --region-noise, --seed-test and --max-width to `app`; their defaults are the values `p` holds
/// (the library default, or a program's own, e.g. the demo's fixed camera).
inline void add_tracking_options(CLI::App& app, pipeline::video_tracking_params& p, tracking_texts& t) {
  t.flow_preset = flow::to_string(p.flow_preset);
  t.static_camera = p.static_camera ? "on" : "off";
  t.static_test = p.noise_aware ? "noise" : "spread";
  t.region_noise = p.static_camera && p.static_camera->noise ? "on" : "off";
  t.seed_test = p.seed_test ? "on" : "off";
  add_flow_preset(app, t.flow_preset);
  add_track_stride(app, p.sampling.stride_px);
  add_track_length(app, p.pruning.length);
  add_min_spread(app, p.pruning.min_spread_m);
  app.add_option("--static-test", t.static_test,
                 "noise: relative to the sensor noise at the track's depth (calibrated on frames 0 and 1); spread: --min-spread")
      ->check(one_of({"noise", "spread"}));
  app.add_option("--static-camera", t.static_camera, "Solve the flow only where the frames change (a fixed camera)")
      ->check(on_off_values());
  app.add_option("--region-noise", t.region_noise,
                 "Static-camera region threshold relative to the sensor noise (needs --static-camera on)")
      ->check(on_off_values());
  app.add_option("--seed-test", t.seed_test,
                 "With --static-camera on: a track is also static when its first pixel sees the same surface "
                 "throughout (the sensor's noise, calibrated; no effect without the static camera)")
      ->check(on_off_values());
  app.add_option("--max-width", p.max_width,
                 "Track wider frames shrunk by the smallest integer factor that fits (pixels; 0: at their own size); "
                 "the output keeps the input's pixels")
      ->check(integer(0, 1000000));  // 1-31: refused by validate(), a usage error
}

/// Sets `p` from the texts (after parsing).  --region-noise on without the static camera is
/// a `usage_error`.
inline void apply_tracking_options(const tracking_texts& t, pipeline::video_tracking_params& p) {
  p.flow_preset = flow::preset_from_string(t.flow_preset);
  const bool region = on_off(t.static_camera), region_noise = on_off(t.region_noise);
  if (region_noise && !region) throw usage_error("--region-noise on needs --static-camera on");
  if (!region) {
    p.static_camera.reset();
  } else {
    if (!p.static_camera) p.static_camera = flow::motion_region_params{};
    p.static_camera->noise = region_noise ? std::optional<sensor_noise>(sensor_noise{}) : std::nullopt;
  }
  p.noise_aware = t.static_test == "noise" ? std::optional<track::noise_static_test>(track::noise_static_test{}) : std::nullopt;
  p.seed_test = on_off(t.seed_test) ? std::optional<track::seed_pixel_test>(track::seed_pixel_test{}) : std::nullopt;
  try {
    p.validate();
  } catch (const invalid_argument& e) {
    throw usage_error(e.what());
  }
}

/// Where a program's tracker settings came from, for its "tracking: ..." line: "from model M"
/// when the model has a tracking section, else `fallback` + " (M has no tracking section)";
/// then "; --opt given: V" for each option of `given` (tracking_over) that overrode it.
inline std::string tracking_origin(const std::string& model, bool has_section, const std::string& fallback,
                                   const std::vector<std::string>& given = {}) {
  std::string s = has_section ? "from model " + model : fallback + " (" + model + " has no tracking section)";
  for (const auto& g : given) s += "; " + g;
  return s;
}

/// Tracker settings taken from somewhere else (a model's `tracking` section) with the options
/// of `add_tracking_options` that the command line of `app` gave explicitly: those, and only
/// those, override `base`.  `t` and `p` are the parsed texts and values (before
/// `apply_tracking_options`).  `given` receives "--opt given: value" for each override, in the
/// order of the help.  --static-camera on keeps the base's region-noise setting when the
/// base has a static camera; --region-noise on with no static camera in the result, or
/// settings the tracker refuses, are a `usage_error`.
inline pipeline::video_tracking_params tracking_over(const CLI::App& app, const tracking_texts& t,
                                                     const pipeline::video_tracking_params& p, pipeline::video_tracking_params base,
                                                     std::vector<std::string>& given) {
  const auto count = [&](const std::string& name) { return app.count(name) > 0; };
  const auto note = [&](const std::string& name, const std::string& value) { given.push_back(name + " given: " + value); };
  char b[64];
  if (count("--flow-preset")) {
    base.flow_preset = flow::preset_from_string(t.flow_preset);
    note("--flow-preset", t.flow_preset);
  }
  if (count("--track-stride")) {
    base.sampling.stride_px = p.sampling.stride_px;
    note("--track-stride", std::to_string(p.sampling.stride_px));
  }
  if (count("--track-length")) {
    base.pruning.length = p.pruning.length;
    note("--track-length", std::to_string(p.pruning.length));
  }
  if (count("--min-spread")) {
    base.pruning.min_spread_m = p.pruning.min_spread_m;
    std::snprintf(b, sizeof b, "%.6g", p.pruning.min_spread_m);
    note("--min-spread", b);
  }
  if (count("--static-test")) {
    base.noise_aware = t.static_test == "noise" ? std::optional<track::noise_static_test>(track::noise_static_test{}) : std::nullopt;
    note("--static-test", t.static_test);
  }
  if (count("--static-camera")) {
    if (!on_off(t.static_camera)) base.static_camera.reset();
    else if (!base.static_camera) base.static_camera = flow::motion_region_params{};
    note("--static-camera", t.static_camera);
  }
  if (count("--region-noise")) {
    if (on_off(t.region_noise)) {
      if (!base.static_camera) throw usage_error("--region-noise on needs --static-camera on (the tracking in use has no static camera)");
      base.static_camera->noise = sensor_noise{};
    } else if (base.static_camera) {
      base.static_camera->noise.reset();
    }
    note("--region-noise", t.region_noise);
  }
  if (count("--seed-test")) {
    base.seed_test = on_off(t.seed_test) ? std::optional<track::seed_pixel_test>(track::seed_pixel_test{}) : std::nullopt;
    note("--seed-test", t.seed_test);
  }
  if (count("--max-width")) {
    base.max_width = p.max_width;
    note("--max-width", std::to_string(p.max_width));
  }
  try {
    base.validate();
  } catch (const invalid_argument& e) {
    throw usage_error(e.what());
  }
  return base;
}

}  // namespace kintraj::cli

#endif  // KINTRAJ_EXAMPLES_COMMON_TRACKING_OPTIONS_HPP
