#include <kintraj/synth/gesture.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

using namespace kintraj;
using namespace kintraj::synth;

namespace {
performance still(gesture g) {
  performance p;
  p.kind = g;
  p.tremor_m = p.wobble_m = p.sway_m = 0;
  return p;
}

struct path {
  std::vector<Eigen::Vector3d> hand, wrist, elbow;
  std::vector<double> t;
};

/// The moving hand over the gesture proper, sampled at 200 Hz (body frame).
path sample(const body_shape& b, const performance& p, double t0, double t1) {
  path out;
  const staging st;
  for (double t = t0; t <= t1 + 1e-9; t += 0.005) {
    const body_pose pose = pose_at(b, p, st, t);
    const arm_pose& a = pose.arm(p.hand);
    out.hand.push_back(hand_centre_body(b, a));
    out.wrist.push_back(a.wrist);
    out.elbow.push_back(a.elbow);
    out.t.push_back(t);
  }
  return out;
}

/// Principal axes of a point set: eigenvalues ascending and vectors.
Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& mean) {
  mean.setZero();
  for (const auto& p : pts) mean += p;
  mean /= double(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) C += (p - mean) * (p - mean).transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C / double(pts.size()));
}

/// Least-squares circle in the best-fit plane (Kasa fit): radius and the planarity RMS.
std::pair<double, double> fit_circle(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d m;
  const auto es = pca(pts, m);
  const Eigen::Vector3d e1 = es.eigenvectors().col(2), e2 = es.eigenvectors().col(1);
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd rhs(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double x = (pts[i] - m).dot(e1), y = (pts[i] - m).dot(e2);
    A.row(static_cast<Eigen::Index>(i)) << x, y, 1;
    rhs(static_cast<Eigen::Index>(i)) = -(x * x + y * y);
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(rhs);
  return {std::sqrt(s(0) * s(0) / 4 + s(1) * s(1) / 4 - s(2)), std::sqrt(std::max(0.0, es.eigenvalues()(0)))};
}

std::vector<double> speeds(const path& p) {
  std::vector<double> v;
  for (std::size_t i = 1; i < p.hand.size(); ++i) v.push_back((p.hand[i] - p.hand[i - 1]).norm() / 0.005);
  return v;
}
}  // namespace

TEST_CASE("minimum jerk profile laws", "[synth]") {
  CHECK(minimum_jerk(0) == 0);
  CHECK(minimum_jerk(1) == Approx(1));
  CHECK(minimum_jerk(0.5) == Approx(0.5));
  CHECK(minimum_jerk(-1) == 0);
  CHECK(minimum_jerk(2) == Approx(1));
  for (double t = 0.05; t < 1; t += 0.1) {
    CHECK(minimum_jerk(1 - t) == Approx(1 - minimum_jerk(t)));
    const double h = 1e-5;
    CHECK(minimum_jerk_rate(t) == Approx((minimum_jerk(t + h) - minimum_jerk(t - h)) / (2 * h)).epsilon(1e-6));
  }
  CHECK(minimum_jerk_rate(0) == 0);
  CHECK(minimum_jerk_rate(1) == 0);
  CHECK(minimum_jerk_rate(0.5) == Approx(1.875));  // the peak: 15/8 of the mean speed
}

TEST_CASE("gesture names round-trip", "[synth]") {
  for (const gesture g : all_gestures) CHECK(parse_gesture(to_string(g)) == g);
  CHECK_FALSE(parse_gesture("wave").has_value());
}

TEST_CASE("ring: the wrist draws a closed planar circle of the nominal radius", "[synth]") {
  const body_shape b;
  for (const double amp : {0.7, 1.0, 1.3}) {
    performance p = still(gesture::ring);
    p.amplitude = amp;
    p.plane_yaw_rad = 0.2;
    const path s = sample(b, p, p.gesture_start_s(), p.gesture_end_s());
    const double rho = gesture_nominal::ring_radius_reach * amp * (b.upper_arm_m() + b.forearm_m());
    const auto [r_wrist, off_wrist] = fit_circle(s.wrist);
    CHECK(r_wrist == Approx(rho).epsilon(1e-3));
    CHECK(off_wrist < 1e-4);
    CHECK((s.wrist.front() - s.wrist.back()).norm() < 1e-3);
    // The hand centre sits beyond the wrist along the swinging forearm: a near-planar
    // closed loop up to a third wider than the wrist's circle.
    const auto [r_hand, off_hand] = fit_circle(s.hand);
    CHECK(r_hand > rho);
    CHECK(r_hand < 1.35 * rho);
    CHECK(off_hand < 0.03);
  }
}

