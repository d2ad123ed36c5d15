#ifndef KINTRAJ_DETAIL_PROGRESS_HPP
#define KINTRAJ_DETAIL_PROGRESS_HPP

/// \file
/// `progress_bar`: the one progress report of the programs, with rate and ETA: a bar
/// redrawn in place on a terminal, plain periodic lines ("done/total, elapsed, ETA") in a
/// log or under a scheduler, so a long run is never silent.

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include <cstdlib>

#include <unistd.h>

namespace kintraj::detail {

/// "[#####.....] 50/100 frames  12.3 frames/s  ETA 0:04" (or, without a known total,
/// "50 frames  12.3 frames/s").  `elapsed_s` is the time spent on `done` items; the rate is
/// done / elapsed_s and the ETA (total - done) / rate, as m:ss (or h:mm:ss).
inline std::string format_progress(std::size_t done, std::optional<std::size_t> total, double elapsed_s,
                                   std::string_view unit = "frames", int bar_width = 24) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  char rate_text[32];
  std::snprintf(rate_text, sizeof rate_text, "%.1f", rate);
  std::string out;
  if (total && *total > 0) {
    const std::size_t shown = done < *total ? done : *total;
    const int filled = static_cast<int>(static_cast<double>(bar_width) * static_cast<double>(shown) / static_cast<double>(*total));
    out += '[';
    out.append(static_cast<std::size_t>(filled), '#');
    out.append(static_cast<std::size_t>(bar_width - filled), '.');
    out += "] ";
    out += std::to_string(done) + "/" + std::to_string(*total);
  } else {
    out += std::to_string(done);
  }
  out += " ";
  out += unit;
  out += "  ";
  out += rate_text;
  out += " ";
  out += unit;
  out += "/s";
  if (total && rate > 0 && done <= *total) {
    const long eta = std::lround(static_cast<double>(*total - done) / rate);
    char eta_text[32];
    if (eta >= 3600) std::snprintf(eta_text, sizeof eta_text, "%ld:%02ld:%02ld", eta / 3600, eta / 60 % 60, eta % 60);
    else std::snprintf(eta_text, sizeof eta_text, "%ld:%02ld", eta / 60, eta % 60);
    out += "  ETA ";
    out += eta_text;
  }
  return out;
}

/// m:ss, or h:mm:ss from an hour on.
inline std::string format_duration(double seconds) {
  const long s = seconds > 0 ? std::lround(seconds) : 0;
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
  return b;
}

/// "descriptors: 50/100 videos, elapsed 0:05, ETA 0:05" (without a total: "descriptors: 50
/// videos, elapsed 0:05"): one self-contained line for logs, ETA = elapsed (total - done) / done.
inline std::string format_progress_line(std::string_view label, std::size_t done, std::optional<std::size_t> total,
                                        double elapsed_s, std::string_view unit = "frames") {
  std::string out(label);
  if (!out.empty()) out += ": ";
  out += std::to_string(done);
  if (total) out += "/" + std::to_string(*total);
  out += " ";
  out += unit;
  out += ", elapsed " + format_duration(elapsed_s);
  if (total && done > 0 && done <= *total)
    out += ", ETA " + format_duration(elapsed_s * static_cast<double>(*total - done) / static_cast<double>(done));
  return out;
}

/// How progress is shown: not at all, a bar redrawn in place, or periodic lines.
enum class progress_style { off, bar, lines };

/// The style for standard error: `KINTRAJ_PROGRESS` (off, bar, lines) when set, else a bar on
/// a terminal and lines otherwise.
inline progress_style stderr_progress_style() {
  if (const char* e = std::getenv("KINTRAJ_PROGRESS")) {
    const std::string_view v(e);
    if (v == "off") return progress_style::off;
    if (v == "bar") return progress_style::bar;
    if (v == "lines") return progress_style::lines;
  }
  return ::isatty(STDERR_FILENO) == 1 ? progress_style::bar : progress_style::lines;
}

