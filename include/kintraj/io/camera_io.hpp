#ifndef KINTRAJ_IO_CAMERA_IO_HPP
#define KINTRAJ_IO_CAMERA_IO_HPP

/// \file
/// `camera.yaml`: an OpenCV FileStorage file with keys `fx fy cx cy depth_scale` and an
/// optional `fps` (frames per second of the recording); the named sensor defaults
/// (`sensor_model`) for folders that hold none.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <new>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/io/file_storage.hpp"

namespace kintraj::io {

/// What a camera file holds: the intrinsics and depth scale, and the frame rate when the
/// file has one (files written before the `fps` key existed have none).
struct camera_file_contents {
  pinhole_camera<double> camera;
  std::optional<double> fps;
};

/// Reads a camera file (through `open_file_storage`).  Throws `file_error` naming the file
/// when it is missing, not parseable, lacks a key, holds fx/fy/depth_scale <= 0 or
/// non-finite values, or an `fps` that is not a finite number > 0.
inline camera_file_contents read_camera_file(const std::filesystem::path& path) {
  cv::FileStorage fs = open_file_storage(path, "camera file");
  camera_file_contents out;
  auto& cam = out.camera;
  auto get = [&](const char* key, double& out) {
    const cv::FileNode n = fs[key];
    if (n.empty() || n.isNone()) throw file_error(path, std::string("missing key '") + key + "'");
    if (!n.isReal() && !n.isInt()) throw file_error(path, std::string("key '") + key + "' is not a number");
    out = static_cast<double>(n);
  };
  try {
    if (!fs.root().isMap()) throw file_error(path, "camera file must hold a map of keys fx fy cx cy depth_scale");
    get("fx", cam.fx);
    get("fy", cam.fy);
    get("cx", cam.cx);
    get("cy", cam.cy);
    get("depth_scale", cam.depth_scale);
    if (const cv::FileNode n = fs["fps"]; !n.empty() && !n.isNone()) {
      double fps = 0;
      get("fps", fps);
      if (!(std::isfinite(fps) && fps > 0)) throw file_error(path, "key 'fps' must be a finite number > 0 (frames per second)");
      out.fps = fps;
    }
  } catch (const cv::Exception& e) {
    throw file_error(path, std::string("cannot read camera file: ") + e.err);
  } catch (const file_error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw file_error(path, std::string("cannot read camera file: ") + e.what());
  }
  try {
    cam.validate();
  } catch (const invalid_argument& e) {
    throw file_error(path, e.what());
  }
  return out;
}

/// The camera of a camera file (`read_camera_file` without the frame rate).
inline pinhole_camera<double> read_camera(const std::filesystem::path& path) { return read_camera_file(path).camera; }

/// Writes `cam` (and `fps` when given) as camera.yaml, the format `read_camera_file`
/// reads, through `write_file_storage` (atomically).  Throws `invalid_argument` for an
/// invalid camera or an fps that is not finite and > 0.
inline void write_camera(const std::filesystem::path& path, const pinhole_camera<double>& cam,
                         std::optional<double> fps = std::nullopt) {
  cam.validate();
  if (fps && !(std::isfinite(*fps) && *fps > 0)) throw invalid_argument("write_camera: fps must be finite and > 0");
  write_file_storage(path, [&](cv::FileStorage& fs) {
    fs << "fx" << cam.fx << "fy" << cam.fy << "cx" << cam.cx << "cy" << cam.cy << "depth_scale" << cam.depth_scale;
    if (fps) fs << "fps" << *fps;
  });
}

/// A sensor whose factory intrinsics, depth units and frame rate are known, for folders
/// that carry no camera.yaml.  The intrinsics are those of the sensor's native size and
/// are rescaled (`pinhole_camera::scaled`) to frames of the same aspect ratio.
struct sensor_model {
  std::string_view name;         ///< as given on command lines: kinect-v1, kinect-v2, tum
  int width = 0, height = 0;     ///< native image size of `camera`
  pinhole_camera<double> camera; ///< at the native size; depth_scale = units per metre of its 16-bit depth PNGs
  double fps = 30;
  std::string_view source;       ///< where the numbers come from

  /// The camera for frames of `w` x `h` pixels.  Throws `invalid_argument` when the
  /// aspect ratio is not the sensor's (the frames were cropped, not scaled).
  pinhole_camera<double> camera_for(int w, int h) const {
    if (w <= 0 || h <= 0 || static_cast<long long>(w) * height != static_cast<long long>(h) * width)
      throw invalid_argument("sensor " + std::string(name) + ": frames of " + std::to_string(w) + "x" + std::to_string(h) +
                             " are not a scaled " + std::to_string(width) + "x" + std::to_string(height) +
                             " image; give the camera's intrinsics instead");
    return camera.scaled(static_cast<double>(w) / width);
  }
};

/// The named sensors: the Kinect v1 / PrimeSense defaults (f = 525 px at 640x480, depth in
/// millimetres), the TUM RGB-D benchmark's (the same intrinsics, depth in 1/5000 m, as its
/// file-format page documents) and the Kinect v2's depth camera (512x424, f about 366 px:
/// the typical factory values; every device differs by a few pixels, so calibrate when
/// accuracy matters).
inline constexpr std::array<sensor_model, 3> sensor_models{{
    {"kinect-v1", 640, 480, {525, 525, 319.5, 239.5, 1000}, 30, "Kinect v1 / PrimeSense defaults, depth in mm"},
    {"tum", 640, 480, {525, 525, 319.5, 239.5, 5000}, 30, "TUM RGB-D benchmark defaults, depth in 1/5000 m"},
    {"kinect-v2", 512, 424, {366, 366, 255.5, 211.5, 1000}, 30, "Kinect v2 depth camera, typical factory values, depth in mm"},
}};

/// The names of `sensor_models`, comma-separated (for messages and help texts).
inline std::string sensor_model_names() {
  std::string out;
  for (const auto& s : sensor_models) out += (out.empty() ? "" : ", ") + std::string(s.name);
  return out;
}

/// The sensor model called `name`; throws `invalid_argument` listing the valid names.
inline const sensor_model& sensor_model_named(std::string_view name) {
  for (const auto& s : sensor_models)
    if (s.name == name) return s;
  throw invalid_argument("unknown sensor '" + std::string(name) + "' (valid: " + sensor_model_names() + ")");
}

/// The camera.yaml that belongs to a sequence folder: the nearest one in `dir` or any
/// folder above it (the way .editorconfig files are found), so one camera.yaml at the root
/// of a dataset serves `subject/gesture/repetition/` folders below it; nullopt when there
/// is none up to the root of the file system.  `dir` is made absolute first.
inline std::optional<std::filesystem::path> find_camera_file(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec).lexically_normal();
  if (ec) p = dir;
  if (!p.has_filename() && p.has_parent_path()) p = p.parent_path();  // "a/b/" -> "a/b"
  for (;;) {
    if (std::filesystem::is_regular_file(p / "camera.yaml", ec)) return p / "camera.yaml";
    if (!p.has_parent_path() || p.parent_path() == p) return std::nullopt;
    p = p.parent_path();
  }
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_CAMERA_IO_HPP
