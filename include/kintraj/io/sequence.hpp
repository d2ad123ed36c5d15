#ifndef KINTRAJ_IO_SEQUENCE_HPP
#define KINTRAJ_IO_SEQUENCE_HPP

/// \file
/// RGB-D sequences on disk: a lazy reader for three layouts and a writer for the
/// folder layout.  docs/formats.md describes the layouts.
///
///  - folders:   `<dir>/rgb/*.png` and `<dir>/depth/*.png` with the same stems,
///               ordered naturally (digit runs by value, so 2.png < 10.png);
///               timestamps i / fps (fps from camera.yaml).
///  - tum:       the TUM RGB-D benchmark layout: `<dir>/rgb.txt`, `<dir>/depth.txt`
///               with `timestamp filename` lines and `#` comments; colour and depth
///               associated by nearest timestamp (see `associate_by_time`).
///  - file_list: an explicit list of (colour, depth) file pairs.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <utility>
#include <vector>

#include "kintraj/core/camera.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/core/frame_source.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/opencv/convert.hpp"

namespace kintraj::io {

/// How a sequence is stored on disk.
enum class sequence_layout { automatic, folders, tum, file_list };

/// The layout's name as used in messages and docs.
inline const char* to_string(sequence_layout l) noexcept {
  switch (l) {
    case sequence_layout::automatic: return "automatic";
    case sequence_layout::folders: return "folders";
    case sequence_layout::tum: return "tum";
    case sequence_layout::file_list: return "file_list";
  }
  return "?";
}

/// The two files of one frame and its time (seconds; NaN = derive from the frame rate).
struct frame_files {
  std::filesystem::path colour;
  std::filesystem::path depth;
  double timestamp_s = std::numeric_limits<double>::quiet_NaN();
};

/// How to open a sequence.  Camera and frame rate are never guessed silently: see
/// `rgbd_sequence` for the order in which they are looked for.
struct sequence_options {
  sequence_layout layout = sequence_layout::automatic;
  /// A camera (intrinsics and depth scale) used in place of any camera.yaml; the frame rate then
  /// comes from the options, TUM timestamps or the sensor.  Not with `camera_file`.
  std::optional<pinhole_camera<double>> camera = std::nullopt;
  /// A camera file (camera.yaml format, any name: `--camera FILE`) used in place of the one the
  /// folder search would find, read with `read_camera_file` and handled as a found one: its
  /// `fps` is the sequence's own rate, `camera_file()` returns it, `camera_source()` says
  /// "camera.yaml <path> (given)".  A file that cannot be read is a `camera_setup_error`
  /// naming it.  Setting both `camera` and `camera_file` is an `invalid_argument` (no silent
  /// choice between two cameras).
  std::optional<std::filesystem::path> camera_file = std::nullopt;
  /// A named sensor (`sensor_model_named`: kinect-v1, kinect-v2, tum) whose defaults,
  /// scaled to the frame size, serve when no camera.yaml is found.
  std::optional<std::string> sensor = std::nullopt;
  /// Overrides the frame rate (frames per second) of camera.yaml or the sensor; the
  /// folder and file-list layouts put frame i at i / fps.
  std::optional<double> fps = std::nullopt;
  /// The frame rate (frames per second) of a sequence that states none: no `fps` in its
  /// camera.yaml (or no camera.yaml) and no TUM timestamps.  The sequence's own record wins;
  /// this wins over the sensor's nominal rate and the assumed 30 (a dataset of folders without
  /// camera.yaml recorded at 10 fps).
  std::optional<double> sensor_fps = std::nullopt;
  /// TUM association tolerance, seconds (TUM's associate.py uses 0.02).
  double max_time_difference_s = 0.02;
};

/// The camera of a sequence folder cannot be set up: no camera.yaml and no camera or sensor
/// given, a sensor whose aspect ratio is not the frames', or a principal point outside the
/// frames.  A `file_error` naming the folder (or its first frame); programs that open many
/// folders treat it as a setting to fix before any work (`survey_sequences`), not as one bad
/// video.
class camera_setup_error : public file_error {
 public:
  using file_error::file_error;
  /// The error `e` (its file, line and message) as a camera setup error: a camera file given
  /// that cannot be read.
  explicit camera_setup_error(const file_error& e) : file_error(e) {}
};

/// (first index, second index) pairs matched by `associate_by_time`.
using time_matches = std::vector<std::pair<std::size_t, std::size_t>>;

/// Associates two lists of timestamps (seconds) one to one by proximity, the way
/// TUM's associate.py does: every pair with |a_i - b_j| < max_difference is a
/// candidate; candidates are taken in increasing |a_i - b_j| (ties by i, then j),
/// skipping any whose a_i or b_j is already used.  Returns the pairs sorted by i.
/// Preconditions: both lists sorted increasingly.
inline time_matches associate_by_time(const std::vector<double>& a, const std::vector<double>& b, double max_difference) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  std::size_t lo = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    while (lo < b.size() && b[lo] <= a[i] - max_difference) ++lo;
    for (std::size_t j = lo; j < b.size() && b[j] < a[i] + max_difference; ++j)
      candidates.emplace_back(std::abs(a[i] - b[j]), i, j);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  time_matches out;
  for (const auto& [d, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = 1;
    out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace detail {

/// Natural order of file names: runs of digits compare by value, the rest by character.
inline bool natural_less(std::string_view a, std::string_view b) noexcept {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string_view ra = a.substr(i, ie - i), rb = b.substr(j, je - j);
      while (ra.size() > 1 && ra.front() == '0') ra.remove_prefix(1);
      while (rb.size() > 1 && rb.front() == '0') rb.remove_prefix(1);
      if (ra.size() != rb.size()) return ra.size() < rb.size();
      if (ra != rb) return ra < rb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return a.size() - i < b.size() - j;
  return a < b;  // equal by value ("01" vs "1"): fall back to plain order
}

inline bool is_png_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string name = p.filename().string();
  return ext == ".png" && !name.empty() && name.front() != '.';  // hidden files (e.g. atomic-write temporaries) skipped
}

/// The PNG files of a folder in natural order of their stems.
inline std::vector<std::filesystem::path> list_pngs(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && is_png_name(it->path())) out.push_back(it->path());
  if (ec) throw file_error(dir, "cannot list folder: " + ec.message());
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
    return natural_less(x.stem().string(), y.stem().string());
  });
  return out;
}