/// Shows progress on `out` in `style`: the bar (`format_progress`) redrawn in place ('\r')
/// at most every `min_interval_s` seconds and once more at `finish()`, which ends the line;
/// or lines (`format_progress_line`) at the first update, then at most every
/// `min_interval_s` seconds, and at `finish()`.  Off, it writes nothing.
class progress_bar {
 public:
  progress_bar(std::optional<std::size_t> total, progress_style style, std::ostream& out = std::cerr,
               std::string unit = "frames", double min_interval_s = -1, std::string label = {})
      : total_(total), style_(style), out_(&out), unit_(std::move(unit)),
        min_interval_s_(min_interval_s >= 0 ? min_interval_s : style == progress_style::lines ? 10.0 : 0.1),
        label_(std::move(label)), start_(clock::now()), last_(start_) {}
  /// `enabled` = a bar, else off.
  progress_bar(std::optional<std::size_t> total, bool enabled, std::ostream& out = std::cerr,
               std::string unit = "frames", double min_interval_s = 0.1)
      : progress_bar(total, enabled ? progress_style::bar : progress_style::off, out, std::move(unit), min_interval_s) {}

  /// Progress on std::cerr in `stderr_progress_style()`; `label` names the stage in lines.
  static progress_bar on_stderr(std::optional<std::size_t> total, std::string unit = "frames", std::string label = {}) {
    return progress_bar(total, stderr_progress_style(), std::cerr, std::move(unit), -1, std::move(label));
  }

  bool enabled() const noexcept { return style_ != progress_style::off; }
  progress_style style() const noexcept { return style_; }

  /// Reports `done` items finished.
  void update(std::size_t done) {
    done_ = done;
    if (style_ == progress_style::off) return;
    const auto now = clock::now();
    if (drawn_ && std::chrono::duration<double>(now - last_).count() < min_interval_s_) return;
    last_ = now;
    draw(now);
  }

  /// Draws the final state and ends the line (once).
  void finish() {
    if (style_ == progress_style::off || finished_) return;
    finished_ = true;
    draw(clock::now());
    if (style_ == progress_style::bar) *out_ << '\n' << std::flush;
  }

  ~progress_bar() {
    if (drawn_) finish();
  }
  progress_bar(const progress_bar&) = delete;
  progress_bar& operator=(const progress_bar&) = delete;
  progress_bar(progress_bar&& o) noexcept
      : total_(o.total_), style_(o.style_), out_(o.out_), unit_(std::move(o.unit_)),
        min_interval_s_(o.min_interval_s_), label_(std::move(o.label_)), start_(o.start_), last_(o.last_), done_(o.done_),
        drawn_(o.drawn_), finished_(o.finished_), width_(o.width_) {
    o.style_ = progress_style::off;
    o.drawn_ = false;
  }
  progress_bar& operator=(progress_bar&&) = delete;

 private:
  using clock = std::chrono::steady_clock;

  void draw(clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (style_ == progress_style::lines) {
      *out_ << format_progress_line(label_, done_, total_, elapsed, unit_) << '\n' << std::flush;
      drawn_ = true;
      return;
    }
    std::string line = format_progress(done_, total_, elapsed, unit_);
    if (!label_.empty()) line = label_ + " " + line;
    const std::size_t len = line.size();
    if (len < width_) line.append(width_ - len, ' ');  // wipe a longer previous line
    width_ = len;
    *out_ << '\r' << line << std::flush;
    drawn_ = true;
  }

  std::optional<std::size_t> total_;
  progress_style style_;
  std::ostream* out_;
  std::string unit_;
  double min_interval_s_;
  std::string label_;
  clock::time_point start_, last_;
  std::size_t done_ = 0;
  bool drawn_ = false, finished_ = false;
  std::size_t width_ = 0;
};

}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_PROGRESS_HPP
