#include "kintraj/opencv/convert.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <catch2/catch.hpp>

TEST_CASE("as_mat views and to_image copies round trip", "[opencv]") {
  kintraj::image<float> img(5, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) img(x, y) = float(10 * y + x);
  cv::Mat m = kintraj::as_mat(img);
  CHECK(m.type() == CV_32FC1);
  CHECK(m.at<float>(3, 2) == 32.f);
  m.at<float>(0, 0) = -1.f;  // a view: writes through
  CHECK(img(0, 0) == -1.f);
  const auto back = kintraj::to_image<float>(m);
  CHECK(back(4, 3) == 34.f);
  CHECK_THROWS_AS(kintraj::to_image<std::uint16_t>(m), kintraj::invalid_argument);
}

TEST_CASE("make_rgbd_frame converts units, channel order and missing depth", "[opencv]") {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 30));  // B=10, G=20, R=30
  cv::Mat d(2, 3, CV_16UC1, cv::Scalar(2500));
  d.at<std::uint16_t>(1, 2) = 0;
  const auto cam = kintraj::pinhole_camera<double>{500, 500, 1, 1, 5000};
  const auto f = kintraj::make_rgbd_frame(bgr, d, cam);
  CHECK(f.colour(0, 0) == kintraj::rgb8{30, 20, 10});
  CHECK(f.depth_m(0, 0) == Approx(0.5f));
  CHECK(std::isnan(f.depth_m(2, 1)));
  CHECK(f.intensity(0, 0) == Approx((0.299 * 30 + 0.587 * 20 + 0.114 * 10) / 255.0).epsilon(1e-6));
  // and back: 16-bit depth in the camera's units, colour in B, G, R
  const cv::Mat d2 = kintraj::depth_to_mat16(f.depth_m, cam.depth_scale);
  CHECK(cv::norm(d2, d, cv::NORM_INF) == 0);
  CHECK(kintraj::colour_to_mat_bgr(f).at<cv::Vec3b>(1, 1) == cv::Vec3b(10, 20, 30));
}

TEST_CASE("depth beyond the 16-bit range is written as missing, not wrapped", "[opencv]") {
  kintraj::image<float> z(2, 1, 20.f);  // 20 m at 5000 units/m = 100000 units
  z(1, 0) = 1.f;
  const cv::Mat d = kintraj::depth_to_mat16(z, 5000);
  CHECK(d.at<std::uint16_t>(0, 0) == 0);
  CHECK(d.at<std::uint16_t>(0, 1) == 5000);
}

TEST_CASE("make_rgbd_frame rejects 8-bit or float depth and mismatched sizes", "[opencv]") {
  const auto cam = kintraj::kinect_v1_camera<double>();
  cv::Mat bgr(4, 4, CV_8UC3, cv::Scalar::all(0));
  CHECK_THROWS_WITH(kintraj::make_rgbd_frame(bgr, cv::Mat(4, 4, CV_8UC1, cv::Scalar(3)), cam, "c.png", "d.png"),
                    Catch::Contains("d.png") && Catch::Contains("16-bit"));
  CHECK_THROWS_WITH(kintraj::make_rgbd_frame(bgr, cv::Mat(4, 4, CV_32FC1, cv::Scalar(3)), cam, "c.png", "d.png"),
                    Catch::Contains("16-bit"));
  CHECK_THROWS_WITH(kintraj::make_rgbd_frame(bgr, cv::Mat(4, 5, CV_16UC1, cv::Scalar(3)), cam, "c.png", "d.png"),
                    Catch::Contains("5x4") && Catch::Contains("4x4"));
  CHECK_THROWS_WITH(kintraj::make_rgbd_frame(cv::Mat(4, 4, CV_16UC3), cv::Mat(4, 4, CV_16UC1), cam, "c.png", "d.png"),
                    Catch::Contains("c.png"));
}

TEST_CASE("optical flow round-trips through OpenCV's CV_32FC2 layout and bad Mats are refused", "[opencv]") {
  kintraj::optical_flow_field of{kintraj::image<float>(7, 3), kintraj::image<float>(7, 3)};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) {
      of.u(x, y) = 0.25f * x - y;
      of.v(x, y) = x == 2 && y == 1 ? std::numeric_limits<float>::quiet_NaN() : 3.5f * y + x;
    }
  const cv::Mat m = kintraj::optical_flow_to_mat(of);
  REQUIRE(m.type() == CV_32FC2);
  REQUIRE(m.cols == 7);
  REQUIRE(m.rows == 3);
  CHECK(m.at<cv::Vec2f>(2, 6)[0] == of.u(6, 2));  // (row, col) against (x, y)
  CHECK(m.at<cv::Vec2f>(2, 6)[1] == of.v(6, 2));
  const auto back = kintraj::optical_flow_from_mat(m);
  REQUIRE(back.u.same_size(of.u));
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 7; ++x) {
      CHECK(back.u(x, y) == of.u(x, y));
      if (x == 2 && y == 1) CHECK(std::isnan(back.v(x, y)));
      else CHECK(back.v(x, y) == of.v(x, y));
    }
  // A flow OpenCV computed reads back with the same numbers, through a non-contiguous ROI too.
  cv::Mat big(10, 12, CV_32FC2, cv::Scalar(1.5f, -2.f));
  big.at<cv::Vec2f>(4, 5) = cv::Vec2f(9.f, 8.f);
  const auto roi = kintraj::optical_flow_from_mat(big(cv::Rect(3, 2, 5, 4)));
  CHECK(roi.u.width() == 5);
  CHECK(roi.u(2, 2) == 9.f);
  CHECK(roi.v(2, 2) == 8.f);
  CHECK(roi.v(0, 0) == -2.f);
  CHECK_THROWS_WITH(kintraj::optical_flow_from_mat(cv::Mat(3, 4, CV_32FC1)), Catch::Contains("CV_32FC2") && Catch::Contains("32FC1"));
  CHECK_THROWS_AS(kintraj::optical_flow_from_mat(cv::Mat(3, 4, CV_64FC2)), kintraj::invalid_argument);
  kintraj::optical_flow_field bad{kintraj::image<float>(4, 3), kintraj::image<float>(3, 3)};
  CHECK_THROWS_WITH(kintraj::optical_flow_to_mat(bad), Catch::Contains("4x3") && Catch::Contains("3x3"));
}

TEST_CASE("intensity_to_mat8 scales [0, 1] to 0..255, rounds and saturates", "[opencv]") {
  kintraj::image<float> i(4, 1);
  i(0, 0) = 0.f;
  i(1, 0) = 1.f;
  i(2, 0) = 100.4f / 255.f;
  i(3, 0) = 1.2f;  // out of range: saturates
  const cv::Mat m = kintraj::intensity_to_mat8(i);
  REQUIRE(m.type() == CV_8UC1);
  CHECK(m.at<std::uint8_t>(0, 0) == 0);
  CHECK(m.at<std::uint8_t>(0, 1) == 255);
  CHECK(m.at<std::uint8_t>(0, 2) == 100);
  CHECK(m.at<std::uint8_t>(0, 3) == 255);
}
