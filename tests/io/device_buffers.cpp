#include "kintraj/io/device_buffers.hpp"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

TEST_CASE("device buffers convert millimetres to metres and zeros to missing", "[io]") {
  const int w = 4, h = 3;
  std::vector<std::uint16_t> depth(w * h);
  std::vector<std::uint8_t> rgb(3 * w * h);
  for (int i = 0; i < w * h; ++i) {
    depth[i] = i % 5 == 0 ? 0 : static_cast<std::uint16_t>(800 + 10 * i);
    rgb[3 * i] = static_cast<std::uint8_t>(i);
    rgb[3 * i + 1] = 100;
    rgb[3 * i + 2] = 255;
  }
  const auto f = kintraj::io::frame_from_device_buffers(depth, rgb, w, h, kintraj::kinect_v1_camera<double>(), 1.25);
  CHECK_NOTHROW(f.validate());
  CHECK(f.timestamp_s == 1.25);
  for (int i = 0; i < w * h; ++i) {
    const int x = i % w, y = i / w;
    if (depth[i] == 0) CHECK(std::isnan(f.depth_m(x, y)));
    else CHECK(f.depth_m(x, y) == Approx(depth[i] / 1000.0));
    CHECK(f.colour(x, y) == kintraj::rgb8{static_cast<std::uint8_t>(i), 100, 255});
  }
  CHECK(f.valid_depth_count() == 9);
}

TEST_CASE("device buffers honour row strides and depth-only devices", "[io]") {
  const int w = 3, h = 2, dstride = 5;
  std::vector<std::uint16_t> depth(dstride * h, 9999);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) depth[y * dstride + x] = static_cast<std::uint16_t>(1000 + x + 10 * y);
  const auto f = kintraj::io::frame_from_device_buffers(depth, {}, w, h, kintraj::kinect_v1_camera<double>(), 0,
                                                        dstride * sizeof(std::uint16_t));
  CHECK(f.depth_m(2, 1) == Approx(1.012));
  CHECK(f.colour.empty());
  CHECK(f.intensity(1, 1) == 0.f);
}

TEST_CASE("device buffers that are too small are rejected", "[io]") {
  std::vector<std::uint16_t> depth(11);
  std::vector<std::uint8_t> rgb(36);
  const auto cam = kintraj::kinect_v1_camera<double>();
  CHECK_THROWS_WITH(kintraj::io::frame_from_device_buffers(depth, rgb, 4, 3, cam, 0), Catch::Contains("depth buffer"));
  depth.resize(12);
  rgb.resize(35);
  CHECK_THROWS_WITH(kintraj::io::frame_from_device_buffers(depth, rgb, 4, 3, cam, 0), Catch::Contains("colour buffer"));
}

TEST_CASE("the camera implied by the Kinect v1 fields of view is the usual one", "[io]") {
  // OpenNI reports about 1.0145 rad x 0.7898 rad for a Kinect v1 depth stream at 640x480,
  // the well-known depth focal length of about 575.8 px.
  const auto cam = kintraj::io::camera_from_fov(1.0144686, 0.7898090, 640, 480);
  CHECK(cam.fx == Approx(575.8).epsilon(1e-3));
  CHECK(cam.fy == Approx(575.8).epsilon(1e-3));
  CHECK(cam.cx == 319.5);
  // The image's outer edge (x = 639.5) sees a ray at half the field of view.
  CHECK(std::atan((639.5 - cam.cx) / cam.fx) * 2 == Approx(1.0144686).epsilon(1e-9));
  CHECK_THROWS_AS(kintraj::io::camera_from_fov(0, 1, 640, 480), kintraj::invalid_argument);
}
