#ifndef KINTRAJ_DETAIL_PROGRESS_HPP
#define KINTRAJ_DETAIL_PROGRESS_HPP

/// \file
/// `progress_bar`: a one-line progress report with rate and ETA for the example
/// programs, drawn only on a terminal so logs and pipes stay quiet.

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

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

/// Redraws `format_progress` in place ('\r') on `out` at most every `min_interval_s`
/// seconds, and once more at `finish()`, which ends the line.  Disabled, it writes nothing.
class progress_bar {
 public:
  progress_bar(std::optional<std::size_t> total, bool enabled, std::ostream& out = std::cerr,
               std::string unit = "frames", double min_interval_s = 0.1)
      : total_(total), enabled_(enabled), out_(&out), unit_(std::move(unit)), min_interval_s_(min_interval_s),
        start_(clock::now()), last_(start_) {}

  /// A bar on std::cerr, enabled when stderr is a terminal.
  static progress_bar on_stderr(std::optional<std::size_t> total, std::string unit = "frames") {
    return progress_bar(total, ::isatty(STDERR_FILENO) == 1, std::cerr, std::move(unit));
  }

  bool enabled() const noexcept { return enabled_; }

  /// Reports `done` items finished.
  void update(std::size_t done) {
    done_ = done;
    if (!enabled_) return;
    const auto now = clock::now();
    if (drawn_ && std::chrono::duration<double>(now - last_).count() < min_interval_s_) return;
    last_ = now;
    draw(now);
  }

  /// Draws the final state and ends the line (once).
  void finish() {
    if (!enabled_ || finished_) return;
    finished_ = true;
    draw(clock::now());
    *out_ << '\n' << std::flush;
  }

  ~progress_bar() {
    if (drawn_) finish();
  }
  progress_bar(const progress_bar&) = delete;
  progress_bar& operator=(const progress_bar&) = delete;
  progress_bar(progress_bar&& o) noexcept
      : total_(o.total_), enabled_(o.enabled_), out_(o.out_), unit_(std::move(o.unit_)),
        min_interval_s_(o.min_interval_s_), start_(o.start_), last_(o.last_), done_(o.done_), drawn_(o.drawn_),
        finished_(o.finished_), width_(o.width_) {
    o.enabled_ = false;
    o.drawn_ = false;
  }
  progress_bar& operator=(progress_bar&&) = delete;

 private:
  using clock = std::chrono::steady_clock;

  void draw(clock::time_point now) {
    std::string line = format_progress(done_, total_, std::chrono::duration<double>(now - start_).count(), unit_);
    const std::size_t len = line.size();
    if (len < width_) line.append(width_ - len, ' ');  // wipe a longer previous line
    width_ = len;
    *out_ << '\r' << line << std::flush;
    drawn_ = true;
  }

  std::optional<std::size_t> total_;
  bool enabled_;
  std::ostream* out_;
  std::string unit_;
  double min_interval_s_;
  clock::time_point start_, last_;
  std::size_t done_ = 0;
  bool drawn_ = false, finished_ = false;
  std::size_t width_ = 0;
};

}  // namespace kintraj::detail

#endif  // KINTRAJ_DETAIL_PROGRESS_HPP
