#include "kintraj/core/camera.hpp"

#include <random>

#include <catch2/catch.hpp>

TEMPLATE_TEST_CASE("project inverts back_project", "[core]", float, double) {
  const kintraj::pinhole_camera<TestType> cam{TestType(500), TestType(510), TestType(320), TestType(240), TestType(1000)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 640), v(0, 480), z(0.4, 5);
  for (int i = 0; i < 100; ++i) {
    const TestType uu = TestType(u(rng)), vv = TestType(v(rng)), zz = TestType(z(rng));
    const auto p = cam.project(cam.back_project(uu, vv, zz));
    CHECK(p.x() == Approx(uu).epsilon(1e-5).margin(1e-4));
    CHECK(p.y() == Approx(vv).epsilon(1e-5).margin(1e-4));
    CHECK(cam.back_project(uu, vv, zz).z() == zz);
  }
}

TEST_CASE("the projection Jacobian matches central differences", "[core]") {
  const kintraj::pinhole_camera<double> cam{520, 530, 310, 250, 1000};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-1, 1), z(0.5, 4);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d X(xy(rng), xy(rng), z(rng));
    const Eigen::Matrix<double, 2, 3> J = cam.J_uv_X(X);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = h;
      const Eigen::Vector2d num = (cam.project(X + d) - cam.project(X - d)) / (2 * h);
      CHECK(J(0, k) == Approx(num.x()).epsilon(1e-6).margin(1e-6));
      CHECK(J(1, k) == Approx(num.y()).epsilon(1e-6).margin(1e-6));
    }
  }
}

TEST_CASE("a scaled camera sees the same rays at the scaled pixels", "[core]") {
  const kintraj::pinhole_camera<double> cam{525, 525, 319.5, 239.5, 5000};
  const auto half = cam.scaled(0.5);
  const Eigen::Vector3d X(0.3, -0.2, 2.0);
  const Eigen::Vector2d p = cam.project(X), q = half.project(X);
  // A pixel centre u at full resolution lies at (u + 0.5) / 2 - 0.5 at half resolution.
  CHECK(q.x() == Approx((p.x() + 0.5) * 0.5 - 0.5));
  CHECK(q.y() == Approx((p.y() + 0.5) * 0.5 - 0.5));
  CHECK(half.depth_scale == 5000);
}

TEST_CASE("a camera scaled per axis maps each pixel coordinate by its own factor", "[core]") {
  const kintraj::pinhole_camera<double> cam{525, 520, 319.5, 239.5, 5000};
  const double sx = 225.0 / 450.0, sy = 188.0 / 375.0;  // Teddy shrunk to 225x188: unequal factors
  const auto small = cam.scaled(sx, sy);
  const Eigen::Vector3d X(0.3, -0.2, 2.0);
  const Eigen::Vector2d p = cam.project(X), q = small.project(X);
  CHECK(q.x() == Approx((p.x() + 0.5) * sx - 0.5));
  CHECK(q.y() == Approx((p.y() + 0.5) * sy - 0.5));
  CHECK(cam.scaled(0.25) == cam.scaled(0.25, 0.25));
  CHECK(small.depth_scale == 5000);
}

TEST_CASE("camera validation rejects non-positive or non-finite intrinsics", "[core]") {
  kintraj::pinhole_camera<double> cam;
  CHECK_NOTHROW(cam.validate());
  cam.fx = 0;
  CHECK_THROWS_AS(cam.validate(), kintraj::invalid_argument);
  cam = {};
  cam.cy = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(cam.validate(), kintraj::invalid_argument);
  cam = {};
  cam.depth_scale = -1;
  CHECK_THROWS_WITH(cam.validate(), Catch::Contains("depth_scale"));
}
