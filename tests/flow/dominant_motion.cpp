#include "kintraj/flow/dominant_motion.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

using namespace kintraj;

namespace {

flow::rigid_motion some_motion() {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -1.0, 0.2).normalized();
  return {Eigen::AngleAxisd(0.07, axis).toRotationMatrix(), {0.04, -0.015, 0.11}};
}

/// Points spread over a 3 x 2 x 2.5 m box in front of the camera.
std::vector<Eigen::Vector3d> cloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Eigen::Vector3d> X(n);
  for (auto& p : X) p = {1.5 * U(rng), 1.0 * U(rng), 2.25 + 1.25 * U(rng)};
  return X;
}

double rotation_error_rad(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

}  // namespace

TEST_CASE("weighted_rigid_fit recovers an exact rigid motion and ignores zero-weight points", "[flow]") {
  const auto T = some_motion();
  const auto X = cloud(200, 1);
  std::vector<Eigen::Vector3d> Y;
  for (const auto& p : X) Y.push_back(T(p));
  std::vector<double> w(X.size(), 1.0);
  const auto F = flow::weighted_rigid_fit(X, Y, w);
  CHECK(rotation_error_rad(F.R, T.R) < 1e-9);
  CHECK((F.t - T.t).norm() < 1e-9);
  CHECK(F.R.determinant() == Approx(1.0).margin(1e-12));

  // Corrupt a third of the targets and give them weight 0: the fit is still exact.
  for (std::size_t i = 0; i < X.size(); i += 3) {
    Y[i] += Eigen::Vector3d(0.3, 0.2, -0.4);
    w[i] = 0;
  }
  const auto G = flow::weighted_rigid_fit(X, Y, w);
  CHECK(rotation_error_rad(G.R, T.R) < 1e-9);
  CHECK((G.t - T.t).norm() < 1e-9);
}

