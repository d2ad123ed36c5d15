#include "kintraj/track/surface_depth.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

using kintraj::image;
using kintraj::track::surface_depth;

TEST_CASE("surface_depth is bilinear interpolation on a smooth surface", "[track]") {
  image<float> d(8, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) d(x, y) = 2.0f + 0.01f * x - 0.005f * y;  // affine: bilinear is exact
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 7), v(0, 5);
  for (int i = 0; i < 100; ++i) {
    const double x = u(rng), y = v(rng);
    CHECK(surface_depth(d, x, y) == Approx(2.0 + 0.01 * x - 0.005 * y).epsilon(1e-6));
  }
}

TEST_CASE("surface_depth reads the side of a depth edge its nearest pixel sees, never a blend", "[track]") {
  image<float> d(4, 2, 2.5f);
  for (int y = 0; y < 2; ++y) d(0, y) = d(1, y) = 1.5f;  // foreground x <= 1, background x >= 2
  for (const double x : {1.0, 1.1, 1.3, 1.49}) CHECK(surface_depth(d, x, 0.5) == Approx(1.5));
  for (const double x : {1.51, 1.7, 1.9, 2.0}) CHECK(surface_depth(d, x, 0.5) == Approx(2.5));
}

TEST_CASE("surface_depth is NaN on a hole, outside, and at non-finite positions", "[track]") {
  image<float> d(4, 4, 1.0f);
  d(2, 2) = std::numeric_limits<float>::quiet_NaN();
  CHECK(std::isnan(surface_depth(d, 2.2, 1.8)));
  CHECK(surface_depth(d, 1.4, 1.6) == Approx(1.0));  // a NaN neighbour, but not the nearest
  CHECK(std::isnan(surface_depth(d, -0.1, 1.0)));
  CHECK(std::isnan(surface_depth(d, 1.0, 3.1)));
  CHECK(std::isnan(surface_depth(d, std::nan(""), 1.0)));
}
