#include "kintraj/track/track_step.hpp"

#include <cmath>
#include <set>
#include <string_view>

#include <catch2/catch.hpp>

using namespace kintraj::track;

TEST_CASE("every stop reason and verdict has its own name", "[track]") {
  std::set<std::string_view> names;
  for (int r = 0; r <= static_cast<int>(stop_reason::end_of_stream); ++r)
    names.insert(to_string(static_cast<stop_reason>(r)));
  CHECK(names.size() == static_cast<std::size_t>(stop_reason::end_of_stream) + 1);
  CHECK(names.count("unknown") == 0);
  std::set<std::string_view> verdicts;
  for (int v = 0; v <= static_cast<int>(verdict::erratic); ++v) verdicts.insert(to_string(static_cast<verdict>(v)));
  CHECK(verdicts.size() == 4u);
}

TEST_CASE("a default track_step is outside with unknown depth and round trip error", "[track]") {
  const track_step s;
  CHECK_FALSE(s.inside);
  CHECK(std::isnan(s.observed_depth_m));
  CHECK(std::isnan(s.fb_error_m));
}