struct timed_file {
  double t;
  std::filesystem::path file;
};

/// Reads a TUM `rgb.txt` / `depth.txt`: `timestamp filename` lines, `#` comments,
/// filenames relative to `root`; timestamps strictly increasing.
inline std::vector<timed_file> read_tum_list(const std::filesystem::path& list, const std::filesystem::path& root) {
  std::ifstream in(list, std::ios::binary);
  if (!in) throw file_error(list, std::filesystem::exists(list) ? "cannot open" : "file not found");
  std::vector<timed_file> out;
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::string_view s = line;
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    if (s.empty() || s.front() == '#') continue;
    std::vector<std::string_view> fields;
    for (std::size_t i = 0; i < s.size();) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
      std::size_t e = i;
      while (e < s.size() && s[e] != ' ' && s[e] != '\t') ++e;
      if (e > i) fields.push_back(s.substr(i, e - i));
      i = e;
    }
    if (fields.size() != 2)
      throw file_error(list, n, "expected 'timestamp filename', got " + std::to_string(fields.size()) + " fields");
    double t = 0;
    const auto [ptr, ec] = std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), t);
    if (ec != std::errc() || ptr != fields[0].data() + fields[0].size() || !std::isfinite(t) || t < 0)
      throw file_error(list, n, "timestamp '" + std::string(fields[0]) + "' is not a non-negative number of seconds");
    if (!out.empty() && !(t > out.back().t))
      throw file_error(list, n, "timestamp " + std::string(fields[0]) + " does not increase on the previous line's");
    const std::filesystem::path file = root / std::string(fields[1]);
    if (!std::filesystem::is_regular_file(file))
      throw file_error(list, n, "image '" + file.string() + "' not found");
    out.push_back({t, file});
  }
  if (out.empty()) throw file_error(list, "lists no images");
  return out;
}

}  // namespace detail

