#include "kintraj/detail/figure_text.hpp"

#include <string>

#include <catch2/catch.hpp>

TEST_CASE("put_text_fitted shrinks text to its room and keeps its box on the canvas", "[detail]") {
  using kintraj::detail::put_text_fitted;
  kintraj::detail::text_log log;
  const std::string text = "a label much longer than the room it has";
  cv::Mat img(40, 200, CV_8UC3, cv::Scalar::all(255));
  const double scale = 0.6;
  const int full = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, nullptr).width;
  REQUIRE(full > 170);  // (at the smallest scale, 0.25, the text is about 160 px wide)
  const cv::Rect b = put_text_fitted(img, text, {10, 20}, scale, {0, 0, 0}, &log, 170);
  CHECK(b.width <= 170);
  CHECK(b.width < full);
  REQUIRE(log.size() == 1);
  CHECK(log[0].fits());
  CHECK(log[0].canvas == img.size());
  // Something was drawn inside the box, next to nothing outside it (anti-aliasing).
  cv::Mat ink;
  cv::inRange(img, cv::Scalar::all(0), cv::Scalar::all(250), ink);
  const int inside = cv::countNonZero(ink(b)), all = cv::countNonZero(ink);
  CHECK(inside > 20);
  CHECK(all - inside <= all / 20);
  // A short text keeps its scale; an origin off the canvas is moved onto it.
  const cv::Rect s = put_text_fitted(img, "ok", {190, 2}, scale, {0, 0, 0}, &log, 50);
  CHECK(s.x + s.width <= img.cols);
  CHECK(s.width == cv::getTextSize("ok", cv::FONT_HERSHEY_SIMPLEX, scale, 1, nullptr).width);
  CHECK(log.back().fits());
}
