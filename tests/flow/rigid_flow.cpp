#include "kintraj/flow/rigid_flow.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "flow/scenes.hpp"

using namespace kintraj;

using test_scenes::camera_moves;
using test_scenes::static_scene_moving_camera;

TEST_CASE("rigid_scene_flow: a camera moving right makes the static scene move left", "[flow]") {
  const auto cam = test_scenes::test_camera(20, 16);
  image<float> Z(20, 16, 2.f);
  Z(3, 4) = std::numeric_limits<float>::quiet_NaN();
  const auto v = flow::rigid_scene_flow(Z, cam, camera_moves({0.05, 0, 0}, 0).inverse());
  CHECK(v.vx(10, 8) == Approx(-0.05f));
  CHECK(v.vy(10, 8) == Approx(0.f).margin(1e-7));
  CHECK(v.vz(10, 8) == Approx(0.f).margin(1e-7));
  CHECK_FALSE(v.valid(3, 4));
  // Camera moving forward: points come closer.
  const auto f = flow::rigid_scene_flow(Z, cam, camera_moves({0, 0, 0.1}, 0).inverse());
  CHECK(f.vz(0, 0) == Approx(-0.1f));
}

TEST_CASE("rigid_scene_flow equals the rendered truth of a static scene seen by a moving camera", "[flow]") {
  const auto C = camera_moves({0.04, -0.01, 0.03}, 3.0);
  const auto s = static_scene_moving_camera(120, 90, C);
  const auto cam = s.t.camera;
  const auto v = flow::rigid_scene_flow(s.t.depth_m, cam, C.inverse());
  double worst = 0;
  long n = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x) {
      if (!s.truth.valid(x, y)) continue;
      REQUIRE(v.valid(x, y));
      worst = std::max(worst, static_cast<double>((v(x, y) - s.truth(x, y)).norm()));
      ++n;
    }
  CHECK(n > 9000);
  CHECK(worst < 1e-5);
  // The wrong direction (the camera's motion itself) is far off: the test can tell them apart.
  const auto w = flow::rigid_scene_flow(s.t.depth_m, cam, C);
  CHECK((w(60, 45) - s.truth(60, 45)).norm() > 0.05f);
}

TEST_CASE("rigid_reference_mask keeps what both frames see", "[flow]") {
  const auto C = camera_moves({0.1, 0, 0}, 0);  // camera right: the scene leaves on the left
  const auto s = static_scene_moving_camera(120, 90, C);
  const auto T = C.inverse();
  const auto in_view = flow::rigid_reference_mask(s.t.depth_m, s.t.camera, T);
  const auto visible = flow::rigid_reference_mask(s.t.depth_m, s.t.camera, T, &s.t1.depth_m, 0.05);
  long a = 0, b = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x) {
      a += in_view(x, y) != 0;
      b += visible(x, y) != 0;
      if (visible(x, y)) CHECK(in_view(x, y));
    }
  CHECK(in_view(2, 45) == 0);    // projects off the left border
  CHECK(in_view(118, 45) == 255);
  CHECK(b < a);                  // the planes' occlusions are not scored
  CHECK(b > a * 8 / 10);
}
