#ifndef KINTRAJ_VERSION_HPP
#define KINTRAJ_VERSION_HPP

/// \file
/// kintraj's version, major.minor.patch (semantic versioning).  It must equal
/// `project(kintraj VERSION ...)` in the top CMakeLists.txt: the test `version.matches_cmake`
/// (tests/core/check_version.cmake) fails when they drift.

namespace kintraj {

inline constexpr int version_major = 0;
inline constexpr int version_minor = 1;
inline constexpr int version_patch = 0;
/// "major.minor.patch".
inline constexpr const char* version_string = "0.1.0";

}  // namespace kintraj

#endif  // KINTRAJ_VERSION_HPP
