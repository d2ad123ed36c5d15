#ifndef KINTRAJ_IO_MSRC12_HPP
#define KINTRAJ_IO_MSRC12_HPP

/// \file
/// The MSRC-12 Kinect gesture dataset (Fothergill, Mentis, Kohli, Nowozin, CHI 2012):
/// skeleton recordings (`.csv`), action-point annotations (`.tagstream`), and the
/// cutting of one sample of joint trajectories per annotated gesture instance.
///
/// `.csv`: one frame per line, 81 numbers separated by blanks (or commas): the time in
/// microseconds, then 20 joints x (x, y, z, w), x y z in metres in the sensor frame
/// (z = distance from the sensor), Kinect SDK v1 joint order (`joint_names`).  A row
/// whose 80 joint values are all zero has no skeleton.
/// `.tagstream`: header `XQPCTick;Tag`, then `<tick>;<Gn name>` per instance: the
/// instance's action point in ticks of a 49.875 MHz clock, converted to csv time by
/// t_us = (tick * 1000 + 49875 / 2) / 49875 (integer division, `tick_to_us`); the
/// sample is cut around the nearest csv row (`nearest_frame`).

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/core/trajectory.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/trajectory_io.hpp"

namespace kintraj::io::msrc12 {

inline constexpr int joint_count = 20;
inline constexpr int gesture_count = 12;

/// Kinect SDK v1 joint order, as stored in the csv.
inline constexpr std::array<std::string_view, joint_count> joint_names{
    "hip_centre",     "spine",       "shoulder_centre", "head",        "left_shoulder",  "left_elbow",  "left_wrist",
    "left_hand",      "right_shoulder", "right_elbow", "right_wrist",    "right_hand",  "left_hip",       "left_knee",
    "left_ankle",     "left_foot",   "right_hip",       "right_knee",  "right_ankle",    "right_foot"};

/// The upper body: hip centre, spine, shoulder centre, head and both arms (joints 0-11).
inline constexpr std::array<int, 12> upper_body_joints{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};

/// Gesture names; gesture id g (1-12) is `gesture_names[g - 1]`.
inline constexpr std::array<std::string_view, gesture_count> gesture_names{
    "lift outstretched arms", "duck",     "push right", "goggles",     "wind it up",  "shoot",
    "bow",                    "throw",    "had enough", "change weapon", "beat both", "kick"};

/// Action-point ticks to csv microseconds: t_us = (tick * 1000 + 49875 / 2) / 49875
/// (the rounded quotient of tick * 1000 / 49875; README of the shared subset).
/// Precondition: 0 <= tick <= max_tick.
constexpr std::int64_t tick_to_us(std::int64_t tick) noexcept { return (tick * 1000 + 49875 / 2) / 49875; }
/// Largest tick `tick_to_us` converts without overflow.
inline constexpr std::int64_t max_tick = (std::numeric_limits<std::int64_t>::max() - 49875) / 1000;

/// Largest csv time read (that of the largest tick), so time arithmetic cannot overflow.
inline constexpr std::int64_t max_time_us = tick_to_us(max_tick);

/// One csv row.
struct skeleton_frame {
  std::int64_t time_us = 0;
  bool tracked = false;  ///< false: all-zero row, no skeleton
  std::array<Eigen::Vector3d, joint_count> joints;  ///< metres, sensor frame (zero when not tracked)
};

/// A skeleton recording: its rows in file order (frame index = 0-based row).
struct recording {
  std::filesystem::path file;
  std::vector<skeleton_frame> frames;
  /// Rows read as "no skeleton" because a tracked joint lay at z <= 0 (bad_row::skip):
  /// their line numbers, in file order.
  std::vector<long> skipped_lines;

