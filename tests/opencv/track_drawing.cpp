#include "kintraj/opencv/track_drawing.hpp"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

using namespace kintraj;
using namespace kintraj::opencv;

namespace {
trajectory line_track(double z0, double z1) {
  trajectory t;
  for (int i = 0; i <= 10; ++i) {
    const double z = z0 + (z1 - z0) * i / 10.0;
    t.points.emplace_back(0.01 * i, 0.0, z);
    t.pixels.emplace_back(10.0f + 8.0f * i, 20.0f);
  }
  return t;
}
int non_black(const cv::Mat& m) {
  cv::Mat grey;
  cv::cvtColor(m, grey, cv::COLOR_BGR2GRAY);
  return cv::countNonZero(grey);
}
}  // namespace

TEST_CASE("depth_colour maps the near end to the top of the colour map and the far end to the bottom", "[opencv]") {
  const std::pair<double, double> r{1.0, 3.0};
  CHECK(depth_colour(1.0, r) == cv::Vec3b(0, 0, 128));    // JET at 255: dark red
  CHECK(depth_colour(3.0, r) == cv::Vec3b(128, 0, 0));    // JET at 0: dark blue
  CHECK(depth_colour(0.2, r) == depth_colour(1.0, r));    // clamped
  CHECK(depth_colour(2.0, r) != depth_colour(1.0, r));
}

TEST_CASE("depth_range covers all points, honours fixed bounds and widens a flat range", "[opencv]") {
  const std::vector<trajectory> ts = {line_track(1.2, 1.8), line_track(2.5, 2.0)};
  const auto r = depth_range(ts);
  CHECK(r.first == Approx(1.2));
  CHECK(r.second == Approx(2.5));
  track_drawing_options o;
  o.max_depth_m = 4.0;
  CHECK(depth_range(ts, o).second == 4.0);
  const auto flat = depth_range({line_track(2.0, 2.0)});
  CHECK(flat.second - flat.first == Approx(0.02));
  CHECK(depth_range({}).first == 1.0);
}

TEST_CASE("draw_tracks draws along the pixels in the depth colour and only up to a frame", "[opencv]") {
  const std::vector<trajectory> ts = {line_track(1.0, 1.0)};
  const std::pair<double, double> r{1.0, 2.0};
  track_drawing_options o;
  o.mark_last = false;
  o.thickness = 3;  // the centre of an anti-aliased line this wide is fully covered
  cv::Mat img(40, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  draw_tracks(img, ts, r, o);
  for (int x = 12; x <= 88; x += 4) CHECK(img.at<cv::Vec3b>(20, x) == depth_colour(1.0, r));
  CHECK(img.at<cv::Vec3b>(5, 50) == cv::Vec3b(0, 0, 0));

  cv::Mat part(40, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  draw_tracks(part, ts, r, o, 3);  // frames 0..3: pixels x 10..34
  CHECK(part.at<cv::Vec3b>(20, 30) == depth_colour(1.0, r));
  CHECK(part.at<cv::Vec3b>(20, 60) == cv::Vec3b(0, 0, 0));
  CHECK(non_black(part) < non_black(img));
  cv::Mat grey(4, 4, CV_8UC1);
  CHECK_THROWS_AS(draw_tracks(grey, ts, r), invalid_argument);
}

TEST_CASE("track_figure puts the frame, a colour bar and a square 3-D view side by side", "[opencv]") {
  const cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  const std::vector<trajectory> ts = {line_track(1.0, 2.0), line_track(1.5, 1.6)};
  const cv::Mat fig = track_figure(frame, ts);
  CHECK(fig.rows == 120);
  CHECK(fig.cols == 160 + 70 + 120);
  CHECK(non_black(fig(cv::Rect(0, 0, 160, 120))) > 50);
  const cv::Mat view = draw_tracks_3d(ts, {120, 120}, depth_range(ts));
  cv::Mat white;
  cv::inRange(view, cv::Scalar(255, 255, 255), cv::Scalar(255, 255, 255), white);
  CHECK(cv::countNonZero(white) < 120 * 120 - 100);  // something was drawn
  CHECK_NOTHROW(track_figure(frame, {}));
  CHECK_THROWS_AS(track_figure(cv::Mat(), ts), invalid_argument);
}

TEST_CASE("track_figure cuts no text, from 160x120 to 640x480", "[opencv]") {
  for (const auto& [w, h] : {std::pair{160, 120}, std::pair{640, 480}}) {
    const cv::Mat frame(h, w, CV_8UC3, cv::Scalar(40, 40, 40));
    const std::vector<trajectory> ts = {line_track(1.0, 2.0), line_track(1.5, 1.6)};
    kintraj::detail::text_log texts;
    const cv::Mat fig = track_figure(frame, ts, {}, &texts);
    INFO(w << "x" << h);
    REQUIRE(fig.rows == h);
    bool has_3d_label = false;
    for (const auto& t : texts) {
      INFO("'" << t.text << "' at " << t.box << " on " << t.canvas);
      CHECK(t.fits());
      CHECK(t.box.height >= 5);
      has_3d_label = has_3d_label || t.text.rfind("3-D view", 0) == 0;
    }
    CHECK(has_3d_label);
    CHECK(texts.size() >= 5 + 3 + 1);  // 5 depth labels, the axis names, the 3-D label
  }
}
