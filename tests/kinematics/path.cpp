#include "kintraj/kinematics/path.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"

using namespace kintraj::kinematics;

TEST_CASE("smoothing keeps linear motion in the interior and a constant path everywhere", "[kinematics]") {
  std::vector<Eigen::Vector3d> line, still(20, Eigen::Vector3d(1, 2, 3));
  for (int i = 0; i < 40; ++i) line.emplace_back(0.01 * i, -0.02 * i, 2);
  const auto s = smooth_positions(line, 2.0);
  for (int i = 6; i < 34; ++i) CHECK((s[i] - line[i]).norm() < 1e-12);
  for (const auto& p : smooth_positions(still, 3.0)) CHECK((p - still[0]).norm() < 1e-12);
  CHECK(smooth_positions(line, 0.0) == line);
}

TEST_CASE("smoothing reduces the variance of white noise", "[kinematics]") {
  const auto t = kintraj::testing_support::wiggle(3, 400);
  std::vector<Eigen::Vector3d> noise;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 400; ++i) noise.emplace_back(g(rng), g(rng), g(rng));
  const auto s = smooth_positions(noise, 2.0);
  double v0 = 0, v1 = 0;
  for (int i = 10; i < 390; ++i) v0 += noise[i].squaredNorm(), v1 += s[i].squaredNorm();
  // a Gaussian of sigma 2 frames keeps 1 / (2 sqrt(pi) sigma) ~ 0.14 of white-noise variance
  CHECK(v1 / v0 == Approx(1 / (2 * std::sqrt(M_PI) * 2.0)).epsilon(0.2));
}

TEST_CASE("depth smoothing filters z as smooth_positions does and keeps x and y", "[kinematics]") {
  std::vector<Eigen::Vector3d> p;
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0, 0.02);
  for (int i = 0; i < 30; ++i) p.emplace_back(0.01 * i + g(rng), std::sin(0.3 * i) + g(rng), 2.5 + g(rng));
  const auto s = smooth_depth(p, 3.0), all = smooth_positions(p, 3.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(s[i].x() == p[i].x());
    CHECK(s[i].y() == p[i].y());
    CHECK(s[i].z() == Approx(all[i].z()).margin(1e-15));
  }
  double v0 = 0, v1 = 0;  // the depth noise is reduced (30 samples: a loose bound)
  for (std::size_t i = 5; i < 25; ++i) v0 += (p[i].z() - 2.5) * (p[i].z() - 2.5), v1 += (s[i].z() - 2.5) * (s[i].z() - 2.5);
  CHECK(v1 < 0.5 * v0);
  CHECK(smooth_depth(p, 0.0) == p);
  kintraj::trajectory t;
  t.id = 7;
  t.start_frame = 3;
  t.points = p;
  t.pixels.assign(p.size(), Eigen::Vector2f(1, 2));
  const auto ts = smooth_depth(std::vector<kintraj::trajectory>{t}, 3.0);
  REQUIRE(ts.size() == 1);
  CHECK(ts[0].id == 7);
  CHECK(ts[0].start_frame == 3);
  CHECK(ts[0].pixels == t.pixels);
  CHECK(ts[0].points == s);
}

TEST_CASE("arc-length resampling gives equal steps along the polyline", "[kinematics]") {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 11; ++i) line.emplace_back(0.013 * i, 0, 1);
  const auto r = resample_by_arc_length(line, 0.01);
  REQUIRE(r.size() == 14);  // floor(0.13 / 0.01) + 1
  for (std::size_t i = 1; i < r.size(); ++i) CHECK((r[i] - r[i - 1]).norm() == Approx(0.01));
  const auto c = kintraj::testing_support::circle(0.1, 0.2, 40).points;
  const auto rc = resample_by_arc_length(c, 0.005);
  CHECK(static_cast<double>(rc.size() - 1) == Approx(std::floor(arc_length(c) / 0.005)).margin(1));
  for (const auto& p : rc) CHECK((p - Eigen::Vector3d(0, 0, 2)).norm() <= 0.1 + 1e-12);  // on chords, inside the circle
  CHECK_THROWS_AS(resample_by_arc_length(line, 0), kintraj::invalid_argument);
  CHECK(resample_by_arc_length({}, 0.01).empty());
}

TEST_CASE("Catmull-Rom densification passes through the points and keeps lines straight", "[kinematics]") {
  const auto w = kintraj::testing_support::wiggle(2, 20).points;
  const auto d = densify_catmull_rom(w, 8);
  REQUIRE(d.size() == 19 * 8 + 1);
  for (std::size_t i = 0; i < w.size(); ++i) CHECK((d[8 * i] - w[i]).norm() < 1e-12);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 6; ++i) line.emplace_back(0.02 * i, 0.01 * i, 2);
  const auto dl = densify_catmull_rom(line, 4);
  for (std::size_t i = 0; i < dl.size(); ++i) CHECK((dl[i] - Eigen::Vector3d(0.005 * i, 0.0025 * i, 2)).norm() < 1e-12);
}
