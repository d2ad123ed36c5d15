#ifndef KINTRAJ_IO_NPY_HPP
#define KINTRAJ_IO_NPY_HPP

/// \file
/// NumPy's `.npy` format (version 1.0) for 2-D float64 arrays, so descriptors can be read
/// in Python with `numpy.load` alone: the magic "\x93NUMPY", version bytes 1 0, a
/// little-endian u16 header length, the header, a Python dict literal
/// `{'descr': '<f8', 'fortran_order': False, 'shape': (R, C), }` padded with spaces and ended
/// by '\n' so the data starts at a multiple of 64 bytes, then R x C little-endian doubles in
/// row-major (C) order.  `read_npy` reads exactly what `write_npy` writes (and NumPy writes
/// for a C-ordered 2-D float64 array); anything else is a `file_error` naming the file.

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/io/atomic_file.hpp"

namespace kintraj::io {

static_assert(std::endian::native == std::endian::little, "kintraj's .npy writer assumes a little-endian host");

/// The bytes of `m` as a .npy file (header + row-major float64 data).
inline std::string encode_npy(const Eigen::MatrixXd& m) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(m.rows()) + ", " +
                       std::to_string(m.cols()) + "), }";
  const std::size_t preamble = 10;  // magic (6) + version (2) + header length (2)
  std::size_t total = preamble + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  out += header;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = m;
  out.append(reinterpret_cast<const char*>(r.data()), static_cast<std::size_t>(r.size()) * sizeof(double));
  return out;
}

/// Writes `m` as a .npy file through the output layer (atomically).
inline void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& m) { write_file(path, encode_npy(m)); }

/// Reads a 2-D float64 .npy file as written by `write_npy`.  Throws `file_error` naming the
/// file when it is missing, not .npy, of another dtype, order or rank, or its size disagrees
/// with the shape its header announces (checked before anything is allocated).
inline Eigen::MatrixXd read_npy(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, std::filesystem::exists(path) ? "cannot open" : "file not found");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (bytes.size() < 10 || std::memcmp(bytes.data(), "\x93NUMPY", 6) != 0) throw file_error(path, "not a .npy file (no \\x93NUMPY magic)");
  if (bytes[6] != 1 || bytes[7] != 0) throw file_error(path, ".npy version " + std::to_string(int(bytes[6])) + "." + std::to_string(int(bytes[7])) + " (only 1.0 is read)");
  const std::size_t len = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
  if (bytes.size() < 10 + len) throw file_error(path, "truncated .npy header");
  const std::string_view h(bytes.data() + 10, len);
  if (h.find("'descr': '<f8'") == std::string_view::npos) throw file_error(path, ".npy dtype is not little-endian float64 ('<f8')");
  if (h.find("'fortran_order': False") == std::string_view::npos) throw file_error(path, ".npy array is not in C (row-major) order");
  const std::size_t s = h.find("'shape': (");
  if (s == std::string_view::npos) throw file_error(path, ".npy header has no shape");
  long long dims[2] = {-1, -1};
  std::size_t at = s + 10;
  for (int d = 0; d < 2; ++d) {
    while (at < h.size() && h[at] == ' ') ++at;
    long long v = 0;
    std::size_t digits = 0;
    while (at < h.size() && h[at] >= '0' && h[at] <= '9' && digits < 12) v = v * 10 + (h[at++] - '0'), ++digits;
    if (digits == 0) throw file_error(path, ".npy shape is not (rows, columns)");
    dims[d] = v;
    while (at < h.size() && h[at] == ' ') ++at;
    if (d == 0 && (at >= h.size() || h[at++] != ',')) throw file_error(path, ".npy shape is not (rows, columns)");
  }
  if (at >= h.size() || h[at] != ')') throw file_error(path, ".npy shape is not 2-D (rows, columns)");
  // The data size must be what the shape announces; compared by division, so an absurd
  // shape cannot overflow into a match nor ask for memory.
  const auto data_bytes = static_cast<long long>(bytes.size() - 10 - len);
  const bool fits = dims[1] == 0 || dims[0] == 0 ? data_bytes == 0
                                                 : data_bytes % (8 * dims[1]) == 0 && data_bytes / (8 * dims[1]) == dims[0];
  if (!fits)
    throw file_error(path, ".npy data is " + std::to_string(data_bytes) + " bytes, not what the shape (" +
                               std::to_string(dims[0]) + ", " + std::to_string(dims[1]) + ") needs");
  const long long n = dims[0] * dims[1];
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r(dims[0], dims[1]);
  if (n > 0) std::memcpy(r.data(), bytes.data() + 10 + len, static_cast<std::size_t>(n) * 8);
  return r;
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_NPY_HPP
