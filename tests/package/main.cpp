// Uses the installed umbrella header: back-projects and projects a point.
#include <kintraj/kintraj.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const auto cam = kintraj::kinect_v1_camera<double>();
  const auto X = cam.back_project(100.0, 50.0, 1.5);
  const auto p = cam.project(X);
  const bool ok = std::abs(p.x() - 100.0) < 1e-9 && std::abs(p.y() - 50.0) < 1e-9;
  std::printf("consumer: round trip %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
