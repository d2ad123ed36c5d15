// The rigid reference of real pairs: OpenCV's RGB-D odometry (needs opencv_rgbd).
#if defined(KINTRAJ_HAVE_RGBD)
#include "kintraj/flow/rgbd_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "flow/real_pairs.hpp"
#include "flow/scenes.hpp"

using namespace kintraj;

TEST_CASE("estimate_rigid_motion recovers a known camera motion in the rigid_motion convention", "[flow]") {
  // The direction test of the reference: the scene is rendered as seen by a camera that moved
  // by C, so X_{t+1} = C^-1 X_t and the odometry must return C^-1, not C.
  const auto C = test_scenes::camera_moves({0.03, -0.01, 0.02}, 2.0);
  const auto s = test_scenes::static_scene_moving_camera(320, 240, C, 300.0);
  const auto T = flow::estimate_rigid_motion(s.t, s.t1);
  const auto want = C.inverse();
  INFO("t = " << T.t.transpose() << ", want " << want.t.transpose());
  CHECK((T.t - want.t).norm() < 3e-3);
  CHECK(Eigen::AngleAxisd(T.R * want.R.transpose()).angle() < 0.2 * 3.14159265 / 180);
  CHECK((T.t - C.t).norm() > 0.02);  // the camera's own motion is far from it
  // Its flow is the rendered truth.
  const auto v = flow::rigid_scene_flow(s.t.depth_m, s.t.camera, T);
  CHECK(test_scenes::mean_epe(v, s.truth, 4) < 3e-3);
}

TEST_CASE("the TUM pair's reference: RGB-D and ICP odometry agree, the motion is the documented one", "[flow]") {
  const auto p = kintraj::test_pairs::tum();
  if (!p) return;
  const auto T = flow::estimate_rigid_motion(p->a, p->b);
  const auto Ti = flow::estimate_rigid_motion(p->a, p->b, flow::odometry_method::icp);
  // The camera moved about 14 cm and 4 degrees (the shared data's README).
  INFO("RGB-D odometry t = " << T.t.transpose() << " m, " << T.angle_rad() * 57.29578 << " deg; ICP t = "
                             << Ti.t.transpose() << " m, " << Ti.angle_rad() * 57.29578 << " deg");
  CHECK(T.t.norm() == Approx(0.15).margin(0.03));
  CHECK(T.angle_rad() * 57.29578 == Approx(4.1).margin(1.0));
  const auto a = flow::rigid_scene_flow(p->a.depth_m, p->a.camera, T);
  const auto b = flow::rigid_scene_flow(p->a.depth_m, p->a.camera, Ti);
  std::vector<float> d;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (p->mask(x, y)) d.push_back((a(x, y) - b(x, y)).norm());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  INFO("median |RGB-D - ICP| " << d[d.size() / 2] * 1e3 << " mm over " << d.size() << " pixels");
  CHECK(d[d.size() / 2] < 0.02);  // 9.3 mm measured: differences below ~1 cm are noise
  CHECK(d.size() > 150000);        // most of the 640x480 frame is scored (168,899 measured)
  // The floor of any method that lifts a flow through the measured depth: 16.8 mm measured.
  const auto floor = p->score(flow::lift_optical_flow(p->gt_of, p->a, p->b));
  INFO("reference optical flow lifted: " << floor.epe3d_mm << " mm");
  CHECK(floor.epe3d_mm > 10.0);
  CHECK(floor.epe3d_mm < 25.0);
}
#endif
