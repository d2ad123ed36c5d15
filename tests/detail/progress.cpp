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
