#include "kintraj/track/median_flow_motion.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "track/render.hpp"

using namespace kintraj;
using namespace kintraj::track;

using kintraj::testing_support::nan_f;
namespace {

scene_flow_field constant_flow(int w, int h, const Eigen::Vector3f& v) {
  scene_flow_field f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.set(x, y, v);
  return f;
}

rgbd_frame plane_frame(int w, int h, float z) {
  rgbd_frame f;
  f.camera = testing_support::test_camera(w, h);
  f.intensity = image<float>(w, h, 0.5f);
  f.depth_m = image<float>(w, h, z);
  return f;
}
}  // namespace

TEST_CASE("median_flow_motion returns a constant flow exactly, at every window size", "[track]") {
  const Eigen::Vector3f v(0.01f, -0.02f, 0.005f);
  const auto flow = constant_flow(20, 15, v);
  for (const int w : {1, 3, 5, 7}) {
    median_flow_motion m;
    m.window = w;
    for (const Eigen::Vector2f& px : {Eigen::Vector2f(0, 0), Eigen::Vector2f(7.3f, 4.6f), Eigen::Vector2f(19, 14)}) {
      const auto d = m.displacement(flow, px);
      REQUIRE(d);
      CHECK((*d - v.cast<double>()).norm() < 1e-9);
    }
  }
}

TEST_CASE("median_flow_motion ignores a minority of outliers and of NaN in its window", "[track]") {
  const Eigen::Vector3f v(0.01f, 0.f, -0.01f);
  auto flow = constant_flow(9, 9, v);
  flow.set(4, 4, {5.f, 5.f, 5.f});  // a spike at the centre
  flow.set(3, 4, {nan_f, nan_f, nan_f});
  flow.set(5, 5, {-5.f, 1.f, 2.f});
  const auto d = median_flow_motion{}.displacement(flow, {4.f, 4.f});
  REQUIRE(d);
  CHECK((*d - v.cast<double>()).norm() < 1e-9);
}

TEST_CASE("median_flow_motion takes the per-component median of a linear field at the centre", "[track]") {
  scene_flow_field flow(11, 11);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x) flow.set(x, y, {0.001f * x, -0.002f * y, 0.0005f * (x + y)});
  const auto d = median_flow_motion{}.displacement(flow, {5.2f, 6.9f});  // nearest pixel (5, 7)
  REQUIRE(d);
  CHECK(d->x() == Approx(0.005).margin(1e-7));
  CHECK(d->y() == Approx(-0.014).margin(1e-7));
  CHECK(d->z() == Approx(0.006).margin(1e-7));
}

TEST_CASE("median_flow_motion gives no displacement without a majority of estimates or outside", "[track]") {
  auto flow = constant_flow(9, 9, {0.01f, 0.f, 0.f});
  for (int y = 3; y <= 5; ++y)
    for (int x = 3; x <= 4; ++x) flow.set(x, y, {nan_f, nan_f, nan_f});  // 6 of 9 NaN around (4, 4)
  const median_flow_motion m;
  CHECK_FALSE(m.displacement(flow, {4.f, 4.f}));
  CHECK(m.displacement(flow, {6.f, 4.f}));  // 3 of 9 NaN
  CHECK_FALSE(m.displacement(flow, {-1.f, 4.f}));
  CHECK_FALSE(m.displacement(flow, {4.f, 9.6f}));
  CHECK_FALSE(m.displacement(flow, {nan_f, 4.f}));
  CHECK_FALSE(m.displacement(scene_flow_field(9, 9), {4.f, 4.f}));
  median_flow_motion even;
  even.window = 4;
  CHECK_THROWS_AS(even.displacement(flow, {4.f, 4.f}), invalid_argument);
}

TEST_CASE("median_flow_motion advance keeps the pixel at the projection and the point on its ray", "[track]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  auto next = plane_frame(64, 48, 2.0f);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) next.depth_m(x, y) = 1.9f + 0.01f * x;  // a slanted surface
  for (const auto mode : {depth_update::observed, depth_update::flow}) {
    median_flow_motion m;
    m.update = mode;
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d p = next.camera.back_project(20 + 300 * u(rng), 20 + 300 * u(rng), 2.0);
      const Eigen::Vector3d d(u(rng), u(rng), u(rng));
      const track_point q = m.advance(p, d, next);
      const Eigen::Vector2d expected = next.camera.project(p + d);
      CHECK((q.pixel.cast<double>() - expected).norm() < 1e-4);
      CHECK((next.camera.project(q.point) - q.pixel.cast<double>()).norm() < 1e-4);
      if (mode == depth_update::flow) {
        CHECK((q.point - (p + d)).norm() < 1e-12);
      } else {
        const auto z = sample_bilinear(next.depth_m, q.pixel.x(), q.pixel.y());
        REQUIRE(z);
        CHECK(q.point.z() == Approx(*z).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("median_flow_motion advance behind the camera gives a non-finite pixel", "[track]") {
  const auto next = plane_frame(16, 16, 1.0f);
  const track_point q = median_flow_motion{}.advance({0, 0, 0.5}, {0, 0, -1.0}, next);
  CHECK_FALSE(std::isfinite(q.pixel.x()));
}
