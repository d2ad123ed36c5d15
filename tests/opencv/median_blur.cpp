#include "kintraj/opencv/median_blur.hpp"

#include <cstring>
#include <random>

#include <catch2/catch.hpp>

namespace {
kintraj::image<float> random_image(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  kintraj::image<float> img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img(x, y) = u(rng);
  return img;
}
}  // namespace

TEST_CASE("median_blur equals one cv::medianBlur over the whole image, bit for bit", "[opencv]") {
  static_assert(80L * 60 >= kintraj::detail::omp_min_pixels && 80L * 60 < kintraj::detail::omp_min_pixels_light);
  // Sizes above omp_min_pixels_light, between it and omp_min_pixels (banded for ksize 5
  // only), below both; odd heights, bands of a few rows.
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{257, 131}, std::pair{640, 61}, std::pair{80, 60},
                             std::pair{97, 53}, std::pair{40, 30}, std::pair{2000, 21}}) {
    for (const int k : {3, 5}) {
      const auto src = random_image(w, h, static_cast<unsigned>(w * 31 + h + k));
      kintraj::image<float> ours;
      kintraj::median_blur(src, ours, k);
      cv::Mat theirs;
      cv::medianBlur(kintraj::as_mat(src), theirs, k);
      REQUIRE(ours.width() == w);
      REQUIRE(ours.height() == h);
      bool same = true;
      for (int y = 0; y < h; ++y)
        same = same && std::memcmp(ours.row(y), theirs.ptr<float>(y), sizeof(float) * static_cast<std::size_t>(w)) == 0;
      INFO(w << "x" << h << " ksize " << k);
      CHECK(same);
    }
  }
}

TEST_CASE("median_blur refuses what cv::medianBlur cannot do for floats", "[opencv]") {
  const auto src = random_image(16, 16, 1);
  kintraj::image<float> dst;
  CHECK_THROWS_AS(kintraj::median_blur(src, dst, 7), kintraj::invalid_argument);
  kintraj::image<float> same = src;
  CHECK_THROWS_AS(kintraj::median_blur(same, same, 3), kintraj::invalid_argument);
}
