#ifndef KINTRAJ_IO_ATOMIC_FILE_HPP
#define KINTRAJ_IO_ATOMIC_FILE_HPP

/// \file
/// Atomic file output: write a temporary file beside the target, then rename it,
/// so an interrupted writer never leaves a half-written result under the final name.

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include <unistd.h>

#include "kintraj/core/error.hpp"

namespace kintraj::io {

/// Calls `write(tmp)` with a temporary path in the target's folder that keeps the
/// target's extension (so extension-driven writers such as cv::imwrite work), then
/// renames it onto `path` (atomic on POSIX file systems).  If `write` throws, the
/// temporary is removed and the target is left as it was.
inline void write_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp.replace_filename("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                       std::to_string(counter++) + path.extension().string());
  try {
    write(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw file_error(path, "cannot move the finished file into place: " + ec.message());
  } catch (...) {
    std::error_code ignore;
    std::filesystem::remove(tmp, ignore);
    throw;
  }
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_ATOMIC_FILE_HPP
