// Laws of kinematics/mirror.hpp: mirror_x is an involution, and every mirror-symmetric series
// and feature takes its documented sign pattern on the mirror image of a trajectory.

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "kintraj/kinematics/body_frame.hpp"
#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/mirror.hpp"
#include "shapes.hpp"

using namespace kintraj;
using namespace kintraj::kinematics;
using namespace kintraj::testing_support;

namespace {

/// Trajectories with curvature, torsion of both signs and a still stretch (invalid angles).
std::vector<trajectory> paths() {
  auto still = wiggle(5, 40);
  for (int i = 10; i < 20; ++i) still.points[static_cast<std::size_t>(i)] = still.points[10];
  return {helix(0.05, 0.02, 0.004, 80), wiggle(1, 60), wiggle(2, 90), rigidly_moved(wiggle(3, 50), 4), still};
}

template <MirrorSymmetricSeries S>
void check_series(const S& s) {
  for (const auto& t : paths()) {
    const auto a = s(t), b = s(mirror_x(t));
    REQUIRE(a.values.size() == b.values.size());
    CHECK(a.invalid == b.invalid);
    for (std::size_t i = 0; i < a.values.size(); ++i) CHECK(b.values[i] == Approx(S::mirror_sign * a.values[i]).epsilon(1e-9).margin(1e-12));
  }
}

template <MirrorSymmetricFeature F>
void check_feature(const F& f) {
  const Eigen::VectorXd parity = mirror_parity<F>();
  REQUIRE(parity.size() == F::dimension);
  CHECK((parity.array().abs() == 1).all());
  for (const auto& t : paths()) {
    const Eigen::VectorXd a = f(t), b = f(mirror_x(t));
    CHECK((b - parity.cwiseProduct(a)).cwiseAbs().maxCoeff() <= 1e-9 * (1 + a.cwiseAbs().maxCoeff()));
  }
}

}  // namespace

TEST_CASE("mirror_x negates x, keeps y, z and the frames, drops pixels, and undoes itself", "[kinematics]") {
  trajectory t = wiggle(7, 10);
  t.id = 42;
  t.start_frame = 3;
  for (const auto& p : t.points) t.pixels.emplace_back(p.x() * 500, p.y() * 500);
  const trajectory m = mirror_x(t);
  CHECK(m.id == 42);
  CHECK(m.start_frame == 3);
  CHECK(m.pixels.empty());
  REQUIRE(m.size() == t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    CHECK(m.points[i].x() == -t.points[i].x());
    CHECK(m.points[i].y() == t.points[i].y());
    CHECK(m.points[i].z() == t.points[i].z());
  }
  CHECK(mirror_x(m).points == t.points);
  const auto both = mirror_x(std::vector<trajectory>{t, t});
  REQUIRE(both.size() == 2);
  CHECK(both[1].points == m.points);
}

TEST_CASE("speed, velocity angle and curvature keep their values under a mirror, torsion negates them", "[kinematics]") {
  static_assert(speed::mirror_sign == 1 && velocity_angle::mirror_sign == 1 && curvature::mirror_sign == 1);
  static_assert(torsion::mirror_sign == -1);
  check_series(speed{});
  check_series(velocity_angle{});
  check_series(curvature{});
  check_series(torsion{1.5, 0.004, 1e-6});
  // the helix has torsion, so the torsion law is not met by zeros
  const auto tau = torsion{1.5, 0.004, 1e-6}(paths().front());
  REQUIRE_FALSE(tau.values.empty());
  CHECK(std::abs(tau.values.front()) > 1);
}

TEST_CASE("the statistics, the paper descriptor and the path features follow their mirror parities", "[kinematics]") {
  check_feature(statistics<torsion>{torsion{1.5, 0.004, 1e-6}, 0.004});
  check_feature(statistics<speed>{});
  kinematic_params k;
  k.step_m = 0.004;
  check_feature(make_paper_descriptor(k));
  check_feature(centroid{});
  check_feature(displacement{});
  check_feature(displacement_shape<5>{});
  Eigen::Matrix<double, 8, 1> expected;
  expected << 1, 1, 1, 1, 1, 1, -1, 1;  // speed, angle, curvature: both; torsion: the mean only
  CHECK(paper_descriptor::mirror_parity() == expected);
  CHECK(mirror_parity<displacement_shape<2>>() == (Eigen::VectorXd(6) << -1, 1, 1, -1, 1, 1).finished());
}
