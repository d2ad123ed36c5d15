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
#include <optional>
#include <utility>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/input_limits.hpp"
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

/// The width and height an image's header announces, read from its first bytes for each
/// format of `sniff_image_format` (PNG IHDR; JPEG's first SOFn frame header; TIFF's first
/// IFD, ImageWidth 256 and ImageLength 257; BMP's info header; PNM's first two numbers; WebP's
/// VP8, VP8L or VP8X chunk); nullopt when the header does not hold them.
inline std::optional<std::pair<long long, long long>> announced_image_size(const std::vector<unsigned char>& b,
                                                                         std::string_view format) {
  const std::size_t n = b.size();
  auto be16 = [&](std::size_t i) { return static_cast<long long>((b[i] << 8) | b[i + 1]); };
  auto be32 = [&](std::size_t i) { return (be16(i) << 16) | be16(i + 2); };
  auto le16 = [&](std::size_t i) { return static_cast<long long>(b[i] | (b[i + 1] << 8)); };
  auto le32 = [&](std::size_t i) { return le16(i) | (le16(i + 2) << 16); };
  using size = std::pair<long long, long long>;
  if (format == "PNG") {
    if (n < 24 || std::string_view(reinterpret_cast<const char*>(&b[12]), 4) != "IHDR") return std::nullopt;
    return size{be32(16), be32(20)};
  }
  if (format == "JPEG") {
    for (std::size_t i = 2; i + 9 < n;) {
      if (b[i] != 0xff) return std::nullopt;
      const unsigned m = b[i + 1];
      if (m == 0xff) {  // fill byte
        ++i;
        continue;
      }
      if (m == 0x01 || (m >= 0xd0 && m <= 0xd7)) {  // markers without a length
        i += 2;
        continue;
      }
      if (m == 0xd9 || m == 0xda) return std::nullopt;  // end of image or scan before any frame header
      if (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc) return size{be16(i + 7), be16(i + 5)};
      i += 2 + static_cast<std::size_t>(be16(i + 2));
    }
    return std::nullopt;
  }
  if (format == "TIFF") {
    const bool le = b[0] == 'I';
    auto u16 = [&](std::size_t i) { return le ? le16(i) : be16(i); };
    auto u32 = [&](std::size_t i) { return le ? le32(i) : be32(i); };
    if (n < 8) return std::nullopt;
    const auto ifd = static_cast<std::size_t>(u32(4));
    if (ifd > n || n - ifd < 2) return std::nullopt;
    const auto count = static_cast<std::size_t>(u16(ifd));
    long long w = -1, h = -1;
    for (std::size_t k = 0; k < count && ifd + 2 + 12 * (k + 1) <= n; ++k) {
      const std::size_t e = ifd + 2 + 12 * k;
      const long long tag = u16(e), type = u16(e + 2);
      const long long v = type == 3 ? u16(e + 8) : type == 4 ? u32(e + 8) : -1;  // SHORT or LONG
      if (tag == 256) w = v;
      if (tag == 257) h = v;
    }
    if (w < 0 || h < 0) return std::nullopt;
    return size{w, h};
  }
  if (format == "BMP") {
    if (n < 26) return std::nullopt;
    if (le32(14) == 12) return size{le16(18), le16(20)};  // BITMAPCOREHEADER
    const auto h = static_cast<std::int32_t>(static_cast<std::uint32_t>(le32(22)));  // negative: top-down rows
    return size{static_cast<std::int32_t>(static_cast<std::uint32_t>(le32(18))), h < 0 ? -static_cast<long long>(h) : h};
  }
  if (format == "PNM") {
    std::size_t i = 2;
    long long v[2] = {-1, -1};
    for (long long& x : v) {
      for (;;) {  // whitespace and comments
        while (i < n && std::isspace(b[i])) ++i;
        if (i < n && b[i] == '#')
          while (i < n && b[i] != '\n' && b[i] != '\r') ++i;
        else break;
      }
      if (i >= n || !std::isdigit(b[i])) return std::nullopt;
      x = 0;
      for (int digits = 0; i < n && std::isdigit(b[i]); ++i)
        if (++digits <= 12) x = 10 * x + (b[i] - '0');
        else return std::nullopt;
    }
    return size{v[0], v[1]};
  }
  if (format == "WebP") {
    if (n < 30) return std::nullopt;
    const std::string_view chunk(reinterpret_cast<const char*>(&b[12]), 4);
    if (chunk == "VP8 ") return size{le16(26) & 0x3fff, le16(28) & 0x3fff};
    if (chunk == "VP8L") {
      const long long bits = le32(21);
      return size{(bits & 0x3fff) + 1, ((bits >> 14) & 0x3fff) + 1};
    }
    if (chunk == "VP8X") return size{(le16(24) | (static_cast<long long>(b[26]) << 16)) + 1,
                                     (le16(27) | (static_cast<long long>(b[29]) << 16)) + 1};
    return std::nullopt;
  }
  return std::nullopt;
}

