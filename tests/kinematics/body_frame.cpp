#include "kintraj/kinematics/body_frame.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"
#include "kintraj/kinematics/descriptor.hpp"

using namespace kintraj;
using namespace kintraj::kinematics;

namespace {

/// A seeded synthetic skeleton of 20 joints (Kinect v1 ids) standing at about 2.5 m,
/// facing the sensor, with one waving joint (the right hand, id 11); n frames.
std::vector<trajectory> skeleton(unsigned seed, int n = 40) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Eigen::Vector3d> rest(20);
  for (auto& p : rest) p = Eigen::Vector3d(u(rng), u(rng) + 0.3, 2.5 + 0.1 * u(rng));
  rest[0] = {0.05, 0.0, 2.5};   // hip centre
  rest[2] = {0.05, 0.45, 2.5};  // shoulder centre: body length 0.45
  rest[4] = {-0.15, 0.42, 2.5}; // left shoulder
  rest[8] = {0.25, 0.42, 2.5};  // right shoulder
  std::vector<trajectory> out(20);
  for (int j = 0; j < 20; ++j) {
    out[static_cast<std::size_t>(j)].id = j;
    out[static_cast<std::size_t>(j)].start_frame = 7;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p = rest[static_cast<std::size_t>(j)] + Eigen::Vector3d(0.01 * std::sin(0.3 * i + j), 0.005 * i, 0);
      if (j == 11) p += Eigen::Vector3d(0.2 * std::cos(0.2 * i), 0.2 * std::sin(0.2 * i), 0.05 * std::sin(0.1 * i));
      out[static_cast<std::size_t>(j)].points.push_back(p);
    }
  }
  return out;
}

/// p -> s Q p + t for every joint, Q a rotation about the vertical (+y).
std::vector<trajectory> moved(std::vector<trajectory> ts, double s, double yaw, const Eigen::Vector3d& t) {
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto& tr : ts)
    for (auto& p : tr.points) p = s * Q * p + t;
  return ts;
}

double max_difference(const std::vector<trajectory>& a, const std::vector<trajectory>& b) {
  double m = 0;
  for (std::size_t j = 0; j < a.size(); ++j)
    for (std::size_t i = 0; i < a[j].size(); ++i) m = std::max(m, (a[j].points[i] - b[j].points[i]).norm());
  return m;
}

}  // namespace

TEST_CASE("body coordinates ignore translation, scaling and turning of the whole skeleton", "[kinematics]") {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto sk = skeleton(seed);
    const auto body = estimate_body_frame(sk).apply(sk);
    const auto other = moved(sk, 0.6 + 0.3 * seed, 0.5 * seed, Eigen::Vector3d(0.4 * seed, -0.2, 0.7));
    CHECK(max_difference(body, estimate_body_frame(other).apply(other)) < 1e-9);
  }
}

TEST_CASE("the body frame has its documented origin, axes and scale", "[kinematics]") {
  const auto sk = skeleton(5, 1);  // one frame: no drift
  const body_frame f = estimate_body_frame(sk);
  CHECK((f.origin - Eigen::Vector3d(0.05 + 0.01 * std::sin(0.0), 0, 2.5)).norm() < 1e-12);
  CHECK(f.scale == Approx(0.45).epsilon(1e-3));
  CHECK((f.rotation * f.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(f.rotation.determinant() == Approx(1));
  // The shoulder centre sits one body length straight up; the right shoulder lies on +x.
  const Eigen::Vector3d top = f(sk[2].points[0]), right = f(sk[8].points[0]) - f(sk[4].points[0]);
  CHECK((top - Eigen::Vector3d(0, 1, 0)).norm() < 0.05);
  CHECK(right.normalized().x() == Approx(1).margin(1e-12));
}

TEST_CASE("a body frame needs the layout joints and non-degenerate shoulders", "[kinematics]") {
  auto sk = skeleton(6);
  auto no_hip = sk;
  no_hip.erase(no_hip.begin());
  CHECK_THROWS_AS(estimate_body_frame(no_hip), kintraj::invalid_argument);
  auto flat = sk;
  flat[8] = flat[4];
  flat[8].id = 8;
  CHECK_THROWS_AS(estimate_body_frame(flat), kintraj::invalid_argument);
  auto short_track = sk;
  short_track[2].points.pop_back();
  CHECK_THROWS_AS(estimate_body_frame(short_track), kintraj::invalid_argument);
}

TEST_CASE("centroid and displacement of a straight path have their known answers", "[kinematics]") {
  trajectory t;
  for (int i = 0; i < 11; ++i) t.points.emplace_back(0.1 * i, 1, -0.2 * i);
  CHECK((centroid{}(t) - Eigen::Vector3d(0.5, 1, -1)).norm() < 1e-12);
  CHECK((displacement{}(t) - Eigen::Vector3d(1, 0, -2)).norm() < 1e-12);
}

TEST_CASE("the displacement shape is normalised and ignores translation and scale of the path", "[kinematics]") {
  // Known answer: an L-shaped path, 4 steps along x then 4 along y; two segments.
  trajectory l;
  for (int i = 0; i <= 4; ++i) l.points.emplace_back(0.05 * i, 0, 0);
  for (int i = 1; i <= 4; ++i) l.points.emplace_back(0.2, 0.05 * i, 0);
  const Eigen::VectorXd d = displacement_shape<2>{}(l);
  CHECK((d - (Eigen::VectorXd(6) << 0.5, 0, 0, 0, 0.5, 0).finished()).norm() < 1e-12);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const auto w = testing_support::wiggle(seed, 15);
    const Eigen::VectorXd a = displacement_shape<5>{}(w);
    double sum = 0;
    for (int k = 0; k < 5; ++k) sum += a.segment<3>(3 * k).norm();
    CHECK(sum == Approx(1));
    auto b = testing_support::scaled(w, 3.5);
    for (auto& p : b.points) p += Eigen::Vector3d(1, -2, 0.5);
    CHECK((a - displacement_shape<5>{}(b)).cwiseAbs().maxCoeff() < 1e-12);
  }
  trajectory still;
  still.points.assign(15, Eigen::Vector3d(1, 2, 3));
  CHECK(displacement_shape<5>{}(still).isZero());
}
