#include "kintraj/flow/flow_metrics.hpp"

#include <cmath>
#include <cstdint>

#include <catch2/catch.hpp>

#include "flow/scenes.hpp"

using namespace kintraj;

TEST_CASE("score_scene_flow: a perfect estimate scores zero, an offset scores its length", "[flow]") {
  const auto s = test_scenes::textured_plane(40, 30, 1.5f, {0.02f, 0.f, 0.f}, 0.f, 1);
  const auto of = to_optical_flow(s.truth, s.t.depth_m, s.t.camera);
  image<std::uint8_t> mask(40, 30, 255);
  const auto perfect = flow::score_scene_flow(s.truth, s.truth, of, mask, s.t.depth_m, s.t.camera);
  CHECK(perfect.epe3d_mm == Approx(0).margin(1e-6));
  CHECK(perfect.rms_of_px == Approx(0).margin(1e-4));
  CHECK(perfect.aae_deg == Approx(0).margin(0.05));
  CHECK(perfect.density == 1.0);
  auto off = s.truth;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      off.vz(x, y) += 0.003f;
      off.vy(x, y) += 0.004f;
      if (x < 20) off.vx(x, y) = std::nanf("");  // half the pixels without estimate
    }
  const auto m = flow::score_scene_flow(off, s.truth, of, mask, s.t.depth_m, s.t.camera);
  CHECK(m.epe3d_mm == Approx(5.0).epsilon(1e-3));
  CHECK(m.rms_vz_mm == Approx(3.0).epsilon(1e-3));
  CHECK(m.density == Approx(0.5));
  CHECK(m.outliers_5cm == 0.0);
  CHECK(m.rms_of_px > 0.1);
  image<std::uint8_t> none(40, 30, 0);
  CHECK(flow::score_scene_flow(off, s.truth, of, none, s.t.depth_m, s.t.camera).scored == 0);
  CHECK_THROWS_AS(flow::score_scene_flow(scene_flow_field(3, 3), s.truth, of, mask, s.t.depth_m, s.t.camera),
                  invalid_argument);
}

TEST_CASE("score_scene_flow: mean and 99th percentile of the 2-D error", "[flow]") {
  // Estimate = truth; the "true" image-plane flow is offset by 1 px at most pixels and by
  // 10 px at a few, so the 2-D errors are known exactly.
  const auto s = test_scenes::textured_plane(40, 30, 1.5f, {0.02f, 0.f, 0.f}, 0.f, 1);
  const auto of = to_optical_flow(s.truth, s.t.depth_m, s.t.camera);
  image<std::uint8_t> mask(40, 30, 255);
  auto offset = [&](int outliers) {
    auto o = of;
    int k = 0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) o.u(x, y) += k++ < outliers ? 10.f : 1.f;
    return flow::score_scene_flow(s.truth, s.truth, o, mask, s.t.depth_m, s.t.camera);
  };
  const auto few = offset(6);    // 0.5 % outliers: the 99th percentile does not see them
  CHECK(few.p99_of_px == Approx(1.0).epsilon(1e-4));
  CHECK(few.mean_of_px == Approx((1194 + 60) / 1200.0).epsilon(1e-4));
  const auto many = offset(24);  // 2 %: it does
  CHECK(many.p99_of_px == Approx(10.0).epsilon(1e-4));
  CHECK(many.rms_of_px == Approx(std::sqrt((1176 + 2400) / 1200.0)).epsilon(1e-4));
  CHECK(many.mean_of_px < many.rms_of_px);
}
