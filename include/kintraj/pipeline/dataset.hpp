#ifndef KINTRAJ_PIPELINE_DATASET_HPP
#define KINTRAJ_PIPELINE_DATASET_HPP

/// \file
/// A labelled dataset of descriptors from a manifest, as `kintraj_gesture eval` and `train`
/// build it: the entries of the chosen gestures (`select_gestures`), each video's
/// descriptors computed (`describe_entries`, through a `descriptor_cache` when given) or read
/// from an extraction folder (`match_extracted`), then the videos that gave descriptors with
/// their labels and subjects, the failed ones listed (`collect`).  One bad video is reported,
/// not the end of the run: it is left out, and `collect` refuses only when a class has too
/// few videos left.

#include <algorithm>
#include <climits>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/learn/protocol.hpp"
#include "kintraj/pipeline/descriptor_cache.hpp"
#include "kintraj/pipeline/extraction.hpp"
#include "kintraj/pipeline/feature_spec.hpp"
#include "kintraj/pipeline/video_source.hpp"

namespace kintraj::pipeline {

/// A gesture whose videos are unevenly spread over the subjects (per-subject folds are then
/// biased): from `fewest_videos` (subject `fewest`) to `most_videos` per subject.
struct class_imbalance {
  std::string gesture, fewest;
  int fewest_videos = 0, most_videos = 0;
};

/// The entries of a manifest that take part, and their classes.
struct dataset_selection {
  std::vector<io::manifest_entry> entries;    ///< manifest order
  std::vector<std::string> classes;           ///< sorted distinct gestures of `entries`
  std::vector<class_imbalance> imbalanced;    ///< in `classes` order