  std::size_t tracked_count() const noexcept {
    return static_cast<std::size_t>(std::count_if(frames.begin(), frames.end(), [](const auto& f) { return f.tracked; }));
  }
};

/// One annotated gesture instance.
struct action_point {
  std::int64_t tick = 0;
  std::int64_t time_us = 0;  ///< tick_to_us(tick)
  int gesture = 0;           ///< 1-12
  std::string tag;           ///< as written, e.g. "G10 Change weapon"
  long line = 0;             ///< in the tagstream
};

/// What a csv file name `P<a>_<b>_<g>[A]_p<s>.csv` says.
struct file_name_info {
  std::string subject;      ///< "p<s>", e.g. "p06"
  int gesture = 0;          ///< <g>, 1-12
  std::string instruction;  ///< "<a>_<b>[A]", the instruction modality
};

namespace detail {
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path, std::filesystem::exists(path) ? "cannot open" : "file not found");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
/// Calls `f(line, number)` for every line of `text` (1-based numbers; '\r' stripped).
template <class F>
void for_each_line(std::string_view text, F&& f) {
  long n = 0;
  while (!text.empty()) {
    const std::size_t e = text.find('\n');
    std::string_view line = text.substr(0, e);
    text = e == std::string_view::npos ? std::string_view() : text.substr(e + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    f(line, ++n);
  }
}
inline bool is_blank(std::string_view s) noexcept {
  return s.find_first_not_of(" \t") == std::string_view::npos;
}
}  // namespace detail

/// What `read_skeleton_csv` does with a row that is well formed but physically impossible
/// (a tracked joint at z <= 0, on or behind the sensor: the published recordings have a few).
enum class bad_row {
  fail,  ///< throw `file_error` naming the file and line
  skip   ///< read the row as "no skeleton" and record its line in `recording::skipped_lines`
};

/// Reads a skeleton csv.  Throws `file_error` naming the file (and line): missing or
/// empty file, a row without 81 numbers, a non-number, a time outside 0-`max_time_us`
/// or that does not increase; a tracked row with a joint at z <= 0 (behind the sensor)
/// throws too with `bad_row::fail` and is read as an untracked row with `bad_row::skip`.
inline recording read_skeleton_csv(const std::filesystem::path& path, bad_row on_bad_row = bad_row::fail) {
  const std::string text = detail::read_text(path);
  recording r;
  r.file = path;
  r.frames.reserve(text.size() / 700 + 1);
  detail::for_each_line(text, [&](std::string_view line, long n) {
    if (detail::is_blank(line)) return;
    skeleton_frame f;
    double v[4 * joint_count];
    const char* p = line.data();
    const char* end = line.data() + line.size();
    auto skip = [&] {
      while (p < end && (*p == ' ' || *p == '\t' || *p == ',')) ++p;
    };
    int count = 0;
    skip();
    auto [q, ec] = std::from_chars(p, end, f.time_us);
    if (ec != std::errc() || (q < end && *q != ' ' && *q != '\t' && *q != ','))
      throw file_error(path, n, "the first field (time, microseconds) is not an integer");
    if (f.time_us < 0 || f.time_us > max_time_us)
      throw file_error(path, n, "time " + std::to_string(f.time_us) + " us is outside 0-" + std::to_string(max_time_us) + " us");
    p = q;
    ++count;
    for (skip(); p < end; skip()) {
      if (count > 4 * joint_count) throw file_error(path, n, "more than 81 fields");
      double x = 0;
      auto [q2, ec2] = std::from_chars(p, end, x);
      if (ec2 != std::errc() || (q2 < end && *q2 != ' ' && *q2 != '\t' && *q2 != ',') || !std::isfinite(x))
        throw file_error(path, n, "field " + std::to_string(count + 1) + " is not a finite number");
      v[count - 1] = x;
      ++count;
      p = q2;
    }
    if (count != 1 + 4 * joint_count)
      throw file_error(path, n, "expected 81 fields (time + 20 joints x 4), got " + std::to_string(count));
    if (!r.frames.empty() && f.time_us <= r.frames.back().time_us)
      throw file_error(path, n, "time " + std::to_string(f.time_us) + " us does not increase on the previous row's");
    f.tracked = std::any_of(v, v + 4 * joint_count, [](double x) { return x != 0.0; });
    for (int j = 0; j < joint_count; ++j) {
      f.joints[j] = {v[4 * j], v[4 * j + 1], v[4 * j + 2]};
      if (f.tracked && !(v[4 * j + 2] > 0)) {
        if (on_bad_row == bad_row::fail)
          throw file_error(path, n, "joint " + std::to_string(j) + " (" + std::string(joint_names[j]) + ") has z = " +
                                        std::to_string(v[4 * j + 2]) + "; a tracked joint lies in front of the sensor (z > 0)");
        f.tracked = false;
        f.joints.fill(Eigen::Vector3d::Zero());
        r.skipped_lines.push_back(n);
        break;
      }
    }
    r.frames.push_back(f);
  });
  if (r.frames.empty()) throw file_error(path, "empty recording (no rows)");
  return r;
}

/// Reads a tagstream.  Throws `file_error` naming the file (and line): missing or
/// empty file, a header other than `XQPCTick;Tag`, a line without `;`, a tick that is
/// not a non-negative integer (or too large), a tag not of the form `G<n> name` with
/// n in 1-12.  A header alone is valid (no instances).
inline std::vector<action_point> read_tagstream(const std::filesystem::path& path) {
  const std::string text = detail::read_text(path);
  std::vector<action_point> out;
  bool header = false;
  detail::for_each_line(text, [&](std::string_view line, long n) {
    if (!header) {
      std::string_view h = line;
      while (!h.empty() && (h.back() == ' ' || h.back() == '\t')) h.remove_suffix(1);
      if (h != "XQPCTick;Tag") throw file_error(path, n, "header must be 'XQPCTick;Tag', got '" + std::string(h) + "'");
      header = true;
      return;
    }
    if (detail::is_blank(line)) return;
    const std::size_t semi = line.find(';');
    if (semi == std::string_view::npos) throw file_error(path, n, "expected '<tick>;<tag>', no ';' found");
    action_point a;
    const std::string_view tick = line.substr(0, semi);
    const auto [q, ec] = std::from_chars(tick.data(), tick.data() + tick.size(), a.tick);
    if (ec != std::errc() || q != tick.data() + tick.size() || tick.empty() || a.tick < 0 || a.tick > max_tick)
      throw file_error(path, n, "tick '" + std::string(tick) + "' is not a non-negative integer in range");
    std::string_view tag = line.substr(semi + 1);
    while (!tag.empty() && (tag.back() == ' ' || tag.back() == '\t')) tag.remove_suffix(1);
    while (!tag.empty() && (tag.front() == ' ' || tag.front() == '\t')) tag.remove_prefix(1);
    int g = 0;
    const auto [q2, ec2] = tag.size() > 1 && tag[0] == 'G' ? std::from_chars(tag.data() + 1, tag.data() + tag.size(), g)
                                                           : std::from_chars_result{tag.data(), std::errc::invalid_argument};
    if (ec2 != std::errc() || g < 1 || g > gesture_count || (q2 != tag.data() + tag.size() && *q2 != ' '))
      throw file_error(path, n, "tag '" + std::string(tag) + "' is not 'G<n> <name>' with n in 1-12");
    a.time_us = tick_to_us(a.tick);
    a.gesture = g;
    a.tag = std::string(tag);
    a.line = n;
    out.push_back(std::move(a));
  });
  if (!header) throw file_error(path, "empty file (expected header 'XQPCTick;Tag')");
  return out;
}

/// Parses `P<a>_<b>_<g>[A]_p<s>` (the stem of a csv or tagstream).  Throws
/// `file_error` naming the file when it does not have that form or g is not 1-12.
inline file_name_info parse_file_name(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  auto bad = [&] {
    return file_error(file, "file name is not MSRC-12's 'P<a>_<b>_<gesture>[A]_p<person>'");
  };
  const std::size_t last = stem.rfind('_');
  if (last == std::string::npos || last + 2 > stem.size() || stem[last + 1] != 'p') throw bad();
  const std::string subject = stem.substr(last + 1);
  if (subject.size() < 2 || subject.find_first_not_of("0123456789", 1) != std::string::npos) throw bad();
  const std::string head = stem.substr(0, last);  // P<a>_<b>_<g>[A]
  const std::size_t g_at = head.rfind('_');
  if (head.size() < 2 || head[0] != 'P' || g_at == std::string::npos) throw bad();
  std::string g = head.substr(g_at + 1);
  const bool a = !g.empty() && g.back() == 'A';
  if (a) g.pop_back();
  int gesture = 0;
  const auto [q, ec] = std::from_chars(g.data(), g.data() + g.size(), gesture);
  if (ec != std::errc() || q != g.data() + g.size() || g.empty()) throw bad();
  if (gesture < 1 || gesture > gesture_count) throw file_error(file, "gesture id " + g + " is not 1-12");
  return {subject, gesture, head.substr(1, g_at - 1) + (a ? "A" : "")};
}

/// The frame whose time is nearest to t_us (the earlier one on a tie).
/// Precondition: `r.frames` not empty, times increasing.
inline std::size_t nearest_frame(const recording& r, std::int64_t t_us) {
  const auto it = std::lower_bound(r.frames.begin(), r.frames.end(), t_us,
                                   [](const skeleton_frame& f, std::int64_t t) { return f.time_us < t; });
  if (it == r.frames.begin()) return 0;
  if (it == r.frames.end()) return r.frames.size() - 1;
  const auto i = static_cast<std::size_t>(it - r.frames.begin());
  return (it->time_us - t_us) < (t_us - (it - 1)->time_us) ? i : i - 1;
}

/// How a sample is cut around an action point.
///
/// Default window 30 frames before and 30 after (61 frames, ~2 s at 30 Hz): MSRC-12's
/// action point marks the gesture's peak pose (arms up, goggles on, deepest duck), and
/// the mean joint speed around it in the shared subset rises from about 1 s before the
/// action point and falls back by about 1 s after, so +-1 s holds the stroke to the
/// peak and the return; instances are a median 3 s apart, so neighbours rarely overlap.
struct cut_options {
  int before = 30;           ///< frames before the action point
  int after = 30;            ///< frames after
  double max_step_s = 0.1;   ///< a longer time step between rows (dropped frames) breaks a track
  int min_frames = 10;       ///< shorter kept runs drop the sample
  std::vector<int> joints{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19};

