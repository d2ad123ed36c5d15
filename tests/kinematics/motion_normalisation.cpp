#include "kintraj/kinematics/motion_normalisation.hpp"

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/kinematics/mirror.hpp"

using namespace kintraj;
using namespace kintraj::kinematics;

namespace {

// Tracks on a hand drawing a circle of radius r about c at angular speed w (rad per second),
// sampled at `fps` for `seconds`, each track 16 points, starting every 4 frames; small seeded noise.
std::vector<trajectory> circle_tracks(double r, double w, double fps, double seconds, const Eigen::Vector3d& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1e-4);
  std::vector<trajectory> out;
  const int frames = static_cast<int>(seconds * fps);
  for (int s = 0; s + 16 <= frames; s += 4) {
    trajectory t;
    t.id = s;
    t.start_frame = s;
    for (int i = 0; i < 16; ++i) {
      const double a = w * (s + i) / fps;
      t.points.push_back(c + Eigen::Vector3d(r * std::cos(a) + g(rng), r * std::sin(a) + g(rng), 0.3 * r * std::sin(a)));
    }
    out.push_back(std::move(t));
  }
  return out;
}

Eigen::VectorXd mean_descriptor(const std::vector<trajectory>& tracks, double fps) {
  const auto m = estimate_motion_normaliser(tracks, fps);
  kinematic_params k;
  k.fps = m.fps_for(fps);
  const auto f = make_paper_descriptor(k);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(8);
  const auto moved = m.apply(tracks);
  for (const auto& t : moved) sum += f(t);
  return sum / static_cast<double>(moved.size());
}

}  // namespace

TEST_CASE("motion_normaliser makes the descriptors invariant to scaling the scene", "[kinematics]") {
  const auto base = circle_tracks(0.15, 4.0, 30, 2.0, {0.1, -0.2, 2.0}, 1);
  const Eigen::VectorXd d = mean_descriptor(base, 30);
  for (const double k : {0.5, 0.8, 1.6}) {
    auto scaled = base;
    for (auto& t : scaled)
      for (auto& p : t.points) p *= k;  // the whole scene scaled about the camera
    const Eigen::VectorXd e = mean_descriptor(scaled, 30);
    INFO("scale " << k);
    for (int i = 0; i < 8; ++i) CHECK(e(i) == Approx(d(i)).epsilon(1e-6).margin(1e-9));
  }
  // Without it the speed changes with the scale.
  kinematic_params raw;
  CHECK(make_paper_descriptor(raw)(base[0])(0) > 0.1);
}

TEST_CASE("motion_normaliser makes the speed statistics invariant to the tempo", "[kinematics]") {
  // The same circle drawn 1.6 times faster: same points per turn at 1.6 x the frame rate.
  const auto slow = circle_tracks(0.12, 3.0, 30, 3.0, {0, 0, 1.8}, 2);
  const auto fast = circle_tracks(0.12, 4.8, 48, 3.0 / 1.6, {0, 0, 1.8}, 2);
  const Eigen::VectorXd a = mean_descriptor(slow, 30), b = mean_descriptor(fast, 48);
  CHECK(b(0) == Approx(a(0)).epsilon(0.02));  // speed mean
  CHECK(a(0) == Approx(0.5).epsilon(0.05));   // the reference speed
  // Played faster without normalisation, the speed is 1.6 times higher.
  kinematic_params k30, k48;
  k48.fps = 48;
  CHECK(make_paper_descriptor(k48)(fast[0])(0) == Approx(1.6 * make_paper_descriptor(k30)(slow[0])(0)).epsilon(0.05));
}

TEST_CASE("estimate_motion_normaliser is the identity without motion and refuses a bad frame rate", "[kinematics]") {
  const auto m = estimate_motion_normaliser({}, 30);
  CHECK(m.scale() == 1);
  CHECK(m.fps_for(30) == 30);
  trajectory still;
  for (int i = 0; i < 16; ++i) still.points.emplace_back(0, 0, 2);
  CHECK(estimate_motion_normaliser({still}, 30).scale() == 1);
  CHECK_THROWS_AS(estimate_motion_normaliser({still}, 0), invalid_argument);
}

TEST_CASE("the normaliser of mirrored tracks is the mirrored normaliser, with an even count of points", "[kinematics]") {
  // Its medians average the two middle values: the upper middle alone (the old rule) moved
  // the centre of mirrored tracks by half a gap, and the mirror law of the descriptors failed.
  auto tracks = circle_tracks(0.15, 4.0, 30, 2.0, {0.3, -0.2, 2.0}, 1);
  tracks.resize(2);
  std::size_t n = 0;
  for (const auto& t : tracks) n += t.size();
  REQUIRE(n % 2 == 0);
  const auto a = estimate_motion_normaliser(tracks, 30), b = estimate_motion_normaliser(mirror_x(tracks), 30);
  CHECK(b.centre.x() == -a.centre.x());
  CHECK(b.centre.tail<2>() == a.centre.tail<2>());
  CHECK(b.extent_m == a.extent_m);
  CHECK(b.speed_mps == a.speed_mps);
  // the median of an even count is the mean of the middle two
  std::vector<trajectory> four(1);
  for (double x : {0.0, 1.0, 3.0, 10.0}) four[0].points.emplace_back(x, 0, 2);
  CHECK(estimate_motion_normaliser(four, 30).centre.x() == 2.0);
}
