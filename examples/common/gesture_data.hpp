#ifndef KINTRAJ_EXAMPLES_COMMON_GESTURE_DATA_HPP
#define KINTRAJ_EXAMPLES_COMMON_GESTURE_DATA_HPP

/// \file
/// The data kintraj_gesture's subcommands work on: the labelled descriptors of a dataset
/// manifest or of an extraction folder (`load`, through pipeline/dataset.hpp), the warnings
/// about them on stderr, and the per-fold table of an evaluation (`report_folds`).  The
/// work is the library's (include/kintraj/pipeline); these are the program's words around it.

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>
#include <kintraj/pipeline/dataset.hpp>
#include <kintraj/pipeline/evaluation.hpp>
#include <kintraj/pipeline/extraction.hpp>

#include "learning_options.hpp"

namespace kintraj::cli::gesture {

/// "a, b, c".
inline std::string joined(const std::vector<std::string>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) list += (i ? ", " : "") + names[i];
  return list;
}

/// Warns on stderr, naming them, about the videos that gave no descriptors
/// (pipeline::without_descriptors); with `strict` it is an error.
inline void check_descriptors(const std::vector<learn::video_features>& videos, const std::vector<std::string>& names, bool strict) {
  const auto empty = pipeline::without_descriptors(videos, names);
  if (empty.empty()) return;
  const std::string msg = std::to_string(empty.size()) + " of " + std::to_string(videos.size()) +
                          " videos gave no descriptors (no accepted tracks): " + joined(empty);
  if (strict) throw error(msg + " (--strict on)");
  std::fprintf(stderr, "kintraj_gesture: warning: %s\n", msg.c_str());
}

/// How the videos of `m` become trajectories: its tracks files, or scene flow + the tracker
/// with `o.tracking` over its sequence folders (refusing another frame rate than the data's).
inline pipeline::trajectory_provider manifest_provider(const options& o, const io::manifest& m) {
  const auto sequences = pipeline::rgbd_sequence_provider(o.tracking, o.seq.options(), o.desc.kin.fps);
  return pipeline::provider_for(m, &sequences);
}

/// Sequence manifests: one line per distinct camera setup of `entries` (io/sequence_setup.hpp),
/// before any work; a folder whose camera is unknown (no camera.yaml, no --camera/--sensor)
/// is an error naming it.
inline void print_sequence_setups(const options& o, const io::manifest& m, const std::vector<io::manifest_entry>& entries) {
  if (m.kind != io::manifest_kind::sequences) return;
  std::vector<std::filesystem::path> folders;
  for (const auto& e : entries) folders.push_back(m.resolve(e));
  for (const auto& s : io::survey_sequences(folders, o.seq.options()).setups)
    std::fprintf(stderr, "kintraj_gesture: %s\n", s.describe().c_str());
}

/// The settings an extraction folder is made with (its settings.txt).
inline std::string extraction_settings(const options& o, const pipeline::trajectory_provider& p) {
  return pipeline::extraction_settings(o.desc, p, o.tracking);
}

/// The labelled descriptors of --dataset (computed, through --cache when given) or of
/// --extracted (read), printing the warnings (pipeline/dataset.hpp); `kind`, when given,
/// receives the manifest's kind (sequences are tracked with `o.tracking`, tracks are not).
inline pipeline::labelled_videos load(const options& o, io::manifest_kind* kind = nullptr) {
  namespace fs = std::filesystem;
  const bool extracted = !o.extracted.empty();
  if (!extracted && o.dataset.empty()) throw invalid_argument("--dataset manifest.csv is required");
  // An extraction folder carries a copy of its manifest: the same checks, no frames read.
  const std::string manifest_path = extracted ? (fs::path(o.extracted) / "manifest.csv").string() : o.dataset;
  if (extracted && !fs::exists(manifest_path))
    throw file_error(o.extracted, "not an extraction folder (no manifest.csv; made by kintraj_gesture extract)");
  const auto m = io::read_manifest(manifest_path, !extracted);
  if (kind) *kind = m.kind;
  const auto provider = manifest_provider(o, m);
  const auto s = pipeline::select_gestures(m, split(o.gestures, ','), manifest_path);
  for (std::size_t i = 0; i < std::min<std::size_t>(s.imbalanced.size(), 5); ++i) {
    const auto& c = s.imbalanced[i];
    std::fprintf(stderr, "kintraj_gesture: warning: %s: gesture '%s' has %d to %d videos per subject (%s: %d); the classes are unbalanced across subjects\n",
                 manifest_path.c_str(), c.gesture.c_str(), c.fewest_videos, c.most_videos, c.fewest.c_str(), c.fewest_videos);
  }
  if (o.command == "eval") pipeline::check_evaluable(s, o.protocol, o.seed, manifest_path);
  if (!extracted) print_sequence_setups(o, m, s.entries);
  std::vector<pipeline::video_outcome> got;
  if (extracted) {
    auto x = pipeline::read_extracted(o.extracted, extraction_settings(o, provider));
    got = pipeline::match_extracted(x, s.entries);
  } else {
    std::optional<pipeline::descriptor_cache> cache;
    if (!o.cache.empty()) cache.emplace(o.cache);
    auto bar = kintraj::detail::progress_bar::on_stderr(s.entries.size(), "videos", "descriptors");
    got = pipeline::describe_entries(m, s.entries, provider, o.desc, cache ? &*cache : nullptr, o.jobs,
                                     [&](std::size_t done, std::size_t) { bar.update(done); });
    bar.finish();
    const auto hits = std::count_if(got.begin(), got.end(), [](const auto& v) { return v.cache_hit; });
    if (cache) std::fprintf(stderr, "cache: %zu of %zu videos reused\n", static_cast<std::size_t>(hits), s.entries.size());
  }
  // Under --strict on a failed video is an error (the run still ends with its report).
  return pipeline::collect(s, std::move(got), o.command == "eval" ? 2 : 1, manifest_path, [&](const std::string& name, const std::string& why) {
    std::fprintf(stderr, "kintraj_gesture: %s%s: left out: %s\n", o.strict ? "" : "warning: ", name.c_str(), why.c_str());
  });
}

/// Prints the per-fold table (pipeline::fold_table) and, with a report folder, writes
/// per_fold.csv.
inline void report_folds(const pipeline::evaluation& e, const std::vector<std::string>& subjects, std::size_t n_videos,
                         const std::string& report_dir) {
  std::size_t pairs = 0;
  for (const auto& f : e.folds) pairs += f.test.size();
  std::printf("\nper fold: trained on -> accuracy on the held-out videos (the report above counts all %zu (fold, video) pairs of %zu videos)\n",
              pairs, n_videos);
  std::printf("%-28s %-20s %7s %8s\n", "trained on", "tested on", "videos", "accuracy");
  const auto rows = pipeline::fold_table(e.outcome, e.folds, subjects);
  for (const auto& r : rows)
    std::printf("%-28s %-20s %7zu %7.1f%%\n", r.trained_on.c_str(), r.tested_on.c_str(), r.videos, 100 * r.accuracy);
  const auto s = pipeline::summarise(e.outcome);
  std::printf("%-28s %-20s %7s %7.1f%%  (min %.1f%%, max %.1f%%)\n", "mean of folds", "", "", 100 * s.mean, 100 * s.min, 100 * s.max);
  if (!report_dir.empty()) io::write_file(std::filesystem::path(report_dir) / "per_fold.csv", pipeline::fold_table_csv(rows));
}

}  // namespace kintraj::cli::gesture

#endif  // KINTRAJ_EXAMPLES_COMMON_GESTURE_DATA_HPP