/// Pairs consecutive paths as (colour, depth) frames: {c0, d0, c1, d1, ...}.
/// Throws `invalid_argument` on an odd count.
inline std::vector<frame_files> frame_files_from_pairs(const std::vector<std::filesystem::path>& paths) {
  if (paths.size() % 2 != 0)
    throw invalid_argument("frame list: " + std::to_string(paths.size()) +
                           " files given; need a colour and a depth file per frame");
  std::vector<frame_files> out;
  for (std::size_t i = 0; i < paths.size(); i += 2) out.push_back({paths[i], paths[i + 1]});
  return out;
}

/// A lazily read RGB-D sequence: the constructor lists and checks the files;
/// frames are decoded only by `frame(i)` / `next()`, so long sequences never sit
/// in memory.  Models `SizedFrameSource`.
///
/// Camera: `options.camera` if given, else the camera file `options.camera_file` if given
/// (read as a found camera.yaml is, frame rate included), else the nearest camera.yaml in the
/// folder or any folder above it (`find_camera_file`), else the named `options.sensor` scaled
/// to the frame size, else, for the TUM layout only, TUM's documented defaults (depth in
/// 1/5000 m); anything else is a `file_error` asking for one of them (a folder of PNGs
/// says nothing about its depth units, and a wrong guess puts the scene 5 times too far).
/// The camera's principal point must lie inside the first frame (intrinsics for another
/// image size are refused).  The folder of a file list is the folder of its first colour file.
///
/// Frame rate: `options.fps`, else camera.yaml's `fps` (the given camera file's or the one
/// found), else the TUM lists' timestamps (frames / duration), else `options.sensor_fps`, else
/// the sensor's, else 30 (`fps_source()` then says it was assumed).
/// `setup()` describes both in one line for programs to print.
///
/// A camera that cannot be set up is a `camera_setup_error` (a `file_error`).  Errors are
/// `file_error`s naming the file: a missing folder or file, a folder that
/// is no known layout, no frames, a colour image without a depth image of the same
/// stem (or the reverse), malformed TUM list lines (with line number), no colour
/// image with a depth image within the tolerance, undecodable or 8-bit depth
/// images, and images whose size differs from the first frame read.
/// Not thread-safe: `frame` records the first size it sees.
class rgbd_sequence {
 public:
  /// Opens a folder in the layout `options.layout` (detected when `automatic`:
  /// rgb.txt/depth.txt means TUM, else rgb/ and depth/ folders).
  explicit rgbd_sequence(const std::filesystem::path& folder, const sequence_options& options = {})
      : folder_(folder), options_(options) {
    check_options();
    if (!std::filesystem::exists(folder_)) throw file_error(folder_, "sequence folder not found");
    if (!std::filesystem::is_directory(folder_)) throw file_error(folder_, "not a folder");
    layout_ = options.layout == sequence_layout::automatic ? detect(folder_) : options.layout;
    if (layout_ == sequence_layout::folders) open_folders();
    else if (layout_ == sequence_layout::tum) open_tum();
    else throw invalid_argument("rgbd_sequence: the file_list layout is opened from a list of frame_files");
    set_camera();
  }

  /// An explicit list of frames (layout file_list).  Timestamps are the given ones,
  /// or i / fps when all are NaN.
  explicit rgbd_sequence(std::vector<frame_files> frames, const sequence_options& options = {})
      : options_(options), layout_(sequence_layout::file_list), files_(std::move(frames)) {
    check_options();
    if (files_.empty()) throw invalid_argument("rgbd_sequence: empty frame list (no frames)");
    folder_ = files_.front().colour.parent_path();
    if (folder_.empty()) folder_ = ".";
    const bool timed = !std::isnan(files_.front().timestamp_s);
    for (std::size_t i = 0; i < files_.size(); ++i) {
      for (const auto* p : {&files_[i].colour, &files_[i].depth})
        if (!std::filesystem::is_regular_file(*p)) throw file_error(*p, "file not found");
      if (std::isnan(files_[i].timestamp_s) == timed)
        throw invalid_argument("rgbd_sequence: timestamps given for some frames of the list but not others");
      if (timed && i > 0 && files_[i].timestamp_s < files_[i - 1].timestamp_s)
        throw file_error(files_[i].colour, "timestamp decreases on the previous frame's");
    }
    timed_ = timed;
    set_camera();
  }