TEST_CASE("weighted_rigid_fit returns a rotation where the least-squares matrix would be a reflection", "[flow]") {
  // Targets mirrored in the plane x = 0: the best orthogonal matrix is a reflection; the fit
  // must return a proper rotation (det +1) all the same.
  const auto X = cloud(100, 2);
  std::vector<Eigen::Vector3d> Y;
  for (const auto& p : X) Y.push_back({-p.x(), p.y(), p.z()});
  const auto F = flow::weighted_rigid_fit(X, Y, std::vector<double>(X.size(), 1.0));
  CHECK(F.R.determinant() == Approx(1.0).margin(1e-9));
  CHECK((F.R * F.R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9);
}

TEST_CASE("fit_dominant_motion follows the majority where least squares is pulled away", "[flow]") {
  const auto T = some_motion();
  const auto X = cloud(3000, 3);
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.004);  // 4 mm, Kinect-like at 2 m
  std::vector<Eigen::Vector3d> Y;
  for (std::size_t i = 0; i < X.size(); ++i) {
    Eigen::Vector3d y = T(X[i]) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    // 35 % of the points (a moving person, say) move 25 cm sideways and 10 cm forward.
    if (i % 20 < 7) y += Eigen::Vector3d(0.25, 0.0, -0.10);
    Y.push_back(y);
  }
  flow::dominant_motion_parameters ls;
  ls.trimmed_steps = 0;
  ls.iterations = 0;  // the plain least-squares fit
  const auto plain = flow::fit_dominant_motion(X, Y, ls);
  flow::dominant_motion_parameters reweighted_only;
  reweighted_only.trimmed_steps = 0;
  reweighted_only.iterations = 10;
  const auto reweighted = flow::fit_dominant_motion(X, Y, reweighted_only);
  const auto robust = flow::fit_dominant_motion(X, Y);
  CHECK((plain.motion.t - T.t).norm() > 0.05);   // least squares is pulled by the minority
  CHECK((reweighted.motion.t - T.t).norm() > 0.02);  // so is reweighting alone from its start
  // The trimmed steps are not, and the biweight gives the minority no weight at all.
  CHECK((robust.motion.t - T.t).norm() < 5e-4);
  CHECK(rotation_error_rad(robust.motion.R, T.R) < 2e-3);
  CHECK(robust.inliers > X.size() * 60 / 100);
  CHECK(robust.inliers < X.size() * 70 / 100);

  // Without the minority the scale is the noise's: |e| of 3-D Gaussian noise has median
  // 1.538 sigma (chi with 3 degrees of freedom), times 1.4826.
  std::vector<Eigen::Vector3d> clean;
  for (const auto& p : X) clean.push_back(T(p) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const auto c = flow::fit_dominant_motion(X, clean);
  CHECK(c.scale_m == Approx(1.4826 * 1.538 * 0.004).epsilon(0.08));
  CHECK((c.motion.t - T.t).norm() < 0.001);
  CHECK(c.inliers > X.size() * 95 / 100);
}

TEST_CASE("fit_dominant_motion counts each point with its confidence", "[flow]") {
  // 70 % of the points stay still but carry no confidence (a wall without texture, whose flow
  // the solver's regulariser only guesses); the 30 % with confidence move rigidly: their
  // motion wins.  With equal confidence the still majority would.
  const auto T = some_motion();
  const auto X = cloud(1000, 6);
  std::vector<Eigen::Vector3d> Y;
  std::vector<double> conf;
  for (std::size_t i = 0; i < X.size(); ++i) {
    const bool textured = i % 10 < 3;
    Y.push_back(textured ? T(X[i]) : X[i]);
    conf.push_back(textured ? 1.0 : 0.0);
  }
  const auto weighted = flow::fit_dominant_motion(X, Y, {}, nullptr, conf);
  CHECK((weighted.motion.t - T.t).norm() < 1e-6);
  CHECK(rotation_error_rad(weighted.motion.R, T.R) < 1e-6);
  CHECK(weighted.inliers == 300);
  const auto equal = flow::fit_dominant_motion(X, Y);
  CHECK(equal.motion.t.norm() < 1e-6);
  CHECK(equal.motion.angle_rad() < 1e-6);
  CHECK_THROWS_AS(flow::fit_dominant_motion(X, Y, {}, nullptr, std::vector<double>(X.size(), 0.0)), invalid_argument);
  CHECK_THROWS_AS(flow::fit_dominant_motion(X, Y, {}, nullptr, std::vector<double>(5, 1.0)), invalid_argument);
  conf[0] = -1;
  CHECK_THROWS_AS(flow::fit_dominant_motion(X, Y, {}, nullptr, conf), invalid_argument);
}

TEST_CASE("the weighted median equals the sorted cumulative-weight definition", "[flow]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> small(0, 9);  // ties
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<std::pair<double, double>> work;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + static_cast<std::size_t>(trial % 37);
    std::vector<double> e(n), c(n);
    for (std::size_t i = 0; i < n; ++i) {
      e[i] = trial % 2 ? small(rng) : U(rng);
      c[i] = i % 4 == 3 ? 0.0 : U(rng);  // some zero weights
    }
    c[0] += 0.1;  // never all zero
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return e[a] < e[b]; });
    double total = 0, acc = 0, expected = 0;
    for (const double ci : c) total += ci;
    for (const std::size_t i : order) {
      acc += c[i];
      if (acc >= 0.5 * total) {
        expected = e[i];
        break;
      }
    }
    INFO("trial " << trial << ", " << n << " values");
    CHECK(flow::detail::weighted_median(e, c, work) == expected);
  }
  // Equal weights: the lower median.
  CHECK(flow::detail::weighted_median({4, 1, 3, 2}, {1, 1, 1, 1}, work) == 2);
  CHECK(flow::detail::weighted_median({5, 1, 3}, {1, 1, 1}, work) == 3);
  // One heavy value wins.
  CHECK(flow::detail::weighted_median({5, 1, 3}, {10, 1, 1}, work) == 5);
}

TEST_CASE("fit_dominant_motion of a zero flow is the identity; bad input is rejected", "[flow]") {
  const auto X = cloud(50, 5);
  const auto F = flow::fit_dominant_motion(X, X);
  CHECK((F.motion.R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(F.motion.t.norm() < 1e-12);
  CHECK(F.scale_m == flow::dominant_motion_parameters{}.min_scale_m);
  CHECK(F.inliers == X.size());

  const std::vector<Eigen::Vector3d> two(X.begin(), X.begin() + 2);
  CHECK_THROWS_AS(flow::fit_dominant_motion(two, two), invalid_argument);
  CHECK_THROWS_AS(flow::fit_dominant_motion(X, two), invalid_argument);
  CHECK_THROWS_AS(flow::weighted_rigid_fit(X, X, std::vector<double>(X.size(), 0.0)), invalid_argument);
  CHECK_THROWS_AS(flow::weighted_rigid_fit(X, X, std::vector<double>(3, 1.0)), invalid_argument);
  flow::dominant_motion_parameters bad;
  bad.tukey_c = 0;
  CHECK_THROWS_AS(flow::fit_dominant_motion(X, X, bad), invalid_argument);
}
