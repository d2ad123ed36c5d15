#include <kintraj/synth/noise.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

using namespace kintraj;
using namespace kintraj::synth;

namespace {
kinect_v1_noise axial_only() {
  kinect_v1_noise m;
  m.dropout_probability = 0;
  m.edge_dropout_probability = 0;
  return m;
}
}  // namespace

TEST_CASE("axial sigma follows Nguyen et al. 2012", "[synth]") {
  const kinect_v1_noise m;
  CHECK(m.axial_sigma(0.4) == Approx(0.0012));
  CHECK(m.axial_sigma(2.4) == Approx(0.0012 + 0.0019 * 4.0));
  CHECK(m.axial_sigma(2.0, 1.0) > m.axial_sigma(2.0, 0.0));
  CHECK(m.quantisation_step(2.0) == Approx(2.85e-3 * 4));
}

TEST_CASE("depth spread on a flat wall matches the axial sigma formula", "[synth]") {
  const kinect_v1_noise m = axial_only();
  const auto cam = kinect_v1_camera<double>().scaled(0.5);
  for (const double z : {0.8, 1.2, 1.6, 2.0, 2.5, 3.0}) {
    image<float> depth(320, 240, static_cast<float>(z));
    const image<float> facing(320, 240, 1.f);
    apply_depth_noise(m, depth, facing, cam, mix({3, static_cast<std::uint64_t>(z * 100)}));
    double s = 0, s2 = 0;
    int n = 0;
    // The shadow test needs a nearer pixel; on a flat wall every pixel is measured.
    for (const float d : depth.pixels()) {
      REQUIRE_FALSE(std::isnan(d));
      s += d;
      s2 += double(d) * d;
      ++n;
    }
    const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
    INFO("z = " << z << " m, measured sd " << sd << ", formula " << m.axial_sigma(z));
    // Tolerance 10 %: Sheppard's correction is approximate when sigma < step.
    CHECK(sd == Approx(m.axial_sigma(z)).epsilon(0.10));
    CHECK(mean == Approx(z).margin(0.25 * m.quantisation_step(z) + 3 * sd / std::sqrt(double(n))));
  }
}

TEST_CASE("noisy depth lies on the disparity levels 1 over k q", "[synth]") {
  const kinect_v1_noise m = axial_only();
  const auto cam = kinect_v1_camera<double>().scaled(0.25);
  for (const double z : {1.0, 2.0, 3.5}) {
    image<float> depth(160, 120, static_cast<float>(z));
    apply_depth_noise(m, depth, image<float>(160, 120, 1.f), cam, 17);
    std::set<float> levels;
    for (const float d : depth.pixels()) {
      const double k = 1.0 / (double(d) * m.disparity_step_per_m);
      REQUIRE(std::abs(k - std::round(k)) < 1e-3);
      levels.insert(d);
    }
    REQUIRE(levels.size() >= 3);
    std::vector<float> v(levels.begin(), levels.end());
    for (std::size_t i = 1; i < v.size(); ++i) {
      const double mid = 0.5 * (v[i] + v[i - 1]);
      const double steps = (v[i] - v[i - 1]) / m.quantisation_step(mid);
      CHECK(steps == Approx(std::round(steps)).margin(0.02));
      CHECK(std::round(steps) >= 1);
    }
  }
}

TEST_CASE("a nearer box casts a projector shadow of width f b over its left edge", "[synth]") {
  kinect_v1_noise m = axial_only();
  m.depth_noise_scale = 0;
  m.disparity_step_per_m = 0;
  const auto cam = kinect_v1_camera<double>();
  const double zf = 1.0, zb = 3.0;
  image<float> depth(200, 20, static_cast<float>(zb));
  for (int y = 0; y < 20; ++y)
    for (int x = 100; x < 150; ++x) depth(x, y) = static_cast<float>(zf);
  apply_depth_noise(m, depth, image<float>(200, 20, 1.f), cam, 1);
  int holes = 0;
  for (int x = 0; x < 100; ++x) holes += std::isnan(depth(x, 10));
  const double expected = cam.fx * m.baseline_m * (1 / zf - 1 / zb);
  CHECK(std::abs(holes - expected) <= 1.5);
  for (int x = 60; x < 100 - static_cast<int>(expected) - 2; ++x) CHECK_FALSE(std::isnan(depth(x, 10)));
  for (int x = 150; x < 200; ++x) CHECK_FALSE(std::isnan(depth(x, 10)));  // no shadow on the right
}

