#include "kintraj/core/rgbd_frame.hpp"

#include <limits>
#include <string>

#include <catch2/catch.hpp>

namespace {
kintraj::rgbd_frame make(int w, int h) {
  kintraj::rgbd_frame f;
  f.intensity = kintraj::image<float>(w, h, 0.5f);
  f.depth_m = kintraj::image<float>(w, h, 1.0f);
  return f;
}
}  // namespace

TEST_CASE("a consistent frame validates and counts its depth", "[core]") {
  auto f = make(4, 3);
  f.depth_m(1, 1) = std::numeric_limits<float>::quiet_NaN();
  CHECK_NOTHROW(f.validate());
  CHECK(f.valid_depth_count() == 11);
}

TEST_CASE("frame validation names the broken invariant", "[core]") {
  auto f = make(4, 3);
  f.depth_m = kintraj::image<float>(3, 3, 1.f);
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("4x3") && Catch::Contains("3x3"));
  f = make(4, 3);
  f.depth_m(0, 0) = 0.f;  // zero is not a depth: missing must be NaN
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("depth"));
  f = make(4, 3);
  f.depth_m(0, 0) = std::numeric_limits<float>::infinity();
  CHECK_THROWS_AS(f.validate(), kintraj::invalid_argument);
  f = make(4, 3);
  f.intensity(2, 2) = 1.5f;
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("intensity"));
  f = make(0, 0);
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("empty"));
}

TEST_CASE("frame validation finds each kind of bad pixel anywhere and names it", "[core]") {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  constexpr float inf = std::numeric_limits<float>::infinity();
  // Sizes around the vector widths, so a bad pixel lands in the vector body and in the tail.
  for (const int w : {1, 7, 8, 9, 17, 33}) {
    auto ok = make(w, 3);
    ok.depth_m(w - 1, 2) = nan;  // missing depth is valid
    ok.intensity(0, 1) = 0.f;
    ok.intensity(w - 1, 0) = 1.f;
    CHECK_NOTHROW(ok.validate());
    for (int x = 0; x < w; ++x) {
      const std::string at = "(" + std::to_string(x) + ", 1)";
      for (const float z : {0.f, -0.f, -1.f, inf, -inf}) {
        auto f = make(w, 3);
        f.depth_m(x, 1) = z;
        CHECK_THROWS_WITH(f.validate(), Catch::Contains("depth") && Catch::Contains(at));
      }
      for (const float i : {-0.01f, 1.01f, nan, inf}) {
        auto f = make(w, 3);
        f.intensity(x, 1) = i;
        CHECK_THROWS_WITH(f.validate(), Catch::Contains("intensity") && Catch::Contains(at));
      }
    }
  }
}
