#ifndef KINTRAJ_PIPELINE_VIDEO_SOURCE_HPP
#define KINTRAJ_PIPELINE_VIDEO_SOURCE_HPP

/// \file
/// Video -> trajectories providers: how a manifest entry becomes trajectories.
/// Tracks manifests read trajectory CSVs; sequence manifests need a scene-flow +
/// tracker pipeline, plugged in as a `trajectory_provider` (docs/learning.md).

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/detail/hash.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/trajectory_io.hpp"

namespace kintraj::pipeline {

/// FNV-1a 64 of a file's bytes, continuing from `h` (cache keys: input content, not names
/// or dates).
inline std::uint64_t file_hash(const std::filesystem::path& p, std::uint64_t h = detail::fnv1a_offset) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw file_error(p, "cannot open for hashing");
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    h = detail::fnv1a(buf, static_cast<std::size_t>(in.gcount()), h);
  }
  return h;
}

/// Turns one video (a tracks file or a sequence folder) into trajectories.
///   `tracks(path)`       the trajectories of the video at `path`;
///   `content_key(path)`  a string that changes whenever the input or the
///                        provider's own parameters change (the descriptor cache key).
/// A scene-flow + tracker pipeline is one more provider: `tracks` runs flow and
/// tracking over the sequence folder, `content_key` hashes the frames and the
/// flow/tracker parameters.
struct trajectory_provider {
  std::string name;
  std::function<std::vector<trajectory>(const std::filesystem::path&)> tracks;
  std::function<std::string(const std::filesystem::path&)> content_key;
};

/// The provider of `tracks,subject,gesture` manifests: read_trajectories, keyed by the file's bytes.
inline trajectory_provider tracks_file_provider() {
  return {"tracks-csv", [](const std::filesystem::path& p) { return io::read_trajectories(p); },
          [](const std::filesystem::path& p) {
            char b[32];
            std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(file_hash(p)));
            return std::string("tracks-csv:") + b;
          }};
}

/// The provider for a manifest: tracks files, or `sequence_provider` for sequence
/// folders.  Throws `invalid_argument` for a sequence manifest without one.
inline trajectory_provider provider_for(const io::manifest& m, const trajectory_provider* sequence_provider = nullptr) {
  if (m.kind == io::manifest_kind::tracks) return tracks_file_provider();
  if (sequence_provider && sequence_provider->tracks) return *sequence_provider;
  throw invalid_argument("sequence manifests are not yet supported here: no scene-flow + tracker provider is wired "
                         "(convert the sequences to a tracks manifest, or pass a trajectory_provider)");
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_VIDEO_SOURCE_HPP