TEST_CASE("dropouts occur at their rate and edge holes only near edges", "[synth]") {
  kinect_v1_noise m;
  m.dropout_probability = 0.05;
  m.edge_dropout_probability = 1.0;
  m.baseline_m = 0;  // no shadow
  const auto cam = kinect_v1_camera<double>().scaled(0.5);
  image<float> depth(320, 240, 2.0f);
  for (int y = 0; y < 240; ++y) depth(200, y) = 1.5f;  // a thin pole: its neighbours are edges
  apply_depth_noise(m, depth, image<float>(320, 240, 1.f), cam, 5);
  int holes = 0, n = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 150; ++x, ++n) holes += std::isnan(depth(x, y));
  CHECK(holes / double(n) == Approx(0.05).margin(0.005));
  for (int y = 1; y < 239; ++y)
    for (const int x : {199, 200, 201}) CHECK(std::isnan(depth(x, y)));
}

TEST_CASE("depth outside the working range and grazing surfaces return nothing", "[synth]") {
  const kinect_v1_noise m = axial_only();
  const auto cam = kinect_v1_camera<double>().scaled(0.125);
  image<float> near(80, 60, 0.3f), far(80, 60, 6.0f), grazing(80, 60, 2.0f);
  apply_depth_noise(m, near, image<float>(80, 60, 1.f), cam, 1);
  apply_depth_noise(m, far, image<float>(80, 60, 1.f), cam, 1);
  apply_depth_noise(m, grazing, image<float>(80, 60, 0.1f), cam, 1);
  CHECK(std::isnan(near(40, 30)));
  CHECK(std::isnan(far(40, 30)));
  CHECK(std::isnan(grazing(40, 30)));
}

TEST_CASE("colour noise has the stated spread and is deterministic in its key", "[synth]") {
  kinect_v1_noise m;
  m.colour_sigma = 3.0;
  const image<float> r(200, 200, 100.f), g(200, 200, 150.f), b(200, 200, 250.5f);
  image<rgb8> out, again, other;
  apply_colour_noise(m, r, g, b, out, 9);
  apply_colour_noise(m, r, g, b, again, 9);
  apply_colour_noise(m, r, g, b, other, 10);
  double s = 0, s2 = 0;
  bool same = true, differs = false;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      s += out(x, y).g;
      s2 += double(out(x, y).g) * out(x, y).g;
      same &= out(x, y) == again(x, y);
      differs |= !(out(x, y) == other(x, y));
      REQUIRE(out(x, y).b <= 255);
    }
  const double mean = s / 40000, sd = std::sqrt(s2 / 40000 - mean * mean);
  CHECK(mean == Approx(150).margin(0.1));
  CHECK(sd == Approx(std::sqrt(9.0 + 1.0 / 12)).epsilon(0.05));  // noise plus rounding
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("bad noise parameters are rejected", "[synth]") {
  kinect_v1_noise m;
  m.dropout_probability = 1.5;
  CHECK_THROWS_AS(m.validate(), invalid_argument);
  kinect_v1_noise n;
  n.sigma_0_m = -1;
  CHECK_THROWS_AS(n.validate(), invalid_argument);
  image<float> d(4, 4, 1.f);
  CHECK_THROWS_AS(apply_depth_noise(kinect_v1_noise{}, d, image<float>(3, 4, 1.f), kinect_v1_camera<double>(), 1),
                  invalid_argument);
}
