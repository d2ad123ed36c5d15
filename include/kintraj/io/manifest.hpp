#ifndef KINTRAJ_IO_MANIFEST_HPP
#define KINTRAJ_IO_MANIFEST_HPP

/// \file
/// Dataset manifests: `manifest.csv` with header `sequence,subject,gesture`
/// (sequence = an RGB-D sequence folder) or `tracks,subject,gesture` (tracks = a
/// trajectory CSV), paths relative to the manifest's folder.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/csv.hpp"

namespace kintraj::io {

/// What the first column of a manifest names.
enum class manifest_kind { sequences, tracks };

/// One labelled video of a dataset.
struct manifest_entry {
  std::filesystem::path source;  ///< as written in the file (relative to the manifest's folder)
  std::string subject;           ///< the person (the unit of leave-one-subject-out)
  std::string gesture;           ///< the class label
};

/// A dataset: its kind, its folder (sources are relative to it) and its videos.
struct manifest {
  manifest_kind kind = manifest_kind::sequences;
  std::filesystem::path root;  ///< folder the sources are relative to
  std::vector<manifest_entry> entries;

  /// The absolute location of an entry's source.
  std::filesystem::path resolve(const manifest_entry& e) const { return e.source.is_absolute() ? e.source : root / e.source; }
  /// Sorted distinct subjects / gestures.
  std::vector<std::string> subjects() const { return distinct(&manifest_entry::subject); }
  std::vector<std::string> gestures() const { return distinct(&manifest_entry::gesture); }

 private:
  std::vector<std::string> distinct(std::string manifest_entry::*m) const {
    std::set<std::string> s;
    for (const auto& e : entries) s.insert(e.*m);
    return {s.begin(), s.end()};
  }
};

/// Reads a manifest.  Throws `file_error` naming the file (and line): missing file,
/// a header other than the two above (unknown or missing columns), wrong field
/// count, empty fields, no entries, and (when `check_sources`) a source that does
/// not exist (a folder for sequences, a file for tracks).
inline manifest read_manifest(const std::filesystem::path& path, bool check_sources = true) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, std::filesystem::exists(path) ? "cannot open" : "file not found");
  std::string line;
  if (!std::getline(in, line)) throw file_error(path, "empty manifest");
  manifest m;
  m.root = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const std::string header(csv::trim(line));
  if (header == "sequence,subject,gesture") m.kind = manifest_kind::sequences;
  else if (header == "tracks,subject,gesture") m.kind = manifest_kind::tracks;
  else
    throw file_error(path, 1, "header must be 'sequence,subject,gesture' or 'tracks,subject,gesture', got '" + header + "'");
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (csv::trim(line).empty()) continue;
    const auto f = csv::split(line);
    if (f.size() != 3) throw file_error(path, n, "expected 3 fields, got " + std::to_string(f.size()));
    for (int i = 0; i < 3; ++i)
      if (f[i].empty()) throw file_error(path, n, "empty field " + std::to_string(i + 1));
    manifest_entry e{std::filesystem::path(std::string(f[0])), std::string(f[1]), std::string(f[2])};
    if (check_sources) {
      const auto where = m.resolve(e);
      const bool ok = m.kind == manifest_kind::sequences ? std::filesystem::is_directory(where)
                                                         : std::filesystem::is_regular_file(where);
      if (!ok)
        throw file_error(path, n, std::string(m.kind == manifest_kind::sequences ? "sequence folder '" : "tracks file '") +
                                      where.string() + "' not found");
    }
    m.entries.push_back(std::move(e));
  }
  if (m.entries.empty()) throw file_error(path, "manifest lists no videos");
  return m;
}

/// Writes a manifest through `output_file` (atomically; `-` is standard output).  Fields must not contain commas or newlines.
inline void write_manifest(const std::filesystem::path& path, const manifest& m) {
  for (const auto& e : m.entries)
    for (const std::string& s : {e.source.string(), e.subject, e.gesture})
      if (s.empty() || s.find_first_of(",\r\n") != std::string::npos)
        throw invalid_argument("write_manifest: field '" + s + "' is empty or holds a comma or newline");
  std::ostringstream out;
  out << (m.kind == manifest_kind::sequences ? "sequence" : "tracks") << ",subject,gesture\n";
  for (const auto& e : m.entries) out << e.source.generic_string() << ',' << e.subject << ',' << e.gesture << '\n';
  write_file(path, out.str());
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_MANIFEST_HPP
