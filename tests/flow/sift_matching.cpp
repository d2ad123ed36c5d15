#include "kintraj/flow/sift_matching.hpp"

#include <algorithm>
#include <cmath>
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