  /// The class index of entry `i`'s gesture.
  int label(std::size_t i) const {
    return static_cast<int>(std::lower_bound(classes.begin(), classes.end(), entries[i].gesture) - classes.begin());
  }
};

/// The entries of `m` whose gesture is in `gestures` (empty: all).  Throws `file_error`
/// naming `manifest_path` on a gesture the manifest lacks or fewer than two classes.
inline dataset_selection select_gestures(const io::manifest& m, const std::vector<std::string>& gestures,
                                         const std::filesystem::path& manifest_path) {
  const std::set<std::string> wanted(gestures.begin(), gestures.end());
  const auto all = m.gestures();
  for (const auto& g : wanted)
    if (std::find(all.begin(), all.end(), g) == all.end())
      throw file_error(manifest_path, "--gestures: gesture '" + g + "' is not in the manifest");
  dataset_selection s;
  for (const auto& e : m.entries)
    if (wanted.empty() || wanted.count(e.gesture)) s.entries.push_back(e);
  for (const auto& e : s.entries) s.classes.push_back(e.gesture);
  std::sort(s.classes.begin(), s.classes.end());
  s.classes.erase(std::unique(s.classes.begin(), s.classes.end()), s.classes.end());
  if (s.classes.size() < 2)
    throw file_error(manifest_path, "needs at least two gestures, found " + std::to_string(s.classes.size()));
  std::map<std::string, std::map<std::string, int>> by_subject;  // subject -> gesture -> videos
  for (const auto& e : s.entries) ++by_subject[e.subject][e.gesture];
  for (const auto& g : s.classes) {
    class_imbalance c{g, "", INT_MAX, 0};
    for (const auto& [subject, counts] : by_subject) {
      const auto it = counts.find(g);
      const int n = it == counts.end() ? 0 : it->second;
      if (n < c.fewest_videos) c.fewest_videos = n, c.fewest = subject;
      c.most_videos = std::max(c.most_videos, n);
    }
    if (c.fewest_videos != c.most_videos && by_subject.size() > 1) s.imbalanced.push_back(c);
  }
  return s;
}

/// Checks, before any descriptor, that `s` can be cross-validated by `protocol`: every class
/// has two videos, and the protocol's folds exist (`learn::make_folds` with `seed`).  Throws
/// `file_error` naming `manifest_path` otherwise.
inline void check_evaluable(const dataset_selection& s, const std::string& protocol, unsigned seed,
                            const std::filesystem::path& manifest_path) {
  std::map<std::string, int> per_class;
  for (const auto& e : s.entries) ++per_class[e.gesture];
  for (const auto& [g, n] : per_class)
    if (n < 2) throw file_error(manifest_path, "gesture '" + g + "' has only one video: it cannot be both trained and tested");
  std::vector<int> labels;
  std::vector<std::string> subjects;
  for (std::size_t i = 0; i < s.entries.size(); ++i) {
    labels.push_back(s.label(i));
    subjects.push_back(s.entries[i].subject);
  }
  try {
    (void)learn::make_folds(learn::protocol::parse(protocol), subjects, labels, seed);
  } catch (const invalid_argument& e) {
    throw file_error(manifest_path, e.what());
  }
}

/// One entry's descriptors, or why there are none.
struct video_outcome {
  std::string name;                               ///< the video's path, for messages
  std::optional<learn::video_features> features;  ///< nullopt: failed, see `error`
  std::string error;
  bool cache_hit = false;  ///< read from the descriptor cache
};

/// Every entry's descriptors (`describe_tracks` of `spec` on `provider`'s trajectories),
/// `jobs` videos at a time, each on one thread (`for_each_video`: the same numbers for any
/// `jobs`).  With `cache`, a video is keyed by `provider.content_key` and `spec.key()`, read
/// from the cache when there and stored when computed.  A video that throws a
/// `kintraj::error` is a failed outcome, not the end of the run.  `progress(done, total)`
/// is called under a lock after each video.
inline std::vector<video_outcome> describe_entries(const io::manifest& m, const std::vector<io::manifest_entry>& entries,
                                                   const trajectory_provider& provider, const feature_spec& spec,
                                                   const descriptor_cache* cache, int jobs,
                                                   const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  std::vector<video_outcome> out(entries.size());
  const std::string params = spec.key();
  std::mutex mu;
  std::size_t done = 0;
  for_each_video(entries.size(), jobs, [&](std::size_t i) {
    const auto path = m.resolve(entries[i]);
    video_outcome& v = out[i];
    v.name = path.string();
    try {
      std::string key;
      if (cache) {
        key = provider.content_key(path) + "|" + params;
        v.features = cache->load(key);
        v.cache_hit = v.features.has_value();
      }
      if (!v.features) {
        v.features = describe_tracks(provider.tracks(path), spec);
        if (cache) cache->store(key, *v.features);
      }
    } catch (const kintraj::error& e) {
      v.features.reset();
      v.error = e.what();
    }
    std::lock_guard lock(mu);
    if (progress) progress(++done, entries.size());
  });
  return out;
}

/// The entries' descriptors from an extraction folder's contents `x` (`read_extracted`),
/// matched by the entry's source as the manifest writes it; an entry the extraction failed
/// on or does not hold is a failed outcome.  Moves the descriptors out of `x`.
inline std::vector<video_outcome> match_extracted(extracted_dataset& x, const std::vector<io::manifest_entry>& entries) {
  std::map<std::string, std::size_t> ok, bad;
  for (std::size_t i = 0; i < x.sources.size(); ++i) ok[x.sources[i]] = i;
  for (std::size_t i = 0; i < x.failed.size(); ++i) bad[x.failed[i].video] = i;
  std::vector<video_outcome> out(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string src = entries[i].source.string();
    out[i].name = src;
    if (const auto it = ok.find(src); it != ok.end()) out[i].features = std::move(x.videos[it->second]);
    else if (const auto jt = bad.find(src); jt != bad.end()) out[i].error = "extraction failed: " + x.failed[jt->second].error;
    else out[i].error = "not in the extraction's index";
  }
  return out;
}

/// The videos that gave descriptors, as the classifier and the protocols take them.
struct labelled_videos {
  std::vector<learn::video_features> videos;
  std::vector<int> labels;                                  ///< indices into `classes`
  std::vector<std::string> subjects, classes;
  std::vector<std::string> names;                           ///< the videos' paths, for messages
  std::vector<std::pair<std::string, std::string>> failed;  ///< videos left out: (path, error on one line)
};

/// The outcomes of `s.entries` (same order) gathered: the successful ones with their labels
/// and subjects, the failed ones in `failed` (newlines in the error replaced by blanks).
/// `on_failed(name, error)` is called for each failed video, in entry order, before the check:
/// throws `file_error` naming `manifest_path` when some failed and a class is left with fewer
/// than `min_per_class` videos (2 to train and test, 1 to train).
inline labelled_videos collect(const dataset_selection& s, std::vector<video_outcome> outcomes, int min_per_class,
                               const std::filesystem::path& manifest_path,
                               const std::function<void(const std::string&, const std::string&)>& on_failed = {}) {
  if (outcomes.size() != s.entries.size()) throw invalid_argument("collect: one outcome per entry expected");
  labelled_videos d;
  d.classes = s.classes;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    auto& o = outcomes[i];
    if (!o.features) {
      std::replace(o.error.begin(), o.error.end(), '\n', ' ');
      d.failed.emplace_back(o.name, o.error);
      if (on_failed) on_failed(o.name, o.error);
      continue;
    }
    d.videos.push_back(std::move(*o.features));
    d.labels.push_back(s.label(i));
    d.subjects.push_back(s.entries[i].subject);
    d.names.push_back(o.name);
  }
  if (!d.failed.empty()) {
    std::vector<int> left(d.classes.size(), 0);
    for (const int l : d.labels) ++left[static_cast<std::size_t>(l)];
    for (std::size_t c = 0; c < d.classes.size(); ++c)
      if (left[c] < min_per_class)
        throw file_error(manifest_path, std::to_string(d.failed.size()) + " videos failed; gesture '" + d.classes[c] + "' has " +
                                            std::to_string(left[c]) + " left, too few to " +
                                            (min_per_class >= 2 ? "train and test" : "train"));
  }
  return d;
}

/// The names of the videos that gave no descriptor in any channel (no accepted tracks): a
/// class whose videos all give none would be "recognised" by that absence.
inline std::vector<std::string> without_descriptors(const std::vector<learn::video_features>& videos,
                                                    const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < videos.size(); ++i)
    if (std::all_of(videos[i].channels.begin(), videos[i].channels.end(), [](const auto& c) { return c.rows() == 0; }))
      out.push_back(names[i]);
  return out;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_DATASET_HPP
