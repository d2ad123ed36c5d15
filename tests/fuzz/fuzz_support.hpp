#ifndef KINTRAJ_TESTS_FUZZ_FUZZ_SUPPORT_HPP
#define KINTRAJ_TESTS_FUZZ_FUZZ_SUPPORT_HPP

// Helpers of the libFuzzer harnesses: a private scratch folder per process, the
// fuzz input written to a file there (the readers take paths), and the rule that a
// harness lets through every exception except kintraj::error, so libFuzzer reports
// anything else (std::bad_alloc, std::out_of_range, ...) as a crash.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "kintraj/core/error.hpp"

namespace kintraj::fuzz {

/// A scratch folder private to this process, removed at exit.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("KINTRAJ_FUZZ_TMP");
    std::filesystem::path d = (base && *base) ? std::filesystem::path(base) : std::filesystem::temp_directory_path();
    d /= "kintraj-fuzz-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes `bytes` to `path` (replacing it) and returns the path.
inline const std::filesystem::path& put(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Writes the fuzz input to `scratch()/name`.
inline std::filesystem::path put_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  return put(scratch() / name, std::string_view(reinterpret_cast<const char*>(data), size));
}

/// Splits `data` at the first occurrence of `sep` (the separator dropped): the way a
/// harness turns one input into two files.  No separator: everything in `first`.
struct two_parts {
  std::string_view first, second;
};
inline two_parts split_input(const std::uint8_t* data, std::size_t size, std::string_view sep) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t at = all.find(sep);
  if (at == std::string_view::npos) return {all, {}};
  return {all.substr(0, at), all.substr(at + sep.size())};
}

/// Fails the run loudly (libFuzzer records the input) when a property the
/// harness checks does not hold.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz property violated: %s\n", what);
    std::abort();
  }
}

/// `f()`, where a kintraj::error is a property violation (e.g. re-reading what a
/// writer wrote must succeed).
template <class F>
decltype(auto) must(const char* what, F&& f) {
  try {
    return f();
  } catch (const kintraj::error& e) {
    std::fprintf(stderr, "fuzz property violated: %s: %s\n", what, e.what());
    std::abort();
  }
}

/// Runs `f`; kintraj::error is the expected outcome of bad input, everything else escapes.
template <class F>
int expect_only_kintraj_errors(F&& f) {
  try {
    f();
  } catch (const kintraj::error&) {
  }
  return 0;
}

}  // namespace kintraj::fuzz

#endif  // KINTRAJ_TESTS_FUZZ_FUZZ_SUPPORT_HPP
