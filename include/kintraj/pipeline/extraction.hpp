#ifndef KINTRAJ_PIPELINE_EXTRACTION_HPP
#define KINTRAJ_PIPELINE_EXTRACTION_HPP

/// \file
/// Descriptor extraction as its own step, shardable over processes and machines: every
/// video of a manifest becomes `<stem>.npy` (its descriptors, readable with numpy alone)
/// and `<stem>.row` (its line of the index) in one folder, with `settings.txt` and a copy of
/// the manifest (`manifest.csv`), and `index.csv` gathers the rows once every video has one.  docs/formats.md, "Extracted descriptors", is the reference.
/// `read_extracted` reads a folder back as the classifier takes it; `predict_extracted`
/// classifies each of its videos.
///
/// Concurrency contract: shard I of N owns the manifest entries i with i % N == I, and is the
/// only writer of their files, each written atomically (io/atomic_file.hpp).  `settings.txt`
/// and `index.csv` are written only with content every writer agrees on (the same settings;
/// the rows of every video), by rename, so any number of shards running at once into one
/// folder, on one machine or a shared file system, leave the same bytes as one process.
/// A killed shard leaves complete files or none; running it again redoes only what is
/// missing, failed, changed on disk (size or modification time) or made with other settings.

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <Eigen/Core>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/detail/hash.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/csv.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/npy.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/pipeline/video_source.hpp"

namespace kintraj::pipeline {

/// Shard `index` of `count`: the manifest entries i with i % count == index (a fixed,
/// deterministic partition of the manifest's order that balances classes and subjects as
/// the manifest interleaves them).
struct shard_spec {
  std::size_t index = 0;
  std::size_t count = 1;

  bool owns(std::size_t entry) const noexcept { return entry % count == index; }

  /// "I/N" with 0 <= I < N; throws `invalid_argument` naming the text otherwise.
  static shard_spec parse(std::string_view text) {
    const std::size_t slash = text.find('/');
    auto number = [&](std::string_view s, std::size_t& out) {
      const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
      return ec == std::errc() && p == s.data() + s.size() && !s.empty();
    };
    shard_spec s;
    if (slash == std::string_view::npos || !number(text.substr(0, slash), s.index) || !number(text.substr(slash + 1), s.count))
      throw invalid_argument("shard '" + std::string(text) + "': expected I/N, e.g. 0/4");
    if (s.count < 1 || s.index >= s.count)
      throw invalid_argument("shard '" + std::string(text) + "': needs 0 <= I < N (I = " + std::to_string(s.index) +
                             ", N = " + std::to_string(s.count) + ")");
    return s;
  }
};

/// What identifies a video's bytes without reading them: the total size of its file (or of
/// the regular files under its folder) and the newest modification time, nanoseconds.
struct video_stamp {
  std::uintmax_t bytes = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const video_stamp&) const = default;
};

/// The stamp of a file or a sequence folder (kintraj's own temporaries are skipped).
/// Throws `file_error` when the path does not exist.
inline video_stamp stamp_of(const std::filesystem::path& p) {
  namespace fs = std::filesystem;
  std::error_code ec;
  auto add = [](video_stamp& s, const fs::path& f) {
    std::error_code e;
    s.bytes += fs::file_size(f, e);
    const auto t = fs::last_write_time(f, e);
    if (!e)  // as Unix time: the file clock's own epoch is not 1970 (libstdc++: 2174)
      s.mtime_ns = std::max<std::int64_t>(
          s.mtime_ns, std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::file_clock::to_sys(t).time_since_epoch()).count());
  };
  video_stamp s;
  if (fs::is_regular_file(p, ec)) {
    add(s, p);
    return s;
  }
  if (!fs::is_directory(p, ec)) throw file_error(p, "video not found");
  for (fs::recursive_directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && !io::is_temporary_name(it->path().filename().string())) add(s, it->path());
  if (ec) throw file_error(p, "cannot list the video's folder: " + ec.message());
  return s;
}

/// One video's line of the index.
struct index_row {
  std::string video;             ///< the manifest's source, as written there
  std::string subject, gesture;
  video_stamp stamp;
  std::string settings;          ///< the settings' hash (`extraction_folder::settings_hash`)
  std::string file;              ///< the descriptor file, relative to the folder ("" when failed)
  std::size_t tracks = 0, descriptors = 0, channels = 0;
  bool ok = false;               ///< status: ok, or failed with `error`
  std::string error;             ///< one line, commas replaced by ';'

  bool operator==(const index_row&) const = default;
};

