#include "kintraj/core/image.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

using kintraj::image;

TEST_CASE("image owns and deep-copies its pixels", "[core]") {
  image<float> a(4, 3, 1.5f);
  CHECK(a.width() == 4);
  CHECK(a.height() == 3);
  CHECK(a.owns());
  CHECK(a.contiguous());
  image<float> b = a;
  b(2, 1) = 7.f;
  CHECK(a(2, 1) == 1.5f);
  CHECK(b(2, 1) == 7.f);
  image<float> c = std::move(b);
  CHECK(c(2, 1) == 7.f);
  CHECK(b.empty());
}

TEST_CASE("image views alias their memory and honour the stride", "[core]") {
  std::vector<int> buf(5 * 3, 0);
  auto v = image<int>::view(buf.data(), 3, 3, 5);
  v(2, 1) = 9;
  CHECK(buf[1 * 5 + 2] == 9);
  CHECK_FALSE(v.owns());
  auto w = v;  // copying a view copies the reference
  w(0, 0) = 4;
  CHECK(buf[0] == 4);
  auto deep = kintraj::clone(v);
  deep(0, 0) = 5;
  CHECK(buf[0] == 4);
  CHECK(deep.owns());
  CHECK(deep(2, 1) == 9);
}

TEST_CASE("image reshape keeps the storage when it is big enough and never aliases", "[core]") {
  image<float> a(8, 6, 1.f);
  const float* big = a.data();
  a.reshape(4, 3);  // smaller: same storage, new geometry
  CHECK(a.width() == 4);
  CHECK(a.height() == 3);
  CHECK(a.stride() == 4);
  CHECK(a.contiguous());
  CHECK(a.owns());
  CHECK(a.data() == big);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) a(x, y) = static_cast<float>(10 * y + x);
  a.reshape(8, 6);  // back to the old size: still no reallocation
  CHECK(a.data() == big);
  a.reshape(4, 3);
  const image<float> copy = a;  // a copy has exactly the visible pixels
  CHECK(copy.width() == 4);
  CHECK(copy(3, 2) == 23.f);
  CHECK(copy.data() != a.data());
  a.reshape(9, 7);  // larger: grows, every pixel addressable
  CHECK(a.size() == 63);
  a(8, 6) = 5.f;
  CHECK(a(8, 6) == 5.f);
  // A reshaped view becomes an owning image and stops writing through to the viewed memory.
  std::vector<float> buf(6, 2.f);
  auto v = image<float>::view(buf.data(), 3, 2, 3);
  v.reshape(2, 2);
  CHECK(v.owns());
  v(0, 0) = 9.f;
  CHECK(buf[0] == 2.f);
  a.reshape(0, 0);
  CHECK(a.empty());
  CHECK_THROWS_AS(a.reshape(-1, 2), kintraj::invalid_argument);
}

TEST_CASE("image checked access and bad geometry throw", "[core]") {
  image<float> a(2, 2);
  CHECK_THROWS_AS(a.at(2, 0), kintraj::invalid_argument);
  CHECK_THROWS_AS(a.at(-1, 0), kintraj::invalid_argument);
  CHECK_NOTHROW(a.at(1, 1));
  CHECK_THROWS_AS(image<float>(-1, 3), kintraj::invalid_argument);
  float x = 0;
  CHECK_THROWS_AS(image<float>::view(&x, 3, 1, 2), kintraj::invalid_argument);
}

TEMPLATE_TEST_CASE("bilinear sampling reproduces affine functions exactly", "[core]", float, double) {
  image<TestType> img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) img(x, y) = TestType(0.5 + 2.0 * x - 3.0 * y);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0, 6), uy(0, 4);
  for (int i = 0; i < 200; ++i) {
    const double x = ux(rng), y = uy(rng);
    const auto s = kintraj::sample_bilinear(img, x, y);
    REQUIRE(s.has_value());
    CHECK(*s == Approx(0.5 + 2.0 * x - 3.0 * y).epsilon(1e-5).margin(1e-5));
  }
  // Corners and the last row/column are inside; anything beyond is reported outside.
  CHECK(kintraj::sample_bilinear(img, 6.0, 4.0).has_value());
  CHECK_FALSE(kintraj::sample_bilinear(img, 6.0001, 2.0).has_value());
  CHECK_FALSE(kintraj::sample_bilinear(img, -0.0001, 2.0).has_value());
  CHECK_FALSE(kintraj::sample_bilinear(img, 1.0, std::numeric_limits<double>::quiet_NaN()).has_value());
}

TEST_CASE("bilinear sampling propagates NaN only from neighbours with weight", "[core]") {
  image<float> img(3, 3, 1.f);
  img(2, 2) = std::numeric_limits<float>::quiet_NaN();
  CHECK(*kintraj::sample_bilinear(img, 1.0, 1.0) == Approx(1.0));  // exactly on a valid pixel
  CHECK(*kintraj::sample_bilinear(img, 0.5, 0.5) == Approx(1.0));
  CHECK(std::isnan(*kintraj::sample_bilinear(img, 1.5, 1.5)));
}
