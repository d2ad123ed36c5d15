#ifndef KINTRAJ_IO_CAMERA_IO_HPP
#define KINTRAJ_IO_CAMERA_IO_HPP

/// \file
/// `camera.yaml`: an OpenCV FileStorage file with keys `fx fy cx cy depth_scale`.

#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/io/file_storage.hpp"

namespace kintraj::io {

/// Reads a camera file (through `open_file_storage`).  Throws `file_error` naming the file
/// when it is missing, not parseable, lacks a key, or holds fx/fy/depth_scale <= 0 or non-finite values.
inline pinhole_camera<double> read_camera(const std::filesystem::path& path) {
  cv::FileStorage fs = open_file_storage(path, "camera file");
  pinhole_camera<double> cam;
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
  } catch (const cv::Exception& e) {
    throw file_error(path, std::string("cannot read camera file: ") + e.err);
  }
  try {
    cam.validate();
  } catch (const invalid_argument& e) {
    throw file_error(path, e.what());
  }
  return cam;
}

/// Writes `cam` as camera.yaml (the format `read_camera` reads) through `write_file_storage`
/// (atomically).
inline void write_camera(const std::filesystem::path& path, const pinhole_camera<double>& cam) {
  cam.validate();
  write_file_storage(path, [&](cv::FileStorage& fs) {
    fs << "fx" << cam.fx << "fy" << cam.fy << "cx" << cam.cx << "cy" << cam.cy << "depth_scale" << cam.depth_scale;
  });
}

/// The camera.yaml that belongs to a sequence folder: `dir/camera.yaml`, else
/// `dir/../camera.yaml`; nullopt when neither exists.
inline std::optional<std::filesystem::path> find_camera_file(const std::filesystem::path& dir) {
  for (const auto& p : {dir / "camera.yaml", dir.parent_path() / "camera.yaml"})
    if (std::filesystem::is_regular_file(p)) return p;
  return std::nullopt;
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_CAMERA_IO_HPP