  /// Throws `invalid_argument` on negative window sides, min_frames < 1, a joint outside 0-19.
  void validate() const {
    if (before < 0 || after < 0) throw invalid_argument("msrc12: window sides must be >= 0 frames");
    if (min_frames < 1) throw invalid_argument("msrc12: min_frames must be >= 1");
    if (!(max_step_s > 0)) throw invalid_argument("msrc12: max_step_s must be > 0");
    if (joints.empty()) throw invalid_argument("msrc12: no joints selected");
    for (int j : joints)
      if (j < 0 || j >= joint_count) throw invalid_argument("msrc12: joint " + std::to_string(j) + " is not 0-19");
  }
};

/// One instance cut from a recording.
struct instance_cut {
  std::size_t action_frame = 0;  ///< the row nearest the action point
  int first_frame = 0;           ///< first row of the kept run
  int frame_count = 0;           ///< rows kept (0 when dropped)
  std::vector<trajectory> tracks;  ///< one per selected joint: id = joint index, start_frame = first_frame
  std::string dropped;             ///< why there is no sample ("" when there is)

  bool ok() const noexcept { return dropped.empty(); }
};

/// Cuts the rows [a - before, a + after] around action frame a (clipped to the
/// recording).  Rows without a skeleton and time steps > max_step_s split the window
/// into runs of consecutive rows; the run holding a is kept (the nearest run when a
/// has no skeleton, the earlier on a tie), the others dropped, so every joint track
/// covers consecutive frames.  A kept run shorter than min_frames (or none) drops
/// the sample, with the reason in `dropped`.
inline instance_cut cut_instance(const recording& r, std::size_t action_frame, const cut_options& o) {
  o.validate();
  instance_cut c;
  c.action_frame = action_frame;
  const long n = static_cast<long>(r.frames.size()), a = static_cast<long>(action_frame);
  if (a >= n) throw invalid_argument("cut_instance: action frame beyond the recording");
  const long lo = std::max(0L, a - o.before), hi = std::min(n - 1, a + o.after);
  const auto max_step_us = static_cast<std::int64_t>(std::llround(o.max_step_s * 1e6));
  // Runs [s, e] of tracked rows with no long time step inside.
  long best_s = -1, best_e = -1, best_dist = std::numeric_limits<long>::max();
  for (long i = lo; i <= hi;) {
    if (!r.frames[i].tracked) {
      ++i;
      continue;
    }
    long e = i;
    while (e + 1 <= hi && r.frames[e + 1].tracked && r.frames[e + 1].time_us - r.frames[e].time_us <= max_step_us) ++e;
    const long dist = a < i ? i - a : (a > e ? a - e : 0);
    if (dist < best_dist) best_s = i, best_e = e, best_dist = dist;
    i = e + 1;
  }
  if (best_s < 0) {
    c.dropped = "no skeleton in frames " + std::to_string(lo) + "-" + std::to_string(hi);
    return c;
  }
  const long len = best_e - best_s + 1;
  if (len < o.min_frames) {
    c.dropped = "only " + std::to_string(len) + " consecutive skeleton frames (" + std::to_string(best_s) + "-" +
                std::to_string(best_e) + "), fewer than " + std::to_string(o.min_frames);
    return c;
  }
  c.first_frame = static_cast<int>(best_s);
  c.frame_count = static_cast<int>(len);
  for (int j : o.joints) {
    trajectory t;
    t.id = j;
    t.start_frame = c.first_frame;
    t.points.reserve(static_cast<std::size_t>(len));
    for (long i = best_s; i <= best_e; ++i) t.points.push_back(r.frames[i].joints[j]);
    c.tracks.push_back(std::move(t));
  }
  return c;
}

/// Options of `convert_dataset`.
struct convert_options {
  cut_options cut;
  /// Convert the good recordings when some are bad (default: write nothing then).
  bool skip_bad = false;
  /// An action point further than this outside the recording's time span is an error.
  double max_outside_s = 0.1;
};

/// What `convert_dataset` did.
struct convert_report {
  std::size_t sequences = 0;      ///< csv + tagstream pairs read without error
  std::size_t action_points = 0;  ///< instances annotated in them
  std::size_t samples = 0;        ///< trajectory files written (or that would be)
  std::set<std::string> subjects;
  std::set<int> gestures;
  std::vector<int> sample_frames;    ///< frames of each sample
  std::vector<std::string> errors;   ///< "file, line N: problem", one per bad file
  std::vector<std::string> dropped;  ///< one line per instance without a sample
  std::vector<std::string> warnings;  ///< one line per recording with skipped rows
  std::size_t skipped_rows = 0;       ///< rows read as "no skeleton" (a tracked joint at z <= 0)
  bool written = false;              ///< outputs and manifest written
};

/// Converts every `<stem>.csv` + `<stem>.tagstream` pair in `data` into one
/// trajectory CSV per instance, `out/<stem>_<k>.csv` (k = the instance's 1-based
/// position in the tagstream, two digits), with one track per selected joint
/// (track_id = joint index, frame = csv row, x y z metres, no pixels), and
/// `out/manifest.csv` (`tracks,subject,gesture`, gesture `G<n>`).
///
/// A csv and a tagstream pair when their names agree but for case (as published:
/// `P2_1_2A_p12.csv` with `p2_1_2A_p12.tagstream`); outputs are named after the csv.  A row
/// with a tracked joint at z <= 0 is read as "no skeleton" (bad_row::skip), counted in
/// `skipped_rows` with one line per recording in `warnings`, and the rest converts.
/// Errors of a file (malformed line, a csv without tagstream or the reverse, two files
/// whose names differ only by case, a bad file name, a tag whose gesture differs from the
/// file name's, an action point outside the recording) are collected in `errors`; unless
/// `skip_bad`, any error means nothing is written.  Throws `file_error` when `data` is not a folder or
/// holds no csv or tagstream at all, and when writing fails.
inline convert_report convert_dataset(const std::filesystem::path& data, const std::filesystem::path& out,
                                      const convert_options& o) {
  namespace fs = std::filesystem;
  o.cut.validate();
  if (!fs::is_directory(data)) throw file_error(data, fs::exists(data) ? "not a folder" : "data folder not found");
  // The published files pair by name without regard to case (P2_1_2A_p12.csv goes with
  // p2_1_2A_p12.tagstream): lower-case stem -> (csv, tagstream).
  const auto lower = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return t;
  };
  std::map<std::string, std::pair<fs::path, fs::path>> stems;
  std::vector<std::string> ambiguous;
  for (const auto& e : fs::directory_iterator(data)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = lower(e.path().extension().string());
    if (ext != ".csv" && ext != ".tagstream") continue;
    auto& [csv, tags] = stems[lower(e.path().stem().string())];
    fs::path& slot = ext == ".csv" ? csv : tags;
    if (!slot.empty())
      ambiguous.push_back((slot < e.path() ? slot : e.path()).string() + ": " +
                          (slot < e.path() ? e.path() : slot).filename().string() + " has the same name but for case");
    else slot = e.path();
  }
  if (stems.empty()) throw file_error(data, "no MSRC-12 .csv or .tagstream files");