  /// Number of frames.
  std::size_t size() const noexcept { return files_.size(); }
  sequence_layout layout() const noexcept { return layout_; }
  const std::filesystem::path& folder() const noexcept { return folder_; }
  const pinhole_camera<double>& camera() const noexcept { return camera_; }
  /// The camera.yaml used (`options.camera_file`, or the one found), or nullopt when the camera
  /// came from the caller (`options.camera`) or a sensor model.
  const std::optional<std::filesystem::path>& camera_file() const noexcept { return camera_file_; }
  /// Width and height of the first frame, pixels, as its file header announces them.
  std::pair<int, int> frame_size() const noexcept { return size_; }
  /// Frames per second (see the class comment for where it comes from).
  double fps() const noexcept { return fps_; }
  /// Where the camera came from: "given" (`options.camera`), "camera.yaml <path> (given)"
  /// (`options.camera_file`), "camera.yaml <path>" (found), "sensor <name>" or "TUM defaults".
  const std::string& camera_source() const noexcept { return camera_source_; }
  /// Where the frame rate came from: "given", "camera.yaml", "timestamps", "sensor fps
  /// given" (`options.sensor_fps`), "sensor <name>" or "assumed[: camera.yaml has no fps]"
  /// (30).  A camera.yaml or timestamps that win over another `sensor_fps` say so:
  /// "camera.yaml, not the sensor fps given (10)".
  const std::string& fps_source() const noexcept { return fps_source_; }
  /// One line for programs to print: frames, size, intrinsics, depth scale, frame rate and
  /// where each came from.
  std::string setup() const {
    char b[320];
    std::snprintf(b, sizeof b, "%zu frames of %dx%d; camera fx %.6g fy %.6g cx %.6g cy %.6g, depth %.6g units/m (%s); %.6g fps (%s)",
                  files_.size(), size_.first, size_.second, camera_.fx, camera_.fy, camera_.cx, camera_.cy,
                  camera_.depth_scale, camera_source_.c_str(), fps_, fps_source_.c_str());
    return b;
  }
  /// The files and time of frame i (throws `invalid_argument` when i >= size()).
  const frame_files& files(std::size_t i) const {
    check_index(i);
    return files_[i];
  }
  /// Seconds: from the TUM lists, else i / fps (or the file list's own).
  double timestamp(std::size_t i) const { return files(i).timestamp_s; }
  /// TUM only: colour images with no depth image within the tolerance; skipped, as
  /// associate.py skips them.
  const std::vector<std::filesystem::path>& unmatched_colour() const noexcept { return unmatched_; }

  /// Reads frame i from disk.
  rgbd_frame frame(std::size_t i) const {
    const frame_files& ff = files(i);
    rgbd_frame f = read_rgbd_frame(ff.colour, ff.depth, camera_);
    f.timestamp_s = ff.timestamp_s;
    if (!first_size_) first_size_ = {f.width(), f.height(), ff.colour};
    else if (f.width() != std::get<0>(*first_size_) || f.height() != std::get<1>(*first_size_))
      throw file_error(ff.colour, "image is " + std::to_string(f.width()) + "x" + std::to_string(f.height()) +
                                      " but " + std::get<2>(*first_size_).string() + " is " +
                                      std::to_string(std::get<0>(*first_size_)) + "x" +
                                      std::to_string(std::get<1>(*first_size_)) + " (frames differ in size)");
    return f;
  }

  /// Streaming: the frame at the cursor (then advances), or nullopt after the last.
  std::optional<rgbd_frame> next() {
    if (cursor_ >= files_.size()) return std::nullopt;
    return frame(cursor_++);
  }
  /// Index of the frame `next()` returns.
  std::size_t position() const noexcept { return cursor_; }
  /// Moves the cursor (i <= size()).
  void seek(std::size_t i) {
    if (i > files_.size()) throw invalid_argument("rgbd_sequence::seek: " + std::to_string(i) + " > size " + std::to_string(files_.size()));
    cursor_ = i;
  }

