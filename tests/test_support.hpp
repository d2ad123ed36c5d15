#ifndef KINTRAJ_TESTS_TEST_SUPPORT_HPP
#define KINTRAJ_TESTS_TEST_SUPPORT_HPP

// Helpers shared by the tests: the shared data folder, temporary folders, whole files.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>

#include <catch2/catch.hpp>

namespace kintraj::testing_support {

/// The shared public data folder: $KINTRAJ_DATA_DIR if set, else the folder
/// configured at build time; nullopt when it does not exist.
inline std::optional<std::filesystem::path> data_dir() {
  if (const char* env = std::getenv("KINTRAJ_DATA_DIR"); env && *env) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
  const std::filesystem::path p = KINTRAJ_TEST_DATA_DIR;
  if (!p.empty() && std::filesystem::is_directory(p)) return p;
  return std::nullopt;
}

/// `data_dir() / sub` when it exists, else nullopt (after a WARN saying the test is skipped).
inline std::optional<std::filesystem::path> data_path(const std::string& sub) {
  auto d = data_dir();
  if (d && std::filesystem::exists(*d / sub)) return *d / sub;
  WARN("SKIPPED: shared data '" << sub << "' not found (set KINTRAJ_DATA_DIR)");
  return std::nullopt;
}

/// A fresh empty temporary folder, removed when the object dies.
class temp_dir {
 public:
  temp_dir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("kintraj-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~temp_dir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
  const std::filesystem::path& path() const noexcept { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes `s` to `p` as it is (binary), replacing the file.
inline void write_text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

/// The whole content of `p` (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace kintraj::testing_support

#endif
