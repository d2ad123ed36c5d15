#include "kintraj/opencv/flow_colour.hpp"

#include <cmath>

#include <catch2/catch.hpp>

using namespace kintraj;

TEST_CASE("flow_colour: white at rest, the wheel's hues by direction, black for NaN", "[opencv]") {
  CHECK(flow_colour(0.f, 0.f, 1.f) == cv::Vec3b(255, 255, 255));
  CHECK(flow_colour(std::nanf(""), 0.f, 1.f) == cv::Vec3b(0, 0, 0));
  // Middlebury convention (hue from atan2(-v, -u)): motion to the right is red, to the left cyan-blue.
  const cv::Vec3b right = flow_colour(1.f, 0.f, 1.f);
  CHECK(right[2] == 255);  // R
  CHECK(right[1] == 0);    // G
  CHECK(right[0] < 60);    // B
  const cv::Vec3b left = flow_colour(-1.f, 0.f, 1.f);
  CHECK(left[2] == 0);
  CHECK(left[0] == 255);
  CHECK(left[1] > 180);
  // Half the radius is half way to white.
  const cv::Vec3b half = flow_colour(0.5f, 0.f, 1.f);
  CHECK(half[2] == 255);
  CHECK(std::abs(half[1] - 128) <= 2);
  // Beyond the radius the colour darkens instead of saturating further.
  CHECK(flow_colour(2.f, 0.f, 1.f)[2] < 255);
}

TEST_CASE("scene_flow_panel is four maps wide and shares one grey scale", "[opencv]") {
  scene_flow_field sf(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) sf.set(x, y, {0.1f, -0.1f, 0.f});
  optical_flow_field of{image<float>(8, 4, 1.f), image<float>(8, 4, 0.f)};
  const cv::Mat p = scene_flow_panel(sf, of);
  REQUIRE(p.cols == 32);
  REQUIRE(p.rows == 4);
  CHECK(p.at<cv::Vec3b>(0, 0) == cv::Vec3b::all(255));   // vx = +max
  CHECK(p.at<cv::Vec3b>(0, 8) == cv::Vec3b::all(0));     // vy = -max
  CHECK(p.at<cv::Vec3b>(0, 16) == cv::Vec3b::all(128));  // vz = 0
}