  struct pending {
    std::string name;
    std::vector<trajectory> tracks;
  };
  std::vector<pending> samples;
  manifest m;
  m.kind = manifest_kind::tracks;
  convert_report rep;
  std::sort(ambiguous.begin(), ambiguous.end());
  rep.errors = std::move(ambiguous);
  for (const auto& [key, pair] : stems) {
    const auto& [csv, tags] = pair;
    if (tags.empty()) {
      rep.errors.push_back(csv.string() + ": no matching " + csv.stem().string() + ".tagstream");
      continue;
    }
    if (csv.empty()) {
      rep.errors.push_back(tags.string() + ": no matching " + tags.stem().string() + ".csv");
      continue;
    }
    const std::string stem = csv.stem().string();
    try {
      const file_name_info info = parse_file_name(csv);
      const recording rec = read_skeleton_csv(csv, bad_row::skip);
      if (!rec.skipped_lines.empty()) {
        rep.skipped_rows += rec.skipped_lines.size();
        rep.warnings.push_back(csv.string() + ": " + std::to_string(rec.skipped_lines.size()) + " of " +
                               std::to_string(rec.frames.size()) +
                               " rows read as no skeleton (a tracked joint at z <= 0), the first at line " +
                               std::to_string(rec.skipped_lines.front()));
      }
      const std::vector<action_point> points = read_tagstream(tags);
      const auto slack = static_cast<std::int64_t>(o.max_outside_s * 1e6);
      for (const auto& p : points) {
        if (p.gesture != info.gesture)
          throw file_error(tags, p.line, "tag G" + std::to_string(p.gesture) + " but the file name says gesture " +
                                             std::to_string(info.gesture));
        if (p.time_us < rec.frames.front().time_us - slack || p.time_us > rec.frames.back().time_us + slack)
          throw file_error(tags, p.line, "action point at " + std::to_string(p.time_us) + " us lies outside the recording (" +
                                             std::to_string(rec.frames.front().time_us) + "-" +
                                             std::to_string(rec.frames.back().time_us) + " us)");
      }
      std::vector<pending> mine;
      std::vector<manifest_entry> entries;
      std::vector<std::string> dropped;
      std::vector<int> lengths;
      for (std::size_t k = 0; k < points.size(); ++k) {
        const instance_cut c = cut_instance(rec, nearest_frame(rec, points[k].time_us), o.cut);
        char suffix[32];
        std::snprintf(suffix, sizeof suffix, "_%02zu.csv", k + 1);
        if (!c.ok()) {
          dropped.push_back(tags.string() + ", line " + std::to_string(points[k].line) + ": instance " +
                            std::to_string(k + 1) + " (G" + std::to_string(points[k].gesture) + " at frame " +
                            std::to_string(c.action_frame) + ") dropped: " + c.dropped);
          continue;
        }
        mine.push_back({stem + suffix, c.tracks});
        entries.push_back({stem + suffix, info.subject, "G" + std::to_string(points[k].gesture)});
        lengths.push_back(c.frame_count);
      }
      ++rep.sequences;
      rep.action_points += points.size();
      rep.subjects.insert(info.subject);
      rep.gestures.insert(info.gesture);
      rep.dropped.insert(rep.dropped.end(), dropped.begin(), dropped.end());
      rep.sample_frames.insert(rep.sample_frames.end(), lengths.begin(), lengths.end());
      m.entries.insert(m.entries.end(), entries.begin(), entries.end());
      for (auto& s : mine) samples.push_back(std::move(s));
    } catch (const file_error& e) {
      rep.errors.push_back(e.what());
    }
  }
  rep.samples = samples.size();
  if (!rep.errors.empty() && !o.skip_bad) return rep;
  if (samples.empty()) throw file_error(data, "no sample to write (every instance was dropped or every file is bad)");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw file_error(out, "cannot create the output folder: " + ec.message());
  for (const auto& s : samples) write_trajectories(out / s.name, s.tracks);
  write_manifest(out / "manifest.csv", m);
  rep.written = true;
  return rep;
}

}  // namespace kintraj::io::msrc12

#endif  // KINTRAJ_IO_MSRC12_HPP
