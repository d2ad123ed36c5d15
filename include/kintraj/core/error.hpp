#ifndef KINTRAJ_CORE_ERROR_HPP
#define KINTRAJ_CORE_ERROR_HPP

/// \file
/// The exceptions kintraj throws.  Every message says what went wrong and, for
/// files, names the file first ("path: problem"), so a tool can print `what()`
/// as its one-line diagnostic.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace kintraj {

/// Base of every exception kintraj throws.
class error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A precondition on an argument does not hold (wrong size, NaN parameter, ...).
class invalid_argument : public error {
 public:
  using error::error;
};

/// A file could not be read or written, or its content is malformed.
/// `what()` is "<path>: <problem>" (with ", line N" when the line is known).
class file_error : public error {
 public:
  file_error(const std::filesystem::path& path, const std::string& problem)
      : error(path.string() + ": " + problem), path_(path) {}
  file_error(const std::filesystem::path& path, long line, const std::string& problem)
      : error(path.string() + ", line " + std::to_string(line) + ": " + problem),
        path_(path),
        line_(line) {}

  /// The file the problem is about.
  const std::filesystem::path& path() const noexcept { return path_; }
  /// The 1-based line of a text file, or 0 when not applicable.
  long line() const noexcept { return line_; }

 private:
  std::filesystem::path path_;
  long line_ = 0;
};

}  // namespace kintraj

#endif  // KINTRAJ_CORE_ERROR_HPP
