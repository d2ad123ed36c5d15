#include "kintraj/flow/sift_matching.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "test_support.hpp"

using namespace kintraj;

TEST_CASE("sift_matches_3d on constant images finds nothing and does not fail", "[flow]") {
  rgbd_frame f;
  f.intensity = image<float>(64, 48, 0.5f);
  f.depth_m = image<float>(64, 48, 1.f);
  CHECK(flow::sift_matches_3d(f, f).empty());
}

TEST_CASE("sift_matches_3d on Teddy: matches are mutual and their 3-D motion is the baseline", "[flow]") {
  const auto dir = testing_support::data_path("middlebury-teddy");
  if (!dir) return;
  const auto cam = io::read_camera(*dir / "camera.yaml");
  const auto a = io::read_rgbd_frame(*dir / "rgb1.png", *dir / "depth1.png", cam);
  const auto b = io::read_rgbd_frame(*dir / "rgb2.png", *dir / "depth2.png", cam);
  flow::sift_match_options o;
  SECTION("at full size") {}
  SECTION("detected at half size") { o.image_scale = 0.5f; }
  const auto m = flow::sift_matches_3d(a, b, o);
  REQUIRE(m.size() >= 80);
  // The camera moves by +0.1 m in X, so every point by (-0.1, 0, 0); the image motion is horizontal.
  std::vector<float> err;
  for (const auto& x : m) err.push_back((x.delta - Eigen::Vector3f(-0.1f, 0.f, 0.f)).norm());
  std::nth_element(err.begin(), err.begin() + static_cast<long>(err.size() / 2), err.end());
  CHECK(err[err.size() / 2] < 0.02f);
  const auto good = std::count_if(m.begin(), m.end(), [](const flow::match_3d& x) {
    return std::abs(x.x_t1.y() - x.x_t.y()) < 1.5f && x.x_t1.x() < x.x_t.x();
  });
  CHECK(static_cast<double>(good) / static_cast<double>(m.size()) > 0.9);
}

TEST_CASE("nearest_descriptors agrees with cv::BFMatcher both ways, ties included", "[flow]") {
  cv::RNG rng(7);
  for (const auto& [na, nb] : {std::pair{1, 1}, std::pair{1, 5}, std::pair{40, 1}, std::pair{57, 63}, std::pair{200, 150}}) {
    cv::Mat a(na, 128, CV_32F), b(nb, 128, CV_32F);
    rng.fill(a, cv::RNG::UNIFORM, 0.f, 64.f);
    rng.fill(b, cv::RNG::UNIFORM, 0.f, 64.f);
    // Exact ties: repeated rows in b (two equally near neighbours) and in a.
    if (nb > 3) b.row(0).copyTo(b.row(3));
    if (na > 5) a.row(1).copyTo(a.row(5));
    if (na > 2 && nb > 2) b.row(2).copyTo(a.row(2));  // a zero distance
    const auto nn = kintraj::flow::detail::nearest_descriptors(a, b);
    REQUIRE(nn.ab.size() == static_cast<std::size_t>(na));
    REQUIRE(nn.ba.size() == static_cast<std::size_t>(nb));
    std::vector<std::vector<cv::DMatch>> ab, ba;
    cv::BFMatcher(cv::NORM_L2).knnMatch(a, b, ab, 2);
    cv::BFMatcher(cv::NORM_L2).knnMatch(b, a, ba, 1);
    for (int i = 0; i < na; ++i) {
      const auto& mine = nn.ab[static_cast<std::size_t>(i)];
      const auto& ref = ab[static_cast<std::size_t>(i)];
      REQUIRE(!ref.empty());
      CHECK(mine.j == ref[0].trainIdx);
      CHECK(mine.d1 == ref[0].distance);
      if (ref.size() > 1) CHECK(mine.d2 == ref[1].distance);
      else CHECK(std::isinf(mine.d2));
    }
    for (int j = 0; j < nb; ++j) CHECK(nn.ba[static_cast<std::size_t>(j)] == ba[static_cast<std::size_t>(j)][0].trainIdx);
  }
  const auto none = kintraj::flow::detail::nearest_descriptors(cv::Mat(0, 128, CV_32F), cv::Mat(4, 128, CV_32F, cv::Scalar(1)));
  CHECK(none.ab.empty());
  CHECK(none.ba == std::vector<int>(4, -1));
}
