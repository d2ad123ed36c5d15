#ifndef KINTRAJ_EXAMPLES_COMMON_SEQUENCE_OPTIONS_HPP
#define KINTRAJ_EXAMPLES_COMMON_SEQUENCE_OPTIONS_HPP

/// \file
/// The options every program that reads RGB-D sequence folders shares: where the camera
/// and the frame rate come from when the folder's camera.yaml is missing or wrong
/// (`io::rgbd_sequence`, docs/formats.md): `--camera FILE`, `--sensor NAME`, `--sensor-fps F`
/// (the rate of folders that state none) and `--fps F` (overrides every folder's rate).

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <kintraj/io/camera_io.hpp>
#include <kintraj/io/sequence.hpp>

#include "cli.hpp"

namespace kintraj::cli {

/// The values of `add_sequence_options`.
struct sequence_texts {
  std::string camera, sensor;
  double fps = 0;  ///< 0: from the sequence (camera.yaml, TUM timestamps or the sensor)
  double sensor_fps = 0;  ///< 0: the sensor's (or 30, assumed) where the sequence states none

  /// The options of `io::rgbd_sequence`: --camera is its `camera_file`, read (camera and frame
  /// rate) as the folder's own camera.yaml would be when a sequence is opened.
  io::sequence_options options() const {
    io::sequence_options o;
    if (!camera.empty()) o.camera_file = camera;
    if (!sensor.empty()) o.sensor = sensor;
    if (fps > 0) o.fps = fps;
    if (sensor_fps > 0) o.sensor_fps = sensor_fps;
    return o;
  }
};

/// Adds --camera, --sensor, --sensor-fps and --fps (unless `with_fps` is false:
/// kintraj_gesture adds its own --fps, with the same meaning, which also sets the descriptors'
/// frame rate).
inline void add_sequence_options(CLI::App& app, sequence_texts& t, bool with_fps = true) {
  app.add_option("--camera", t.camera,
                 "camera.yaml to use, its fps included (default: the nearest one in the sequence folder or above it)")
      ->check(existing_file("camera file"));
  app.add_option("--sensor", t.sensor,
                 "Without camera.yaml: the sensor's intrinsics (scaled to the frame size), depth units and frame rate")
      ->check(parsed_by([](const std::string& v) { (void)io::sensor_model_named(v); }, "{" + io::sensor_model_names() + "}"));
  app.add_option("--sensor-fps", t.sensor_fps,
                 "Frame rate of folders that state none (no fps in camera.yaml, no TUM timestamps), frames per second; "
                 "a folder's own rate wins (default: the sensor's, else 30 assumed)")
      ->check(positive());
  if (with_fps)
    app.add_option("--fps", t.fps,
                   "Frame rate of every sequence folder, overriding its own, frames per second (default: the folder's: camera.yaml's "
                   "or the TUM timestamps', else --sensor-fps or the sensor's)")
        ->check(positive());
}

}  // namespace kintraj::cli

#endif  // KINTRAJ_EXAMPLES_COMMON_SEQUENCE_OPTIONS_HPP
