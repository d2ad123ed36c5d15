#ifndef KINTRAJ_IO_FLOW_IO_HPP
#define KINTRAJ_IO_FLOW_IO_HPP

/// \file
/// Scene flow as 3-channel PFM and optical flow as Middlebury .flo.
///
/// PFM: header "PF\n<w> <h>\n<scale>\n", scale < 0 = little-endian floats, rows
/// stored bottom to top, channels interleaved; kintraj's channel order in the
/// file is (vx, vy, vz), metres per frame, NaN = no estimate.
/// .flo: float 202021.25 ("PIEH"), int32 width, int32 height, then (u, v)
/// float pairs row by row, top to bottom, little-endian; unknown flow is NaN on
/// write (readers also treat |value| >= 1e9 as unknown, as Middlebury does).

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/input_limits.hpp"

namespace kintraj::io {

namespace detail {
inline std::uint32_t byteswap32(std::uint32_t v) noexcept {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}
inline float float_from_bytes(const char* p, bool little) noexcept {
  std::uint32_t u;
  std::memcpy(&u, p, 4);
  if ((std::endian::native == std::endian::little) != little) u = byteswap32(u);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
/// At most `max_bytes` bytes from the start of `path` (so a header is checked before a large
/// body is read).
inline std::vector<char> read_prefix(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw file_error(path, std::filesystem::exists(path, ec) ? "not a regular file" : "file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, "cannot open");
  std::vector<char> bytes;
  char buf[1 << 16];
  while (bytes.size() < max_bytes && in) {
    in.read(buf, static_cast<std::streamsize>(std::min(sizeof buf, max_bytes - bytes.size())));
    bytes.insert(bytes.end(), buf, buf + in.gcount());
  }
  return bytes;
}
}  // namespace detail

/// Reads a 3-channel PFM as a scene flow field (file channels -> vx, vy, vz).
/// Throws `file_error` on a missing file, a bad header, a 1-channel PFM, a header announcing
/// more than `max_pixels` pixels (`check_announced_size`, before reading the data), or
/// truncated data.
inline scene_flow_field read_pfm(const std::filesystem::path& path, long long max_pixels = default_max_pixels) {
  std::vector<char> bytes = detail::read_prefix(path, 512);
  // Header: three whitespace-separated tokens after the magic, then one whitespace byte.
  std::size_t pos = 0;
  auto token = [&]() -> std::string {
    while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
    std::string t;
    while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos])) && t.size() < 64)
      t.push_back(bytes[pos++]);
    return t;
  };
  const std::string magic = token();
  if (magic == "Pf") throw file_error(path, "single-channel PFM; scene flow needs a 3-channel (PF) file");
  if (magic != "PF") throw file_error(path, "not a PFM file (bad magic)");
  long w = 0, h = 0;
  double scale = 0;
  try {
    w = std::stol(token());
    h = std::stol(token());
    scale = std::stod(token());
  } catch (const std::exception&) {
    throw file_error(path, "malformed PFM header");
  }
  if (w <= 0 || h <= 0 || w > INT_MAX || h > INT_MAX || scale == 0 || !std::isfinite(scale))
    throw file_error(path, "malformed PFM header (size " + std::to_string(w) + "x" + std::to_string(h) + ")");
  check_announced_size(path, "PFM", w, h, max_pixels);
  ++pos;  // the single whitespace byte ending the header
  const std::size_t need = static_cast<std::size_t>(w) * h * 3 * 4;
  bytes = detail::read_prefix(path, pos + need);
  if (pos > bytes.size() || bytes.size() - pos < need)
    throw file_error(path, "truncated PFM: " + std::to_string(bytes.size() - std::min(pos, bytes.size())) +
                               " data bytes, " + std::to_string(need) + " needed");
  const bool little = scale < 0;
  scene_flow_field f(static_cast<int>(w), static_cast<int>(h));
  const char* p = bytes.data() + pos;
  for (long row = 0; row < h; ++row) {
    const int y = static_cast<int>(h - 1 - row);  // bottom to top
    for (long x = 0; x < w; ++x, p += 12) {
      f.vx(static_cast<int>(x), y) = detail::float_from_bytes(p, little);
      f.vy(static_cast<int>(x), y) = detail::float_from_bytes(p + 4, little);
      f.vz(static_cast<int>(x), y) = detail::float_from_bytes(p + 8, little);
    }
  }
  return f;
}

