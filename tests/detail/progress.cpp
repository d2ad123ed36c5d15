#include "kintraj/detail/progress.hpp"

#include <sstream>
#include <string>

#include <catch2/catch.hpp>

using kintraj::detail::format_progress;
using kintraj::detail::progress_bar;

TEST_CASE("format_progress shows the bar, the rate and the time left", "[detail]") {
  CHECK(format_progress(50, 100, 5.0, "frames", 10) == "[#####.....] 50/100 frames  10.0 frames/s  ETA 0:05");
  CHECK(format_progress(0, 100, 0.0, "frames", 4) == "[....] 0/100 frames  0.0 frames/s");
  CHECK(format_progress(100, 100, 4.0, "frames", 4) == "[####] 100/100 frames  25.0 frames/s  ETA 0:00");
  CHECK(format_progress(1, 7201, 1.0, "f", 2) == "[..] 1/7201 f  1.0 f/s  ETA 2:00:00");
  CHECK(format_progress(30, std::nullopt, 2.0) == "30 frames  15.0 frames/s");
}

TEST_CASE("progress_bar writes nothing when disabled and ends its line once when enabled", "[detail]") {
  std::ostringstream quiet;
  {
    progress_bar bar(10, false, quiet);
    bar.update(3);
    bar.finish();
  }
  CHECK(quiet.str().empty());

  std::ostringstream loud;
  {
    progress_bar bar(10, true, loud, "frames", 0.0);
    bar.update(3);
    bar.update(10);
    bar.finish();
    bar.finish();
  }
  const std::string s = loud.str();
  CHECK(s.front() == '\r');
  CHECK(s.find("10/10 frames") != std::string::npos);
  CHECK(s.find('\n') == s.size() - 1);
}

TEST_CASE("progress lines are self-contained: label, done/total, elapsed and ETA", "[detail]") {
  using kintraj::detail::format_progress_line;
  CHECK(format_progress_line("descriptors", 50, 100, 5.0, "videos") == "descriptors: 50/100 videos, elapsed 0:05, ETA 0:05");
  CHECK(format_progress_line("", 0, 10, 0.0) == "0/10 frames, elapsed 0:00");
  CHECK(format_progress_line("folds", 1, 5, 3725.0, "folds") == "folds: 1/5 folds, elapsed 1:02:05, ETA 4:08:20");
  CHECK(format_progress_line("x", 7, std::nullopt, 61.0, "videos") == "x: 7 videos, elapsed 1:01");
}

TEST_CASE("in a log the progress is plain lines, never carriage returns, and the last one says done", "[detail]") {
  std::ostringstream log;
  {
    progress_bar bar(4, kintraj::detail::progress_style::lines, log, "videos", 0.0, "descriptors");
    for (std::size_t i = 1; i <= 4; ++i) bar.update(i);
    bar.finish();
  }
  const std::string s = log.str();
  CHECK(s.find('\r') == std::string::npos);
  std::istringstream in(s);
  std::string line, last;
  int n = 0;
  while (std::getline(in, line)) {
    CHECK(line.rfind("descriptors: ", 0) == 0);
    last = line;
    ++n;
  }
  CHECK(n == 5);  // every update (interval 0) and the finish
  CHECK(last.find("4/4 videos") != std::string::npos);
  // With the default interval (10 s) a fast run prints its first and its last line only.
  std::ostringstream brief;
  {
    progress_bar bar(100, kintraj::detail::progress_style::lines, brief, "videos", -1, "descriptors");
    for (std::size_t i = 1; i <= 100; ++i) bar.update(i);
  }
  std::istringstream b(brief.str());
  n = 0;
  while (std::getline(b, line)) ++n;
  CHECK(n == 2);
}
