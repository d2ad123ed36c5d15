#ifndef KINTRAJ_IO_CSV_HPP
#define KINTRAJ_IO_CSV_HPP

/// \file
/// Minimal strict CSV helpers for kintraj's own text formats: comma-separated,
/// no quoting, one header line; CRLF and surrounding blanks tolerated.

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "kintraj/core/error.hpp"

namespace kintraj::io::csv {

/// `line` without a trailing '\r' and surrounding spaces/tabs.
inline std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

/// The comma-separated fields of `line`, each trimmed.
inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  line = trim(line);
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

/// Parses a finite double, or "nan"/"" as NaN when `allow_nan`; throws `file_error`
/// with the file, line and column name otherwise.
inline double to_double(std::string_view field, const std::filesystem::path& file, long line, std::string_view column,
                        bool allow_nan = false) {
  if (allow_nan && (field.empty() || field == "nan" || field == "NaN")) return std::nan("");
  double v = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || ptr != field.data() + field.size() || !std::isfinite(v))
    throw file_error(file, line, "column '" + std::string(column) + "': '" + std::string(field) + "' is not a finite number");
  return v;
}

/// Parses an integer; throws `file_error` with the file, line and column name otherwise.
inline long long to_int(std::string_view field, const std::filesystem::path& file, long line, std::string_view column) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || ptr != field.data() + field.size() || field.empty())
    throw file_error(file, line, "column '" + std::string(column) + "': '" + std::string(field) + "' is not an integer");
  return v;
}

}  // namespace kintraj::io::csv

#endif  // KINTRAJ_IO_CSV_HPP