/// The index's header line (CSV, no quoting: no field holds a comma).
inline constexpr std::string_view index_header = "video,subject,gesture,bytes,mtime_ns,settings,file,tracks,descriptors,channels,status,error";

/// `row` as one index line (no newline).
inline std::string to_index_line(const index_row& r) {
  std::string e = r.error;
  for (char& c : e)
    if (c == ',') c = ';';
    else if (c == '\n' || c == '\r') c = ' ';
  return r.video + "," + r.subject + "," + r.gesture + "," + std::to_string(r.stamp.bytes) + "," + std::to_string(r.stamp.mtime_ns) +
         "," + r.settings + "," + r.file + "," + std::to_string(r.tracks) + "," + std::to_string(r.descriptors) + "," +
         std::to_string(r.channels) + "," + (r.ok ? "ok" : "failed") + "," + e;
}

/// Parses an index line; throws `file_error` naming `file` and `line` when malformed.
inline index_row parse_index_line(std::string_view text, const std::filesystem::path& file, long line) {
  const auto f = io::csv::split(text);
  if (f.size() != 12) throw file_error(file, line, "expected 12 index fields (" + std::string(index_header) + "), got " + std::to_string(f.size()));
  index_row r;
  r.video = f[0];
  r.subject = f[1];
  r.gesture = f[2];
  auto count = [&](std::string_view s, const char* column) {
    const long long v = io::csv::to_int(s, file, line, column);
    if (v < 0) throw file_error(file, line, std::string(column) + " is negative");
    return v;
  };
  r.stamp.bytes = static_cast<std::uintmax_t>(count(f[3], "bytes"));
  r.stamp.mtime_ns = io::csv::to_int(f[4], file, line, "mtime_ns");
  r.settings = f[5];
  r.file = f[6];
  r.tracks = static_cast<std::size_t>(count(f[7], "tracks"));
  r.descriptors = static_cast<std::size_t>(count(f[8], "descriptors"));
  r.channels = static_cast<std::size_t>(count(f[9], "channels"));
  if (f[10] != "ok" && f[10] != "failed") throw file_error(file, line, "status must be ok or failed, got '" + std::string(f[10]) + "'");
  r.ok = f[10] == "ok";
  r.error = f[11];
  if (r.video.empty() || (r.ok && r.file.empty())) throw file_error(file, line, "a row needs a video, and a descriptor file when ok");
  return r;
}

/// A video's descriptors as one 2-D array for `write_npy`: a row per descriptor, column 0
/// its channel, the descriptor after it.  Channels without descriptors leave no row.
inline Eigen::MatrixXd features_to_array(const learn::video_features& v) {
  Eigen::Index rows = 0, cols = 0;
  for (const auto& c : v.channels) {
    rows += c.rows();
    if (c.rows() > 0) {
      if (cols > 0 && c.cols() != cols) throw invalid_argument("features_to_array: channels differ in descriptor length");
      cols = c.cols();
    }
  }
  Eigen::MatrixXd a(rows, cols + 1);
  Eigen::Index at = 0;
  for (std::size_t k = 0; k < v.channels.size(); ++k) {
    const auto& c = v.channels[k];
    if (c.rows() == 0) continue;
    a.block(at, 0, c.rows(), 1).setConstant(static_cast<double>(k));
    a.block(at, 1, c.rows(), cols) = c;
    at += c.rows();
  }
  return a;
}

/// The inverse of `features_to_array` for a video of `channels` channels; throws
/// `invalid_argument` on a channel column outside [0, channels).
inline learn::video_features features_from_array(const Eigen::MatrixXd& a, std::size_t channels) {
  if (a.cols() < 1) throw invalid_argument("features_from_array: no channel column");
  std::vector<Eigen::Index> n(channels, 0);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const double c = a(i, 0);
    if (!(c >= 0 && c < static_cast<double>(channels) && c == static_cast<double>(static_cast<std::size_t>(c))))
      throw invalid_argument("features_from_array: row " + std::to_string(i) + " names channel " + std::to_string(c) + " of " +
                             std::to_string(channels));
    ++n[static_cast<std::size_t>(c)];
  }
  learn::video_features v;
  for (std::size_t k = 0; k < channels; ++k) v.channels.emplace_back(n[k], a.cols() - 1);
  std::vector<Eigen::Index> at(channels, 0);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const auto k = static_cast<std::size_t>(a(i, 0));
    v.channels[k].row(at[k]++) = a.row(i).tail(a.cols() - 1);
  }
  return v;
}