  /// Throws `file_error` naming the sequence when it has fewer than n frames
  /// (e.g. n = 2 for scene flow, which needs a pair); `purpose` ends the message.
  void require_frames(std::size_t n, const std::string& purpose) const {
    if (files_.size() < n)
      throw file_error(folder_, "has " + std::to_string(files_.size()) + " frame" + (files_.size() == 1 ? "" : "s") +
                                    " but " + purpose + " needs at least " + std::to_string(n));
  }

 private:
  void check_options() const {
    if (options_.camera && options_.camera_file)
      throw invalid_argument("rgbd_sequence: camera and camera_file both given (" + options_.camera_file->string() +
                             "); give one, not both");
    if (options_.fps && !(*options_.fps > 0 && std::isfinite(*options_.fps)))
      throw invalid_argument("rgbd_sequence: fps must be finite and > 0");
    if (options_.sensor_fps && !(*options_.sensor_fps > 0 && std::isfinite(*options_.sensor_fps)))
      throw invalid_argument("rgbd_sequence: sensor_fps must be finite and > 0");
    if (options_.sensor) (void)sensor_model_named(*options_.sensor);
    if (!(options_.max_time_difference_s > 0 && std::isfinite(options_.max_time_difference_s)))
      throw invalid_argument("rgbd_sequence: max_time_difference_s must be finite and > 0");
  }
  void check_index(std::size_t i) const {
    if (i >= files_.size())
      throw invalid_argument("rgbd_sequence: frame " + std::to_string(i) + " of a " + std::to_string(files_.size()) +
                             "-frame sequence");
  }

  static sequence_layout detect(const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    if (fs::exists(dir / "rgb.txt") || fs::exists(dir / "depth.txt")) return sequence_layout::tum;
    if (fs::is_directory(dir / "rgb") || fs::is_directory(dir / "depth")) return sequence_layout::folders;
    throw file_error(dir, "not an RGB-D sequence: expected rgb/ and depth/ folders, or TUM rgb.txt and depth.txt");
  }

  void open_folders() {
    namespace fs = std::filesystem;
    const fs::path rgb = folder_ / "rgb", depth = folder_ / "depth";
    for (const auto& d : {rgb, depth})
      if (!fs::is_directory(d)) throw file_error(d, "folder not found (the folder layout needs rgb/ and depth/)");
    const auto cs = detail::list_pngs(rgb), ds = detail::list_pngs(depth);
    std::size_t i = 0, j = 0;
    while (i < cs.size() || j < ds.size()) {
      const std::string ci = i < cs.size() ? cs[i].stem().string() : std::string();
      const std::string dj = j < ds.size() ? ds[j].stem().string() : std::string();
      if (i < cs.size() && j < ds.size() && ci == dj) {
        files_.push_back({cs[i], ds[j]});
        ++i;
        ++j;
      } else if (j >= ds.size() || (i < cs.size() && detail::natural_less(ci, dj))) {
        throw file_error(cs[i], "colour image has no depth image of the same name in " + depth.string());
      } else {
        throw file_error(ds[j], "depth image has no colour image of the same name in " + rgb.string());
      }
    }
    if (files_.empty()) throw file_error(folder_, "empty sequence: no PNG frames in rgb/ and depth/");
  }

  void open_tum() {
    const auto rgb_list = folder_ / "rgb.txt", depth_list = folder_ / "depth.txt";
    const auto cs = detail::read_tum_list(rgb_list, folder_);
    const auto ds = detail::read_tum_list(depth_list, folder_);
    std::vector<double> ct, dt;
    for (const auto& c : cs) ct.push_back(c.t);
    for (const auto& d : ds) dt.push_back(d.t);
    const auto matches = associate_by_time(ct, dt, options_.max_time_difference_s);
    if (matches.empty())
      throw file_error(rgb_list, "no colour image has a depth image (" + depth_list.string() + ") within " +
                                     std::to_string(options_.max_time_difference_s * 1000) + " ms");
    std::vector<char> matched(cs.size(), 0);
    for (const auto& [i, j] : matches) {
      files_.push_back({cs[i].file, ds[j].file, cs[i].t});
      matched[i] = 1;
    }
    timed_ = true;
    for (std::size_t i = 0; i < cs.size(); ++i)
      if (!matched[i]) unmatched_.push_back(cs[i].file);
  }

