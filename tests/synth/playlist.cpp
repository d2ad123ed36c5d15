#include <kintraj/synth/playlist.hpp>

#include <kintraj/testing/frame_source_laws.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace kintraj;
using namespace kintraj::synth;

namespace {
dataset_options tiny() {
  dataset_options o;
  o.width = 32;
  o.height = 24;
  o.seed = 7;
  return o;
}
}  // namespace

TEST_CASE("a playlist plays its videos in order and keeps the frame source laws", "[synth]") {
  const dataset_options o = tiny();
  const std::vector<gesture> gs{gesture::push, gesture::flexion};
  const auto specs = gesture_sequence(o, 0, gs, 0, 0.4);
  REQUIRE(specs.size() == 2);
  playlist p(specs);
  CHECK(p.size() == p.videos()[0].size() + p.videos()[1].size());
  const auto r = testing::check_frame_source_laws(p);
  INFO(r.message());
  CHECK(r.ok());
  CHECK(static_cast<int>(r.frames) == p.size());
  // Frame k of the second video is stream frame size(first) + k, with a continuous timestamp.
  p.rewind();
  std::optional<rgbd_frame> f;
  for (int i = 0; i <= p.videos()[0].size(); ++i) f = p.next();
  REQUIRE(f);
  CHECK(f->timestamp_s == Approx(p.videos()[0].size() / o.fps));
  const rgbd_frame g = p.videos()[1].frame(0);
  CHECK(f->depth_m.pixels()[100] == g.depth_m.pixels()[100]);
}

TEST_CASE("the played segments are the motion between the rests", "[synth]") {
  const dataset_options o = tiny();
  const auto specs = gesture_sequence(o, 1, {gesture::ring, gesture::push, gesture::ring}, 0, 0.8);
  const playlist p(specs);
  REQUIRE(p.played().size() == 3);
  int offset = 0;
  for (std::size_t j = 0; j < specs.size(); ++j) {
    const auto& m = specs[j].motion;
    CHECK(m.idle_before_s == 0.8);
    CHECK(m.idle_after_s == 0.8);
    CHECK(specs[j].stage.distance_m == specs[0].stage.distance_m);
    CHECK(specs[j].subject == specs[0].subject);
    const auto& g = p.played()[j];
    CHECK(g.kind == m.kind);
    CHECK(g.first_frame == offset + static_cast<int>(std::lround(0.8 * o.fps)));
    CHECK(g.last_frame - g.first_frame == static_cast<int>(std::lround((m.duration_s() - 0.8) * o.fps)) -
                                               static_cast<int>(std::lround(0.8 * o.fps)));
    // The person is at rest before the segment (only sway and wobble, < 4 cm) and moves in it.
    const auto hands = p.videos()[j].hand_paths();
    const auto& hand = hands[static_cast<std::size_t>(m.hand)];
    const int rest_end = g.first_frame - offset;
    CHECK((hand.points[static_cast<std::size_t>(rest_end - 1)] - hand.points[0]).norm() < 0.04);
    CHECK((hand.points[static_cast<std::size_t>(rest_end + 15)] - hand.points[0]).norm() > 0.05);
    offset += p.videos()[j].size();
  }
  CHECK_THROWS_AS(gesture_sequence(o, 0, {}, 0, 1.0), invalid_argument);
  auto mixed = specs;
  mixed[1].width = 64;
  mixed[1].height = 48;
  CHECK_THROWS_AS(playlist(mixed), invalid_argument);
}
