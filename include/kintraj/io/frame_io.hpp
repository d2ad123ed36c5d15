#ifndef KINTRAJ_IO_FRAME_IO_HPP
#define KINTRAJ_IO_FRAME_IO_HPP

/// \file
/// One RGB-D frame from / to two PNG files (8-bit colour or grey, 16-bit depth).

#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/opencv/convert.hpp"

namespace kintraj::io {

/// Reads an image with `cv::imread(IMREAD_UNCHANGED)`; throws `file_error` when
/// the file is missing, empty, or not a decodable image (e.g. truncated).
inline cv::Mat read_image_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw file_error(path, "file not found");
  if (std::filesystem::file_size(path, ec) == 0) throw file_error(path, "file is empty");
  cv::Mat m;
  try {
    m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw file_error(path, std::string("cannot decode image: ") + e.err);
  }
  if (m.empty()) throw file_error(path, "cannot decode image (corrupt, truncated or not an image)");
  return m;
}

/// Reads a registered frame from a colour file and a 16-bit depth file whose
/// units are 1 / camera.depth_scale metres (0 = missing).  Throws `file_error`
/// naming the offending file: missing, undecodable, 8-bit depth, sizes differ.
inline rgbd_frame read_rgbd_frame(const std::filesystem::path& colour_path, const std::filesystem::path& depth_path,
                                  const pinhole_camera<double>& camera) {
  const cv::Mat colour = read_image_file(colour_path);
  const cv::Mat depth = read_image_file(depth_path);
  return make_rgbd_frame(colour, depth, camera, colour_path.string(), depth_path.string());
}

/// Writes `path` with `cv::imwrite`, throwing `file_error` when it fails.
inline void write_image_file(const std::filesystem::path& path, const cv::Mat& m) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), m);
  } catch (const cv::Exception& e) {
    throw file_error(path, std::string("cannot write image: ") + e.err);
  }
  if (!ok) throw file_error(path, "cannot write image");
}

/// Writes a frame as an 8-bit colour PNG and a 16-bit depth PNG (camera.depth_scale units).
inline void write_rgbd_frame(const std::filesystem::path& colour_path, const std::filesystem::path& depth_path,
                             const rgbd_frame& f) {
  write_image_file(colour_path, colour_to_mat_bgr(f));
  write_image_file(depth_path, depth_to_mat16(f.depth_m, f.camera.depth_scale));
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_FRAME_IO_HPP