/// The folder of an extraction: `settings.txt`, per video `<stem>.npy` + `<stem>.row`, and
/// `index.csv`.  Opening it with settings (the descriptor and tracking settings as
/// `key=value` items separated by '|') creates it and its `settings.txt`, or checks that the
/// folder was made with the same settings: a `file_error` lists the keys that differ.
class extraction_folder {
 public:
  extraction_folder(std::filesystem::path dir, const std::string& settings) : dir_(std::move(dir)) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (!fs::is_directory(dir_)) throw file_error(dir_, "cannot create the extraction folder" + (ec ? ": " + ec.message() : ""));
    std::string text;
    for (std::size_t i = 0; i <= settings.size();) {
      const std::size_t bar = std::min(settings.find('|', i), settings.size());
      if (bar > i) text += settings.substr(i, bar - i) + "\n";
      i = bar + 1;
    }
    const fs::path file = dir_ / "settings.txt";
    if (!fs::exists(file)) io::write_file(file, text);
    const std::string there = slurp(file);
    if (there != text) throw file_error(file, "the folder was extracted with other settings: " + differences(there, text));
    hash_ = hex(detail::fnv1a(text.data(), text.size()));
  }

  /// An existing extraction folder, with the settings its settings.txt holds.
  static extraction_folder existing(const std::filesystem::path& dir) {
    const auto file = dir / "settings.txt";
    if (!std::filesystem::exists(file)) throw file_error(dir, "not an extraction folder (no settings.txt)");
    std::istringstream in(slurp(file));
    std::string line, settings;
    while (std::getline(in, line)) settings += (settings.empty() ? "" : "|") + line;
    return extraction_folder(dir, settings);
  }

  const std::filesystem::path& dir() const noexcept { return dir_; }
  /// The 16-hex-digit FNV-1a of settings.txt, stored in every row.
  const std::string& settings_hash() const noexcept { return hash_; }

  /// The file stem of a video: its source with every character outside [A-Za-z0-9._-]
  /// replaced by '_', then '-' and 8 hex digits of the source's hash (distinct sources never
  /// share a stem in practice, and the name still says which video it is).
  static std::string stem(const std::string& video) {
    std::string s;
    for (const char c : video)
      s += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
    if (s.size() > 120) s = s.substr(s.size() - 120);
    return s + "-" + hex(detail::fnv1a(video.data(), video.size())).substr(8);
  }

  /// The row stored for `video`, or nullopt when there is none (or it cannot be read:
  /// then the video is redone).
  std::optional<index_row> row(const std::string& video) const {
    const auto p = dir_ / (stem(video) + ".row");
    std::ifstream in(p, std::ios::binary);
    if (!in) return std::nullopt;
    std::string line;
    std::getline(in, line);
    try {
      auto r = parse_index_line(line, p, 1);
      if (r.video != video) return std::nullopt;
      return r;
    } catch (const error&) {
      return std::nullopt;
    }
  }

  /// Records a video: its descriptors first (when ok), then its row, each atomically.
  void write(index_row r, const learn::video_features* v) {
    r.settings = hash_;
    if (r.ok) {
      if (!v) throw invalid_argument("extraction_folder::write: an ok row needs its descriptors");
      r.file = stem(r.video) + ".npy";
      r.channels = v->channels.size();
      r.descriptors = 0;
      for (const auto& c : v->channels) r.descriptors += static_cast<std::size_t>(c.rows());
      io::write_npy(dir_ / r.file, features_to_array(*v));
    } else {
      r.file.clear();
    }
    io::write_file(dir_ / (stem(r.video) + ".row"), to_index_line(r) + "\n");
  }

  /// The descriptors of an ok row.
  learn::video_features features(const index_row& r) const {
    if (!r.ok) throw invalid_argument("extraction_folder::features: video '" + r.video + "' failed: " + r.error);
    const auto p = dir_ / r.file;
    try {
      return features_from_array(io::read_npy(p), r.channels);
    } catch (const invalid_argument& e) {
      throw file_error(p, e.what());
    }
  }

  /// Writes index.csv (header + one row per manifest entry, in manifest order) when every
  /// entry has a row made with these settings; returns whether it did (or found it current).
  bool write_index_if_complete(const io::manifest& m) const {
    std::string text = std::string(index_header) + "\n";
    for (const auto& e : m.entries) {
      const auto r = row(e.source.string());
      if (!r || r->settings != hash_) return false;
      text += to_index_line(*r) + "\n";
    }
    const auto p = dir_ / "index.csv";
    if (std::filesystem::exists(p) && slurp(p) == text) return true;
    io::write_file(p, text);
    return true;
  }

 private:
  static std::string hex(std::uint64_t h) {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw file_error(p, "cannot open");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // "fps: 30 there, 10 here; codebook: missing there" for the keys whose lines differ.
  static std::string differences(const std::string& there, const std::string& here) {
    auto parse = [](const std::string& t) {
      std::map<std::string, std::string> kv;
      std::istringstream in(t);
      std::string line;
      while (std::getline(in, line)) {
        const auto eq = line.find('=');
        kv[line.substr(0, eq)] = eq == std::string::npos ? "" : line.substr(eq + 1);
      }
      return kv;
    };
    const auto a = parse(there), b = parse(here);
    std::string out;
    auto note = [&](const std::string& k, const std::string& x, const std::string& y) {
      out += (out.empty() ? "" : "; ") + k + ": " + x + " there, " + y + " now";
    };
    for (const auto& [k, v] : a) {
      const auto it = b.find(k);
      if (it == b.end()) note(k, v, "(none)");
      else if (it->second != v) note(k, v, it->second);
    }
    for (const auto& [k, v] : b)
      if (!a.count(k)) note(k, "(none)", v);
    return out.empty() ? "the settings differ" : out;
  }

  std::filesystem::path dir_;
  std::string hash_;
};