  // Camera and frame rate, in the order of the class comment; then the untimed layouts'
  // timestamps i / fps.
  void set_camera() {
    namespace fs = std::filesystem;
    const fs::path first = files_.front().colour;
    const auto announced = detail::image_file_size(first);
    size_ = {static_cast<int>(announced.first), static_cast<int>(announced.second)};
    std::optional<double> file_fps;
    const sensor_model* sensor = options_.sensor ? &sensor_model_named(*options_.sensor) : nullptr;
    if (options_.camera) {
      options_.camera->validate();
      camera_ = *options_.camera;
      camera_source_ = "given";
    } else if (const auto p = options_.camera_file ? options_.camera_file : find_camera_file(folder_)) {
      camera_file_contents c;
      try {
        c = read_camera_file(*p);
      } catch (const file_error& e) {
        // A file given is a setting to fix before any work; a folder's own is one bad folder.
        if (options_.camera_file) throw camera_setup_error(e);
        throw;
      }
      camera_ = c.camera;
      file_fps = c.fps;
      camera_file_ = *p;
      camera_source_ = "camera.yaml " + p->string() + (options_.camera_file ? " (given)" : "");
    } else if (sensor) {
      try {
        camera_ = sensor->camera_for(size_.first, size_.second);
      } catch (const invalid_argument& e) {
        throw camera_setup_error(folder_, e.what());
      }
      camera_source_ = "sensor " + std::string(sensor->name);
    } else if (layout_ == sequence_layout::tum) {
      sensor = &sensor_model_named("tum");
      camera_ = sensor->camera_for(size_.first, size_.second);
      camera_source_ = "TUM defaults";
    } else {
      throw camera_setup_error(folder_, "no camera.yaml in this folder or any folder above it, so the depth units and intrinsics "
                                "are unknown; give a camera file or intrinsics and depth scale, or name the sensor (" +
                                    sensor_model_names() + ")");
    }
    if (!(camera_.cx >= -0.5 && camera_.cx <= size_.first - 0.5 && camera_.cy >= -0.5 && camera_.cy <= size_.second - 0.5)) {
      char b[200];
      std::snprintf(b, sizeof b, "the camera's principal point (%.6g, %.6g) lies outside the %dx%d frames: intrinsics for another image size? (%s)",
                    camera_.cx, camera_.cy, size_.first, size_.second, camera_source_.c_str());
      throw camera_setup_error(first, b);
    }
    if (options_.fps) {
      fps_ = *options_.fps;
      fps_source_ = "given";
    } else if (file_fps) {
      fps_ = *file_fps;
      fps_source_ = "camera.yaml" + sensor_fps_unused(fps_);
    } else if (timed_ && files_.size() >= 2 && files_.back().timestamp_s > files_.front().timestamp_s) {
      fps_ = static_cast<double>(files_.size() - 1) / (files_.back().timestamp_s - files_.front().timestamp_s);
      fps_source_ = "timestamps" + sensor_fps_unused(fps_);
    } else if (options_.sensor_fps) {
      fps_ = *options_.sensor_fps;
      fps_source_ = "sensor fps given";
    } else if (sensor) {
      fps_ = sensor->fps;
      fps_source_ = "sensor " + std::string(sensor->name);
    } else {
      fps_ = 30;
      fps_source_ = camera_file_ ? "assumed: camera.yaml has no fps" : "assumed";
    }
    if (!timed_)
      for (std::size_t i = 0; i < files_.size(); ++i) files_[i].timestamp_s = static_cast<double>(i) / fps_;
  }

  // ", not the sensor fps given (F)" when a `sensor_fps` other than the sequence's own rate
  // `fps` was given, else "".
  std::string sensor_fps_unused(double fps) const {
    if (!options_.sensor_fps || *options_.sensor_fps == fps) return {};
    char b[64];
    std::snprintf(b, sizeof b, ", not the sensor fps given (%.6g)", *options_.sensor_fps);
    return b;
  }