/// The width and height of an image file from its header, without decoding it (e.g.
/// to size a camera before any frame is read).  Throws `file_error` naming the file when it
/// is missing, not an image format of `sniff_image_format`, or its header holds no size.
inline std::pair<long long, long long> image_file_size(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, std::filesystem::exists(path) ? "cannot open" : "file not found");
  // The sizes of PNG, BMP, PNM, TIFF's usual first IFD and WebP are in the first bytes; a
  // JPEG's frame header follows its EXIF/ICC segments, so it gets the whole file.
  std::vector<unsigned char> bytes(64 * 1024);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  const char* format = sniff_image_format(bytes);
  if (!format) throw file_error(path, "not an image kintraj reads (PNG, JPEG, TIFF, BMP, PNM or WebP by its first bytes)");
  auto size = announced_image_size(bytes, format);
  if (!size && in) {
    bytes.insert(bytes.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    size = announced_image_size(bytes, format);
  }
  if (!size) throw file_error(path, std::string("no image size in the ") + format + " header");
  return *size;
}

}  // namespace detail

/// Reads an image with `cv::imdecode(IMREAD_UNCHANGED)`; throws `file_error` when
/// the file is missing, empty, not one of the formats of `detail::sniff_image_format`, or
/// not decodable.  Bounded memory: the size the header announces
/// (`detail::announced_image_size`) must be known and at most `max_pixels` pixels
/// (`check_announced_size`), and the file at most 8 bytes per allowed pixel + 1 MiB, both
/// checked before decoding.  PNG files have their chunk structure checked first
/// (`detail::check_png_structure`): truncated or corrupt.
inline cv::Mat read_image_file(const std::filesystem::path& path, long long max_pixels = default_max_pixels) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw file_error(path, "file not found");
  const auto file_bytes = std::filesystem::file_size(path, ec);
  if (file_bytes == 0) throw file_error(path, "file is empty");
  if (!ec && file_bytes > static_cast<std::uintmax_t>(max_pixels) * 8 + (1u << 20))
    throw file_error(path, "is " + std::to_string(file_bytes) + " bytes, more than an image of the limit of " +
                               std::to_string(max_pixels) + " pixels can need");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, "cannot open");
  const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (bytes.size() < 8 && std::equal(bytes.begin(), bytes.end(), detail::png_signature))
    throw file_error(path, "truncated PNG: " + std::to_string(bytes.size()) + " bytes, cut inside the signature");
  const char* format = detail::sniff_image_format(bytes);
  if (!format)
    throw file_error(path, "not an image kintraj reads (PNG, JPEG, TIFF, BMP, PNM or WebP by its first bytes)");
  if (std::string_view(format) == "PNG") detail::check_png_structure(path, bytes);  // reads, allocates nothing
  const auto announced = detail::announced_image_size(bytes, format);
  if (!announced) throw file_error(path, std::string("no image size in the ") + format + " header");
  check_announced_size(path, format, announced->first, announced->second, max_pixels);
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
/// naming the offending file: missing, undecodable, larger than `max_pixels`, 8-bit depth,
/// sizes differ.
inline rgbd_frame read_rgbd_frame(const std::filesystem::path& colour_path, const std::filesystem::path& depth_path,
                                  const pinhole_camera<double>& camera, long long max_pixels = default_max_pixels) {
  const cv::Mat colour = read_image_file(colour_path, max_pixels);
  const cv::Mat depth = read_image_file(depth_path, max_pixels);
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
