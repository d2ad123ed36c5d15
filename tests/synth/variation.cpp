#include <kintraj/synth/variation.hpp>

#include <catch2/catch.hpp>

using namespace kintraj;
using namespace kintraj::synth;

TEST_CASE("difficulty 0 makes every person and repetition canonical", "[synth]") {
  const variation_ranges r;
  const subject_params a = sample_subject(r, 0.0, 1, 0), b = sample_subject(r, 0.0, 2, 3);
  CHECK(a.body.stature_m == Approx(r.stature_m.centre()));
  CHECK(b.body.stature_m == Approx(r.stature_m.centre()));
  CHECK(a.stage.distance_m == Approx(r.distance_m.centre()));
  CHECK(a.dominant == side::right);
  CHECK(a.tremor_m == 0);
  const sequence_spec q = sample_repetition(r, 0.0, a, gesture::ring, 0, 1);
  CHECK(q.motion.speed == Approx(1.0));
  CHECK(q.motion.amplitude == Approx(1.0));
  CHECK_FALSE(q.motion.clockwise);
  CHECK(q.motion.wobble_m == 0);
  const kinect_v1_noise n = sensor_at(kinect_v1_noise{}, 0.0);
  CHECK(n.axial_sigma(2.0) == 0);
  CHECK(n.colour_sigma == 0);
}

TEST_CASE("draws stay within their documented ranges at difficulty 1", "[synth]") {
  const variation_ranges r;
  int left = 0, clockwise = 0, two_handed = 0;
  for (int s = 0; s < 60; ++s) {
    const subject_params p = sample_subject(r, 1.0, 7, s);
    CHECK(p.body.stature_m >= r.stature_m.lo);
    CHECK(p.body.stature_m <= r.stature_m.hi);
    CHECK(p.stage.distance_m >= r.distance_m.lo);
    CHECK(p.stage.distance_m <= r.distance_m.hi);
    CHECK(p.wall_distance_m - p.stage.distance_m >= r.wall_gap_m.lo - 1e-12);
    left += p.dominant == side::left;
    for (const gesture g : all_gestures) {
      const sequence_spec q = sample_repetition(r, 1.0, p, g, 0, 7);
      // Speed: subject x repetition factors, about +-30 %.
      CHECK(q.motion.speed >= 0.8 * 0.92 - 1e-12);
      CHECK(q.motion.speed <= 1.2 * 1.08 + 1e-12);
      CHECK(q.stage.distance_m >= r.distance_m.lo + r.distance_jitter_m.lo - 1e-12);
      CHECK(q.subject == p.id);
      clockwise += q.motion.clockwise;
      two_handed += q.motion.two_handed;
      if (g != gesture::rotation) CHECK_FALSE(q.motion.two_handed);
    }
  }
  CHECK(left < 20);
  CHECK(clockwise > 100);
  CHECK(clockwise < 200);
  CHECK(two_handed > 15);
  CHECK(two_handed < 45);
}

TEST_CASE("higher difficulty widens the spread", "[synth]") {
  const variation_ranges r;
  double spread1 = 0, spread2 = 0;
  for (int s = 0; s < 40; ++s) {
    spread1 = std::max(spread1, std::abs(sample_subject(r, 1.0, 3, s).speed - 1));
    spread2 = std::max(spread2, std::abs(sample_subject(r, 2.0, 3, s).speed - 1));
  }
  CHECK(spread2 > 1.5 * spread1);
  CHECK(sensor_at(kinect_v1_noise{}, 2.0).axial_sigma(2.0) == Approx(2 * kinect_v1_noise{}.axial_sigma(2.0)));
  CHECK_THROWS_AS(sample_subject(r, -1.0, 1, 0), invalid_argument);
  CHECK_THROWS_AS(sample_subject(r, 5.0, 1, 0), invalid_argument);
}

TEST_CASE("subjects are deterministic for a seed and differ between seeds", "[synth]") {
  const variation_ranges r;
  CHECK(sample_subject(r, 1.0, 5, 2).body.stature_m == sample_subject(r, 1.0, 5, 2).body.stature_m);
  CHECK(sample_subject(r, 1.0, 5, 2).body.stature_m != sample_subject(r, 1.0, 6, 2).body.stature_m);
  CHECK(sample_subject(r, 1.0, 5, 2).id == "s03");
}
