#include "kintraj/opencv/convert.hpp"

#include <cmath>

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
