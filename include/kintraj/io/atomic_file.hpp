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

/// Throws `file_error` naming `path` unless a file can be created there: its folder
/// exists, is a folder and is writable, and `path` is not itself a folder.  Programs
/// call it for every output before the long work, so a bad output path fails at once
/// and leaves nothing behind.
inline void check_output_path(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::exists(dir, ec)) throw file_error(path, "output folder '" + dir.string() + "' does not exist");
  if (!fs::is_directory(dir, ec)) throw file_error(path, "'" + dir.string() + "' is not a folder");
  if (::access(dir.c_str(), W_OK) != 0) throw file_error(path, "output folder '" + dir.string() + "' is not writable");
  if (fs::is_directory(path, ec)) throw file_error(path, "is a folder, expected a file name");
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_ATOMIC_FILE_HPP