  std::filesystem::path folder_;
  sequence_options options_;
  sequence_layout layout_ = sequence_layout::folders;
  std::vector<frame_files> files_;
  std::vector<std::filesystem::path> unmatched_;
  pinhole_camera<double> camera_;
  std::optional<std::filesystem::path> camera_file_;
  std::string camera_source_, fps_source_;
  double fps_ = 30;
  bool timed_ = false;
  std::pair<int, int> size_{0, 0};
  std::size_t cursor_ = 0;
  mutable std::optional<std::tuple<int, int, std::filesystem::path>> first_size_;
};

static_assert(SizedFrameSource<rgbd_sequence>);

/// Writes frames one at a time in the folder layout: `<folder>/rgb/NNNNNN.png`
/// (8-bit colour), `<folder>/depth/NNNNNN.png` (16-bit, camera.depth_scale units,
/// 0 = missing), `<folder>/camera.yaml` with the frame rate; every file written
/// atomically.  Timestamps are not stored (the folder layout reads them back as i / fps).
///
/// Refuses a folder whose rgb/ or depth/ already holds PNGs (never mixes two
/// recordings); `append` rejects a frame that breaks the frame-source laws
/// (invalid, another size than the first frame, another camera than the writer's).
class sequence_writer {
 public:
  sequence_writer(const std::filesystem::path& folder, const pinhole_camera<double>& camera, double fps = 30)
      : folder_(folder), camera_(camera) {
    namespace fs = std::filesystem;
    camera_.validate();
    std::error_code ec;
    for (const char* sub : {"rgb", "depth"}) {
      fs::create_directories(folder_ / sub, ec);
      if (ec) throw file_error(folder_ / sub, "cannot create folder: " + ec.message());
      if (!detail::list_pngs(folder_ / sub).empty())
        throw file_error(folder_ / sub, "already holds frames; refusing to mix two sequences");
    }
    write_camera(folder_ / "camera.yaml", camera_, fps);
  }

  /// Writes `f` as the next frame.
  void append(const rgbd_frame& f) {
    f.validate();
    if (!(f.camera == camera_))
      throw invalid_argument("sequence_writer: frame " + std::to_string(count_) + " has another camera than the sequence");
    if (count_ > 0 && (f.width() != width_ || f.height() != height_))
      throw invalid_argument("sequence_writer: frame " + std::to_string(count_) + " is " + std::to_string(f.width()) +
                             "x" + std::to_string(f.height()) + " but the sequence is " + std::to_string(width_) +
                             "x" + std::to_string(height_));
    width_ = f.width();
    height_ = f.height();
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", count_);
    const cv::Mat colour = colour_to_mat_bgr(f), depth = depth_to_mat16(f.depth_m, camera_.depth_scale);
    write_image_file(folder_ / "rgb" / name, colour);
    write_image_file(folder_ / "depth" / name, depth);
    ++count_;
  }

  /// Frames written so far.
  std::size_t size() const noexcept { return count_; }
  const std::filesystem::path& folder() const noexcept { return folder_; }

 private:
  std::filesystem::path folder_;
  pinhole_camera<double> camera_;
  std::size_t count_ = 0;
  int width_ = 0, height_ = 0;
};

/// Drains `source` into a new folder-layout sequence (camera of the first frame, `fps`
/// frames per second); returns the number of frames written.  Throws `invalid_argument`
/// when the source yields no frame.
template <FrameSource S>
std::size_t write_sequence(const std::filesystem::path& folder, S& source, double fps = 30) {
  std::optional<rgbd_frame> f = source.next();
  if (!f) throw invalid_argument("write_sequence: the source yielded no frames for " + folder.string());
  sequence_writer w(folder, f->camera, fps);
  for (; f; f = source.next()) w.append(*f);
  return w.size();
}

/// Writes `frames` as a new folder-layout sequence at `fps`; returns the number written.
inline std::size_t write_sequence(const std::filesystem::path& folder, const std::vector<rgbd_frame>& frames, double fps = 30) {
  if (frames.empty()) throw invalid_argument("write_sequence: no frames for " + folder.string());
  sequence_writer w(folder, frames.front().camera, fps);
  for (const auto& f : frames) w.append(f);
  return w.size();
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_SEQUENCE_HPP
