#ifndef KINTRAJ_IO_FRAME_IO_HPP
#define KINTRAJ_IO_FRAME_IO_HPP

/// \file
/// One RGB-D frame from / to two PNG files (8-bit colour or grey, 16-bit depth).

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/opencv/convert.hpp"

namespace kintraj::io {

namespace detail {

/// CRC-32 of PNG chunks (ISO 3309 / ITU-T V.42 polynomial 0xEDB88320, PNG spec section 5.5).
inline std::uint32_t png_crc32(const unsigned char* p, std::size_t n, std::uint32_t crc = 0xFFFFFFFFu) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc;
}

/// Throws `file_error` when a PNG's chunk structure is broken: a chunk running past the end
/// of the file (truncation), a CRC mismatch (corruption), or no IEND chunk.  Checked before
/// decoding so the diagnostic is ours, one line, instead of libpng's message on stderr.
inline void check_png_structure(const std::filesystem::path& path, const std::vector<unsigned char>& b) {
  std::size_t at = 8;  // after the signature
  for (;;) {
    if (b.size() - at < 12)
      throw file_error(path, "truncated PNG: " + std::to_string(b.size()) + " bytes, no IEND chunk");
    const std::uint32_t len = (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) |
                              (std::uint32_t(b[at + 2]) << 8) | std::uint32_t(b[at + 3]);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (len > b.size() - at - 12)
      throw file_error(path, "truncated PNG: chunk " + type + " at byte " + std::to_string(at) + " runs past the end (" +
                                 std::to_string(b.size()) + " bytes)");
    const std::uint32_t stored = (std::uint32_t(b[at + 8 + len]) << 24) | (std::uint32_t(b[at + 9 + len]) << 16) |
                                 (std::uint32_t(b[at + 10 + len]) << 8) | std::uint32_t(b[at + 11 + len]);
    if ((png_crc32(&b[at + 4], len + 4) ^ 0xFFFFFFFFu) != stored)
      throw file_error(path, "corrupt PNG: CRC mismatch in chunk " + type + " at byte " + std::to_string(at));
    at += 12 + static_cast<std::size_t>(len);
    if (type == "IEND") return;
  }
}

/// The image formats `read_image_file` hands to OpenCV, by their first bytes: PNG, JPEG,
/// TIFF, BMP, PNM (P1-P6) and WebP; nullptr for anything else.  cv::imdecode tries every
/// decoder it was built with on unknown bytes, and some of Debian's (GDCM's DICOM reader)
/// abort the process on malformed input instead of failing, so kintraj only decodes these.
inline constexpr unsigned char png_signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

inline const char* sniff_image_format(const std::vector<unsigned char>& b) {
  auto starts = [&](std::initializer_list<unsigned char> m, std::size_t at = 0) {
    return b.size() >= at + m.size() && std::equal(m.begin(), m.end(), b.begin() + static_cast<std::ptrdiff_t>(at));
  };
  if (b.size() >= 8 && std::equal(png_signature, png_signature + 8, b.begin())) return "PNG";
  if (starts({0xff, 0xd8, 0xff})) return "JPEG";
  if (starts({'I', 'I', 0x2a, 0x00}) || starts({'M', 'M', 0x00, 0x2a})) return "TIFF";
  if (starts({'B', 'M'})) return "BMP";
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2])) return "PNM";
  if (starts({'R', 'I', 'F', 'F'}) && starts({'W', 'E', 'B', 'P'}, 8)) return "WebP";
  return nullptr;
}

}  // namespace detail

/// Reads an image with `cv::imdecode(IMREAD_UNCHANGED)`; throws `file_error` when
/// the file is missing, empty, not one of the formats of `detail::sniff_image_format`, or
/// not decodable.  PNG files have their chunk structure checked first
/// (`detail::check_png_structure`): truncated or corrupt.
inline cv::Mat read_image_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw file_error(path, "file not found");
  if (std::filesystem::file_size(path, ec) == 0) throw file_error(path, "file is empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, "cannot open");
  const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (bytes.size() < 8 && std::equal(bytes.begin(), bytes.end(), detail::png_signature))
    throw file_error(path, "truncated PNG: " + std::to_string(bytes.size()) + " bytes, cut inside the signature");
  const char* format = detail::sniff_image_format(bytes);
  if (!format)
    throw file_error(path, "not an image kintraj reads (PNG, JPEG, TIFF, BMP, PNM or WebP by its first bytes)");
  if (std::string_view(format) == "PNG") detail::check_png_structure(path, bytes);
  cv::Mat m;
  try {
    m = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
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

/// Writes `m` to `path`: encoded in memory with `cv::imencode` (the format chosen by the
/// extension, as cv::imwrite does) and written through `output_file` (atomically).  Throws
/// `file_error` when the encoder fails; refuses `-`: without a file name there is no
/// extension to choose the format, and an image is never the text a pipe expects.
inline void write_image_file(const std::filesystem::path& path, const cv::Mat& m) {
  output_file out(path, standard_output::refused);
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(out.target().extension().string(), m, bytes);
  } catch (const cv::Exception& e) {
    throw file_error(path, std::string("cannot write image: ") + e.err);
  }
  if (!ok) throw file_error(path, "cannot write image");
  out.write(bytes.data(), bytes.size());
  out.commit();
}

/// Writes a frame as an 8-bit colour PNG and a 16-bit depth PNG (camera.depth_scale units),
/// each atomically (`write_image_file`).
inline void write_rgbd_frame(const std::filesystem::path& colour_path, const std::filesystem::path& depth_path,
                             const rgbd_frame& f) {
  write_image_file(colour_path, colour_to_mat_bgr(f));
  write_image_file(depth_path, depth_to_mat16(f.depth_m, f.camera.depth_scale));
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_FRAME_IO_HPP