/// Calls `f(i)` for every i in [0, n), handed out in increasing order to `jobs` worker
/// threads (at most n), each running OpenMP regions on one thread: videos in parallel, each
/// computed serially, so a video's numbers do not depend on `jobs` nor on the machine's
/// cores, and the caller's OpenMP setting is untouched.  `f` must be safe to call from
/// several threads at once.  The first exception `f` throws is rethrown once every worker
/// has stopped (the others stop taking new items).
template <class F>
void for_each_video(std::size_t n, int jobs, F&& f) {
  if (jobs < 1) throw invalid_argument("for_each_video: jobs must be >= 1");
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mu;
  auto work = [&] {
#if defined(_OPENMP)
    omp_set_num_threads(1);
#endif
    for (std::size_t i; !stop && (i = next++) < n;) {
      try {
        f(i);
      } catch (...) {
        std::lock_guard lock(mu);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(n, 1));
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < workers; ++t) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// What `extract` did for its shard.
struct extraction_summary {
  std::size_t owned = 0;     ///< entries of this shard
  std::size_t computed = 0;  ///< extracted now
  std::size_t reused = 0;    ///< already done with the same settings and stamp
  std::size_t failed = 0;    ///< could not be processed (recorded as failed)
  bool index_written = false;
  std::vector<std::pair<std::string, std::string>> failures;  ///< (video, error)
};

/// Turns a video's trajectories into its descriptors.
using describer = std::function<learn::video_features(const std::vector<trajectory>&)>;

/// Extracts the entries of `m` that `shard` owns into `out`, `jobs` videos at a time (each
/// on one thread, so results do not depend on `jobs` nor on the machine's cores), reusing
/// rows made with the same settings from an unchanged video.  A video that cannot be
/// processed is recorded as failed with its error and the rest go on.  Then writes
/// index.csv if every entry of the manifest is done.  `progress(done, owned)` is called
/// (serialised) after each video.
inline extraction_summary extract(const io::manifest& m, const trajectory_provider& provider, const describer& describe,
                                  extraction_folder& out, shard_spec shard = {}, int jobs = 1,
                                  const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  if (jobs < 1) throw invalid_argument("extract: jobs must be >= 1");
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < m.entries.size(); ++i)
    if (shard.owns(i)) mine.push_back(i);
  extraction_summary s;
  s.owned = mine.size();
  // Every shard writes the same copy of the manifest, so the folder knows its videos.
  io::write_manifest(out.dir() / "manifest.csv", m);
  std::mutex mu;
  std::size_t done = 0;
  for_each_video(mine.size(), jobs, [&](std::size_t k) {
    const auto& e = m.entries[mine[k]];
    const auto path = m.resolve(e);
    index_row r;
    r.video = e.source.string();
    r.subject = e.subject;
    r.gesture = e.gesture;
    bool reused = false, failed = false;
    try {
      r.stamp = stamp_of(path);
      if (const auto old = out.row(e.source.string());
          old && old->ok && old->settings == out.settings_hash() && old->stamp == r.stamp && old->subject == e.subject &&
          old->gesture == e.gesture && std::filesystem::exists(out.dir() / old->file)) {
        reused = true;
      } else {
        const auto tracks = provider.tracks(path);
        r.tracks = tracks.size();
        const learn::video_features v = describe(tracks);
        r.ok = true;
        out.write(r, &v);
      }
    } catch (const std::exception& ex) {
      failed = true;
      r.ok = false;
      r.error = ex.what();
      try {
        out.write(r, nullptr);
      } catch (const std::exception&) {
        // the row cannot be written either (disk full?): the summary still counts it
      }
    }
    std::lock_guard lock(mu);
    s.reused += reused;
    s.computed += !reused && !failed;
    s.failed += failed;
    if (failed) s.failures.emplace_back(e.source.string(), r.error);
    ++done;
    if (progress) progress(done, mine.size());
  });
  std::sort(s.failures.begin(), s.failures.end());
  // The last shards may finish together, each before seeing the other's rows: then whoever
  // looks next (a re-run, `read_extracted`) completes the index from the rows.
  s.index_written = out.write_index_if_complete(m);
  return s;
}

/// An extracted dataset as the classifier takes it.
struct extracted_dataset {
  std::vector<learn::video_features> videos;
  std::vector<std::string> sources, subjects, gestures;
  std::vector<index_row> failed;  ///< rows of videos that could not be processed
};

/// Reads the index.csv of an extraction folder and the descriptors of its ok rows.  With
/// `settings`, the folder must have been made with them (else a `file_error` naming the keys
/// that differ).  Throws `file_error` naming the folder when it has no index.csv yet (a shard
/// still running, or one that never ran).
inline extracted_dataset read_extracted(const std::filesystem::path& dir, const std::optional<std::string>& settings = std::nullopt) {
  const auto p = dir / "index.csv";
  if (!std::filesystem::exists(dir)) throw file_error(dir, "extraction folder not found");
  if (!std::filesystem::exists(p) && std::filesystem::exists(dir / "manifest.csv")) {
    // Every shard done but the last ones finished together: complete the index from the rows.
    const auto m = io::read_manifest(dir / "manifest.csv", false);
    const auto f = extraction_folder::existing(dir);
    if (!f.write_index_if_complete(m)) {
      std::size_t missing = 0;
      for (const auto& e : m.entries) {
        const auto r = f.row(e.source.string());
        missing += !r || r->settings != f.settings_hash();
      }
      throw file_error(dir, "has no index.csv: " + std::to_string(missing) + " of " + std::to_string(m.entries.size()) +
                                " videos are not extracted yet (run the missing shards)");
    }
  }
  std::ifstream in(p, std::ios::binary);
  if (!in) throw file_error(dir, "has no index.csv: the extraction is not complete (run the missing shards)");
  std::optional<extraction_folder> folder;
  if (settings) folder.emplace(dir, *settings);
  std::string line;
  std::getline(in, line);
  if (io::csv::trim(line) != index_header) throw file_error(p, 1, "header must be '" + std::string(index_header) + "'");
  extracted_dataset d;
  long n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (io::csv::trim(line).empty()) continue;
    auto r = parse_index_line(line, p, n);
    if (folder && r.settings != folder->settings_hash())
      throw file_error(p, n, "row of '" + r.video + "' was made with other settings than settings.txt");
    if (!r.ok) {
      d.failed.push_back(std::move(r));
      continue;
    }
    try {
      d.videos.push_back(features_from_array(io::read_npy(dir / r.file), r.channels));
    } catch (const invalid_argument& e) {
      throw file_error(dir / r.file, e.what());
    }
    d.sources.push_back(r.video);
    d.subjects.push_back(r.subject);
    d.gestures.push_back(r.gesture);
  }
  return d;
}

/// What `predict_extracted` found for an extracted dataset.
struct extracted_predictions {
  std::vector<std::string> predicted;  ///< per video of the dataset, in its order: the class name predicted
  std::size_t right = 0;               ///< videos whose predicted class name is their gesture
};

/// The class name `classifier` predicts for every video of `d` (`read_extracted`), in the
/// order of `d.videos`, and how many of them are the video's gesture; `d.failed` is left out.
/// Precondition: `classifier` was trained on descriptors made with the settings of `d`'s folder.
inline extracted_predictions predict_extracted(const learn::bow_classifier& classifier, const extracted_dataset& d) {
  extracted_predictions p;
  p.predicted.reserve(d.videos.size());
  for (std::size_t i = 0; i < d.videos.size(); ++i) {
    p.predicted.push_back(classifier.class_names()[static_cast<std::size_t>(classifier.predict(d.videos[i]).label)]);
    p.right += p.predicted.back() == d.gestures[i];
  }
  return p;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_EXTRACTION_HPP