TEST_CASE("ring with tremor and wobble stays a circle within the amplitude range", "[synth]") {
  const body_shape b;
  performance p;
  p.kind = gesture::ring;
  p.tremor_m = 0.002;
  p.wobble_m = 0.01;
  const path s = sample(b, p, p.gesture_start_s(), p.gesture_end_s());
  const double rho = gesture_nominal::ring_radius_reach * (b.upper_arm_m() + b.forearm_m());
  const double r = fit_circle(s.hand).first;
  CHECK(r > 0.9 * rho);
  CHECK(r < 1.45 * rho);
}

TEST_CASE("push: the hand moves mostly along the camera axis", "[synth]") {
  const body_shape b;
  performance p = still(gesture::push);
  p.tremor_m = 0.001;
  const path s = sample(b, p, p.gesture_start_s(), p.gesture_end_s());
  Eigen::Vector3d m;
  const auto es = pca(s.hand, m);
  CHECK(std::abs(es.eigenvectors().col(2).z()) > 0.9);
  CHECK(std::sqrt(es.eigenvalues()(2)) > 0.08);
  CHECK((s.hand.front() - s.hand.back()).norm() < 0.005);  // comes back
}

TEST_CASE("flexion: the elbow stays and the hand moves on a circle about it", "[synth]") {
  const body_shape b;
  const performance p = still(gesture::flexion);
  const path s = sample(b, p, p.gesture_start_s(), p.gesture_end_s());
  const double radius = b.forearm_m() + 0.45 * b.hand_m();
  double swept = 0;
  for (std::size_t i = 0; i < s.hand.size(); ++i) {
    CHECK((s.elbow[i] - s.elbow.front()).norm() < 1e-6);
    CHECK((s.hand[i] - s.elbow[i]).norm() == Approx(radius).epsilon(1e-6));
    swept = std::max(swept, std::acos(std::clamp((s.hand[i] - s.elbow[i]).normalized().dot(
                                                     (s.hand.front() - s.elbow.front()).normalized()),
                                                 -1.0, 1.0)));
  }
  CHECK(swept == Approx(gesture_nominal::flexion_swing_rad).epsilon(0.01));
  CHECK(fit_circle(s.hand).second < 1e-4);  // in one plane
}

TEST_CASE("rotation: the hand twists while it stays in place", "[synth]") {
  const body_shape b;
  const performance p = still(gesture::rotation);
  double lo = 0, hi = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (double t = p.gesture_start_s(); t <= p.gesture_end_s(); t += 0.01) {
    const arm_pose a = pose_at(b, p, staging{}, t).arm(p.hand);
    lo = std::min(lo, a.twist_rad);
    hi = std::max(hi, a.twist_rad);
    if (first.isZero()) first = a.wrist;
    CHECK((a.wrist - first).norm() < 1e-6);
    // The forearm is close to vertical: the twist is about the vertical axis.
    CHECK(std::abs((a.wrist - a.elbow).normalized().y()) > 0.95);
  }
  CHECK(hi == Approx(gesture_nominal::rotation_twist_rad).epsilon(1e-3));
  CHECK(lo == Approx(-gesture_nominal::rotation_twist_rad).epsilon(1e-3));
}

TEST_CASE("every gesture starts and ends at rest with a smooth speed profile", "[synth]") {
  const body_shape b;
  for (const gesture g : all_gestures) {
    INFO(to_string(g));
    const performance p = still(g);
    const path s = sample(b, p, 0, p.duration_s());
    const std::vector<double> v = speeds(s);
    const double peak = *std::max_element(v.begin(), v.end());
    CHECK(peak > 0.2);  // metres per second
    CHECK(v.front() < 1e-9);
    CHECK(v.back() < 1e-9);
    // At the start and end of the gesture proper (and of the raise) the speed is near zero.
    const auto at = [&](double t) { return v[std::min(v.size() - 1, static_cast<std::size_t>(std::lround(t / 0.005)))]; };
    CHECK(at(p.gesture_start_s()) < 0.03 * peak);
    CHECK(at(p.gesture_end_s()) < 0.03 * peak);
    // Smooth: no jump in speed between 5 ms samples beyond 6 % of the peak (a
    // minimum-jerk stroke of 0.3 s changes by at most 5 %; a kink would jump by ~100 %).
    double jump = 0;
    for (std::size_t i = 1; i < v.size(); ++i) jump = std::max(jump, std::abs(v[i] - v[i - 1]));
    CHECK(jump < 0.06 * peak);
  }
}

TEST_CASE("speed and cycles scale the duration", "[synth]") {
  performance p;
  p.kind = gesture::push;
  const double base = p.gesture_s();
  p.speed = 1.3;
  CHECK(p.gesture_s() == Approx(base / 1.3));
  p.cycles = 2;
  CHECK(p.gesture_s() == Approx(2 * base / 1.3));
  p.speed = 0;
  CHECK_THROWS_AS(p.validate(), invalid_argument);
}
