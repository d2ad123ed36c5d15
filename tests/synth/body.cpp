#include <kintraj/synth/body.hpp>

#include <catch2/catch.hpp>

#include <random>

using namespace kintraj;
using namespace kintraj::synth;

TEST_CASE("arm inverse kinematics keeps the segment lengths and reaches the target", "[synth]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const double l1 = 0.32, l2 = 0.26;
  const Eigen::Vector3d S(0.1, -1.4, 0);
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d dir(u(rng), u(rng), u(rng));
    dir.normalize();
    const double reach = 0.1 + 0.45 * (u(rng) + 1) / 2;  // within [|l1 - l2|, l1 + l2]
    const Eigen::Vector3d target = S + reach * dir;
    const Eigen::Vector3d pole(u(rng), 1, u(rng));
    const arm_pose a = solve_arm_ik(S, target, l1, l2, pole);
    CHECK((a.elbow - S).norm() == Approx(l1).epsilon(1e-9));
    CHECK((a.wrist - a.elbow).norm() == Approx(l2).epsilon(1e-9));
    CHECK((a.wrist - target).norm() < 1e-6);
    const Eigen::Vector3d n = dir, w = pole - pole.dot(n) * n;
    CHECK((a.elbow - S).dot(w) > 0);  // on the pole's side
    CHECK(a.bend_axis.norm() == Approx(1));
    CHECK(std::abs(a.bend_axis.dot(a.elbow - S)) < 1e-9);
  }
}

TEST_CASE("an unreachable target straightens the arm toward it", "[synth]") {
  const Eigen::Vector3d S(0, 0, 0), target(0, 0, -2);
  const arm_pose a = solve_arm_ik(S, target, 0.3, 0.25, {0, 1, 0});
  CHECK((a.wrist - S).norm() == Approx(0.55).epsilon(1e-5));
  CHECK(a.wrist.normalized().dot(Eigen::Vector3d(0, 0, -1)) == Approx(1));
  CHECK_THROWS_AS(solve_arm_ik(S, target, 0.0, 0.25, {0, 1, 0}), invalid_argument);
}

TEST_CASE("body primitives follow the pose and the stature", "[synth]") {
  body_shape b;
  body_pose p;
  for (const side s : {side::right, side::left}) {
    const Eigen::Vector3d S = b.shoulder(s);
    p.arm(s) = solve_arm_ik(S, S + Eigen::Vector3d(0, 0.5, -0.1), b.upper_arm_m(), b.forearm_m(), {0, 0, 1});
  }
  const auto parts = body_primitives(b, p, 0);
  REQUIRE(parts.size() == static_cast<std::size_t>(body_part_count));
  // The hand primitive is centred on hand_centre_body, mapped by the root motion.
  const Eigen::Vector3d hc = p.R * hand_centre_body(b, p.arm(side::right)) + p.t;
  CHECK((parts[right_hand].t - hc).norm() < 1e-12);
  CHECK(parts[right_upper_arm].size.y() == Approx(b.upper_arm_m()));
  // The person's right side is at -x in the camera frame.
  CHECK(parts[right_hand].t.x() < parts[left_hand].t.x());
  for (const auto& q : parts) CHECK((q.R.transpose() * q.R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  body_shape tall = b;
  tall.stature_m = 1.9;
  CHECK(tall.upper_arm_m() > b.upper_arm_m());
  tall.stature_m = 3;
  CHECK_THROWS_AS(tall.validate(), invalid_argument);
}
