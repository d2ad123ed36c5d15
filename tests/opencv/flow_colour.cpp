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

TEST_CASE("scene_flow_maps is four maps wide and shares one grey scale", "[opencv]") {
  scene_flow_field sf(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) sf.set(x, y, {0.1f, -0.1f, 0.f});
  optical_flow_field of{image<float>(8, 4, 1.f), image<float>(8, 4, 0.f)};
  const cv::Mat p = scene_flow_maps(sf, of);
  REQUIRE(p.cols == 32);
  REQUIRE(p.rows == 4);
  CHECK(p.at<cv::Vec3b>(0, 0) == cv::Vec3b::all(255));   // vx = +max
  CHECK(p.at<cv::Vec3b>(0, 8) == cv::Vec3b::all(0));     // vy = -max
  CHECK(p.at<cv::Vec3b>(0, 16) == cv::Vec3b::all(128));  // vz = 0
}

namespace {
// A rotating-and-approaching field of w x h: every component and direction present.
scene_flow_field fc_swirl(int w, int h) {
  scene_flow_field sf(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float dx = (x - w / 2.f) / w, dy = (y - h / 2.f) / h;
      sf.set(x, y, {-0.02f * dy, 0.02f * dx, 0.01f * (dx + dy)});
    }
  return sf;
}
}  // namespace

TEST_CASE("scene_flow_panel titles its maps, adds their scales and cuts no text, from 160x120 to 640x480", "[opencv]") {
  for (const auto& [w, h] : {std::pair{160, 120}, std::pair{320, 240}, std::pair{640, 480}}) {
    const scene_flow_field sf = fc_swirl(w, h);
    optical_flow_field of{image<float>(w, h), image<float>(w, h)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        of.u(x, y) = 1000 * sf.vx(x, y);
        of.v(x, y) = 1000 * sf.vy(x, y);
      }
    kintraj::detail::text_log texts;
    const cv::Mat p = scene_flow_panel(sf, of, &texts);
    INFO(w << "x" << h);
    CHECK(p.cols == 4 * w);
    REQUIRE(p.rows > h);
    // The maps appear whole, below the titles.
    const cv::Mat maps = scene_flow_maps(sf, of);
    bool found = false;
    for (int y0 = 0; y0 + h <= p.rows && !found; ++y0) found = cv::norm(p(cv::Rect(0, y0, 4 * w, h)), maps, cv::NORM_INF) == 0;
    CHECK(found);
    // Titles with units, the grey scale's ends in mm/frame, the wheel's radius in pixels.
    std::string all;
    for (const auto& t : texts) all += t.text + "|";
    CHECK(all.find("vx, mm/frame") != std::string::npos);
    CHECK(all.find("vz, mm/frame") != std::string::npos);
    CHECK(all.find("image flow, px") != std::string::npos);
    char hi[32];
    std::snprintf(hi, sizeof hi, "+%.3g mm/frame", 1000 * scene_flow_display_max(sf));
    CHECK(all.find(hi) != std::string::npos);
    CHECK(all.find(" px|") != std::string::npos);
    REQUIRE(texts.size() >= 8);
    for (const auto& t : texts) {
      INFO("'" << t.text << "' at " << t.box << " on " << t.canvas);
      CHECK(t.fits());
      CHECK(t.box.height >= 6);  // readable, not shrunk to nothing
    }
  }
}