/// Writes a scene flow field as a little-endian 3-channel PFM through `output_file`
/// (atomically; `-` is standard output).
inline void write_pfm(const std::filesystem::path& path, const scene_flow_field& f) {
  if (f.empty()) throw invalid_argument("write_pfm: empty flow field for " + path.string());
  static_assert(std::endian::native == std::endian::little, "write_pfm assumes a little-endian host");
  output_file out(path);
  out.write("PF\n" + std::to_string(f.width()) + " " + std::to_string(f.height()) + "\n-1\n");
  std::vector<float> row(static_cast<std::size_t>(f.width()) * 3);
  for (int y = f.height() - 1; y >= 0; --y) {
    for (int x = 0; x < f.width(); ++x) {
      row[3 * x] = f.vx(x, y);
      row[3 * x + 1] = f.vy(x, y);
      row[3 * x + 2] = f.vz(x, y);
    }
    out.write(row.data(), row.size() * 4);
  }
  out.commit();
}

/// Reads a Middlebury .flo file.  Values with |value| >= 1e9 become NaN (unknown).  A header
/// announcing more than `max_pixels` pixels is refused before the data is read.
inline optical_flow_field read_flo(const std::filesystem::path& path, long long max_pixels = default_max_pixels) {
  std::vector<char> bytes = detail::read_prefix(path, 12);
  if (bytes.size() < 12) throw file_error(path, "truncated .flo header");
  if (detail::float_from_bytes(bytes.data(), true) != 202021.25f) throw file_error(path, "not a .flo file (bad magic)");
  std::int32_t w, h;
  std::memcpy(&w, bytes.data() + 4, 4);
  std::memcpy(&h, bytes.data() + 8, 4);
  if (w <= 0 || h <= 0)
    throw file_error(path, "malformed .flo header (size " + std::to_string(w) + "x" + std::to_string(h) + ")");
  check_announced_size(path, ".flo", w, h, max_pixels);
  const std::size_t need = static_cast<std::size_t>(w) * h * 8;
  bytes = detail::read_prefix(path, 12 + need);
  if (bytes.size() - 12 < need)
    throw file_error(path, "truncated .flo: " + std::to_string(bytes.size() - 12) + " data bytes, " +
                               std::to_string(need) + " needed");
  optical_flow_field of{image<float>(w, h), image<float>(w, h)};
  const char* p = bytes.data() + 12;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x, p += 8) {
      float u = detail::float_from_bytes(p, true), v = detail::float_from_bytes(p + 4, true);
      if (!(std::abs(u) < 1e9f) || !(std::abs(v) < 1e9f)) u = v = std::numeric_limits<float>::quiet_NaN();
      of.u(x, y) = u;
      of.v(x, y) = v;
    }
  return of;
}

/// Writes a Middlebury .flo file through `output_file` (atomically; `-` is standard output);
/// NaN is written as 1e10 (unknown).
inline void write_flo(const std::filesystem::path& path, const optical_flow_field& of) {
  if (of.u.empty() || !of.u.same_size(of.v)) throw invalid_argument("write_flo: empty or mismatched planes for " + path.string());
  const float magic = 202021.25f;
  const std::int32_t w = of.u.width(), h = of.u.height();
  std::string bytes(12 + static_cast<std::size_t>(w) * h * 8, '\0');
  std::memcpy(bytes.data(), &magic, 4);
  std::memcpy(bytes.data() + 4, &w, 4);
  std::memcpy(bytes.data() + 8, &h, 4);
  char* p = bytes.data() + 12;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x, p += 8) {
      float uv[2] = {of.u(x, y), of.v(x, y)};
      if (std::isnan(uv[0]) || std::isnan(uv[1])) uv[0] = uv[1] = 1e10f;
      std::memcpy(p, uv, 8);
    }
  write_file(path, bytes);
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_FLOW_IO_HPP
