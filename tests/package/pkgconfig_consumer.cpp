// Built by the package test with `pkg-config --cflags --libs kintraj` alone: a camera round
// trip, and depth through a 16-bit cv::Mat and back (allocated by opencv_core), so both
// kintraj's and OpenCV's flags are needed and used.
#include <kintraj/core/camera.hpp>
#include <kintraj/opencv/convert.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>

int main() {
  const auto cam = kintraj::kinect_v1_camera<double>();
  const auto p = cam.project(cam.back_project(100.0, 50.0, 1.5));
  const kintraj::image<float> depth_m(4, 3, 1.5f);
  const cv::Mat units = kintraj::depth_to_mat16(depth_m, 1000.0);
  const auto back = kintraj::to_image<std::uint16_t>(units);
  const bool ok = std::abs(p.x() - 100.0) < 1e-9 && units.cols == 4 && units.rows == 3 &&
                  back(3, 2) == 1500;
  std::printf("pkgconfig_consumer: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
