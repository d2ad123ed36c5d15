#include "kintraj/core/sensor_noise.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <catch2/catch.hpp>

#include "kintraj/synth/noise.hpp"
#include "kintraj/synth/random.hpp"

using namespace kintraj;

namespace {

// Two frames of a static scene whose depth ramps from 1 m (left) to 4 m (right), with the
// renderer's Kinect v1 depth model at `scale` (axial noise, quantisation, holes), and a block
// of `moving_fraction` of the pixels whose depth changes by 20 cm between the frames.
std::pair<rgbd_frame, rgbd_frame> static_ramp(double scale, double moving_fraction, std::uint64_t seed) {
  const int w = 160, h = 120;
  const auto cam = kinect_v1_camera<double>().scaled(w / 640.0);
  synth::kinect_v1_noise model;
  model.depth_noise_scale = scale;
  image<float> clean(w, h), cos_incidence(w, h, 1.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) clean(x, y) = static_cast<float>(1.0 + 3.0 * x / (w - 1));
  auto frame = [&](std::uint64_t key, float shift_m) {
    rgbd_frame f;
    f.camera = cam;
    f.intensity = image<float>(w, h, 0.5f);
    f.depth_m = clone(clean);
    const int moving_rows = static_cast<int>(moving_fraction * h);
    for (int y = 0; y < moving_rows; ++y)
      for (int x = 0; x < w; ++x) f.depth_m(x, y) += shift_m;
    synth::apply_depth_noise(model, f.depth_m, cos_incidence, cam, key);
    return f;
  };
  return {frame(synth::mix({seed, 1}), 0.f), frame(synth::mix({seed, 2}), 0.2f)};
}

}  // namespace

TEST_CASE("sensor_noise is the renderer's Kinect v1 axial model at normal incidence", "[core]") {
  const sensor_noise n;
  synth::kinect_v1_noise r;
  for (double z = 0.5; z <= 4.5; z += 0.25) CHECK(n.sigma_m(z) == Approx(r.axial_sigma(z, 0)).epsilon(1e-12));
  sensor_noise twice = n;
  twice.scale = 2;
  r.depth_noise_scale = 2;
  for (double z = 0.5; z <= 4.5; z += 0.5) CHECK(twice.sigma_m(z) == Approx(r.axial_sigma(z, 0)).epsilon(1e-12));
  CHECK(n.sigma_m(2.6) == Approx(0.0104).margin(2e-4));  // about 1 cm at 2.6 m
}

TEST_CASE("estimate_noise_scale recovers the scale of Kinect v1 noise on a static scene", "[core]") {
  for (const double scale : {1.0, 1.5, 2.0, 3.0})
    for (const double moving : {0.0, 0.08}) {
      const auto [a, b] = static_ramp(scale, moving, 7);
      INFO("scale " << scale << ", moving fraction " << moving);
      CHECK(estimate_noise_scale(a, b) == Approx(scale).epsilon(0.12));
    }
}

TEST_CASE("estimate_noise_scale is relative to the model it is given", "[core]") {
  const auto [a, b] = static_ramp(2.0, 0.05, 11);
  sensor_noise doubled;
  doubled.scale = 2;
  CHECK(estimate_noise_scale(a, b, doubled) == Approx(estimate_noise_scale(a, b) / 2).epsilon(1e-9));
}

TEST_CASE("estimate_noise_scale refuses frames of different sizes and returns 0 without enough depth", "[core]") {
  const auto [a, b] = static_ramp(1.0, 0, 3);
  rgbd_frame small;
  small.intensity = image<float>(8, 8, 0.f);
  small.depth_m = image<float>(8, 8, 1.f);
  CHECK_THROWS_AS(estimate_noise_scale(a, small), invalid_argument);
  rgbd_frame holes = a;
  holes.depth_m = image<float>(a.width(), a.height(), std::numeric_limits<float>::quiet_NaN());
  CHECK(estimate_noise_scale(holes, b) == 0);
}

TEST_CASE("sensor_noise validate rejects negative, NaN and zero-scale models", "[core]") {
  CHECK_NOTHROW(sensor_noise{}.validate());
  sensor_noise n;
  n.scale = 0;
  CHECK_THROWS_AS(n.validate(), invalid_argument);
  n = {};
  n.sigma_2_per_m = -1;
  CHECK_THROWS_AS(n.validate(), invalid_argument);
  n = {};
  n.sigma_0_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(n.validate(), invalid_argument);
}
