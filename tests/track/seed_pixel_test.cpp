#include "kintraj/track/seed_pixel_test.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "kintraj/core/camera.hpp"

using namespace kintraj;
using namespace kintraj::track;

namespace {

constexpr int W = 80, H = 60, n_frames = 16;

// A fronto-parallel plane at depth z(k) whose texture (uniform noise in [0.2, 0.8] per pixel)
// is shifted by shift(k) pixels to the right, with Kinect v1 depth noise x2 and intensity noise
// of 0.01 drawn anew in every frame.
template <class Z, class Shift>
std::vector<rgbd_frame> plane_video(std::uint64_t seed, Z z, Shift shift) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> texture(0.2f, 0.8f);
  std::vector<float> tex((W + n_frames * 4) * H);
  for (auto& v : tex) v = texture(rng);
  std::normal_distribution<double> g(0, 1);
  sensor_noise noise;
  noise.scale = 2;
  std::vector<rgbd_frame> frames;
  for (int k = 0; k < n_frames; ++k) {
    rgbd_frame f;
    f.camera = kinect_v1_camera<double>().scaled(0.125);
    f.intensity = image<float>(W, H);
    f.depth_m = image<float>(W, H);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const int tx = x - shift(k) + n_frames * 4 / 2;
        f.intensity(x, y) = tex[static_cast<std::size_t>(y * (W + n_frames * 4) + tx)] + static_cast<float>(0.01 * g(rng));
        f.depth_m(x, y) = static_cast<float>(z(k) + noise.sigma_m(z(k)) * g(rng));
      }
    frames.push_back(std::move(f));
  }
  return frames;
}

// A track seeded at (x, y) whose pixel path drifts by (dx, dy) per frame (what noisy flow does to a
// static point), its points at depth 2 m.
trajectory drifting(float x, float y, float dx, float dy) {
  trajectory t;
  for (int k = 0; k < n_frames; ++k) {
    t.pixels.emplace_back(x + dx * k, y + dy * k);
    t.points.emplace_back(0, 0, 2.0);
  }
  return t;
}

seed_pixel_test at_twice_the_noise() {
  seed_pixel_test s;
  s.noise.scale = 2;
  return s;
}

}  // namespace

TEST_CASE("seed pixel test: a static noisy scene gives static tracks whatever their pixel paths", "[track]") {
  const auto frames = plane_video(3, [](int) { return 2.5; }, [](int) { return 0; });
  const seed_pixel_test s = at_twice_the_noise();
  int fixed = 0, drifted = 0, tracks = 0;
  for (int y = 4; y < H - 4; y += 4)
    for (int x = 4; x < W - 8; x += 4) {
      ++tracks;
      fixed += s.is_static(drifting(x, y, 0, 0), [&](std::size_t k) -> const rgbd_frame& { return frames[k]; });
      drifted += s.is_static(drifting(x, y, 0.3f, -0.2f), [&](std::size_t k) -> const rgbd_frame& { return frames[k]; });
    }
  // The bound per track (z 3.38: at most 1 % of static 15-point tracks called moving) against
  // the first one per frame (z 3.09, about 3 % per track), and two frames in a row (a few in
  // ten thousand): a larger bound or a longer run never calls more tracks moving.
  seed_pixel_test per_frame = s, two_in_a_row = s;
  per_frame.z_score = 3.09;
  two_in_a_row.changed_frames = 2;
  int fixed_per_frame = 0, fixed_two = 0;
  for (int y = 4; y < H - 4; y += 4)
    for (int x = 4; x < W - 8; x += 4) {
      const auto at = [&](std::size_t k) -> const rgbd_frame& { return frames[k]; };
      fixed_per_frame += per_frame.is_static(drifting(x, y, 0, 0), at);
      fixed_two += two_in_a_row.is_static(drifting(x, y, 0, 0), at);
    }
  INFO(fixed << " and " << drifted << " of " << tracks << " static; " << fixed_per_frame << " at z 3.09, " << fixed_two
            << " with two frames in a row");
  CHECK(fixed >= 0.97 * tracks);
  CHECK(fixed_per_frame >= 0.94 * tracks);
  CHECK(fixed_per_frame < tracks);  // the normal model's rate: 221 tracks, about 6 false changes
  CHECK(fixed_per_frame <= fixed);
  CHECK(fixed <= fixed_two);
  CHECK(fixed_two >= tracks - 1);
  CHECK(drifted == fixed);  // the seed pixel alone decides
}

TEST_CASE("seed pixel test: a surface moving across the image or in depth gives moving tracks", "[track]") {
  const seed_pixel_test s = at_twice_the_noise();
  const auto across = plane_video(4, [](int) { return 2.5; }, [](int k) { return k; });  // 1 px per frame
  const auto toward = plane_video(5, [](int k) { return 2.5 - 0.01 * k; }, [](int) { return 0; });  // 1 cm per frame
  int moving_across = 0, moving_toward = 0, tracks = 0;
  for (int y = 4; y < H - 4; y += 4)
    for (int x = 4; x < W - 8; x += 4) {
      ++tracks;
      const trajectory t = drifting(x, y, 1, 0);
      moving_across += !s.is_static(t, [&](std::size_t k) -> const rgbd_frame& { return across[k]; });
      moving_toward += !s.is_static(t, [&](std::size_t k) -> const rgbd_frame& { return toward[k]; });
    }
  INFO(moving_across << " and " << moving_toward << " of " << tracks << " moving");
  CHECK(moving_across >= 0.97 * tracks);
  CHECK(moving_toward == tracks);  // 15 cm of motion against a bound of ~3 cm (3.38 sqrt(2/9) sigma_z(2.5 m) at x2)
}

TEST_CASE("seed pixel test: depth vanishing at the seed pixel is a change, short and pixel-less tracks are decided", "[track]") {
  auto frames = plane_video(6, [](int) { return 2.0; }, [](int) { return 0; });
  const seed_pixel_test s = at_twice_the_noise();
  const auto at = [&](std::size_t k) -> const rgbd_frame& { return frames[k]; };
  const trajectory t = drifting(40, 30, 0, 0);
  REQUIRE(s.is_static(t, at));
  seed_pixel_test two_in_a_row = s;
  two_in_a_row.changed_frames = 2;
  REQUIRE(two_in_a_row.is_static(t, at));
  for (int y = 29; y <= 31; ++y)
    for (int x = 39; x <= 41; ++x) frames[9].depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(s.is_static(t, at));
  CHECK(two_in_a_row.is_static(t, at));  // one frame: a sensor's dropout, forgiven
  for (int y = 29; y <= 31; ++y)
    for (int x = 39; x <= 41; ++x) frames[10].depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(two_in_a_row.is_static(t, at));  // two frames in a row: a change

  trajectory one = drifting(40, 30, 0, 0);
  one.points.resize(1);
  one.pixels.resize(1);
  CHECK(s.is_static(one, at));
  trajectory joints = t;  // a skeleton joint: no pixels to look at
  joints.pixels.clear();
  CHECK_FALSE(s.is_static(joints, at));

  std::vector<rgbd_frame> mixed(frames.begin(), frames.end());
  mixed[5].intensity = image<float>(W / 2, H / 2);
  mixed[5].depth_m = image<float>(W / 2, H / 2);
  CHECK_THROWS_AS(s.is_static(t, [&](std::size_t k) -> const rgbd_frame& { return mixed[k]; }), invalid_argument);
}

TEST_CASE("seed pixel register: streaming over the frames decides as the test does on the whole track", "[track]") {
  // A plane that stands still for frames 0..7 and then moves 1 px per frame: tracks of 3..9
  // points starting at every frame, so some end before the motion, some span it, some start in
  // it.  Depth vanishes over the left half in frame 3 alone, which two frames in a row
  // forgive and any one frame (the default) does not: the register counts runs as the
  // whole-track test does.
  auto frames = plane_video(7, [](int) { return 2.5; }, [](int k) { return k < 8 ? 0 : k - 7; });
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W / 2; ++x) frames[3].depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  std::size_t static_by_rule[3] = {0, 0, 0};
  for (const int changed_frames : {2, 1}) {
    seed_pixel_test s = at_twice_the_noise();
    s.changed_frames = changed_frames;
    std::vector<trajectory> all;
    std::int64_t id = 0;
    for (int start = 0; start < n_frames - 2; ++start)
      for (int n = 3; n <= 9 && start + n <= n_frames; n += 3)
        for (int x = 6; x < W - 8; x += 9) {
          trajectory t = drifting(static_cast<float>(x), 10.f + static_cast<float>(n), 0.2f, 0.1f);
          t.points.resize(static_cast<std::size_t>(n));
          t.pixels.resize(static_cast<std::size_t>(n));
          t.id = id++;
          t.start_frame = start;
          all.push_back(std::move(t));
        }
    // The tracker's timeline: a track is live after step k for start <= k < end_frame, and is
    // judged in step end_frame (or at the end of the stream).
    const auto live_after = [&](int k) {
      std::vector<trajectory> live;
      for (const auto& t : all)
        if (t.start_frame <= k && k < t.end_frame()) live.push_back(t);
      return live;
    };
    seed_pixel_register r(s);
    std::size_t judged = 0, agree = 0, static_count = 0;
    const auto judge = [&](const trajectory& t) {
      const bool batch =
          s.is_static(t, [&](std::size_t k) -> const rgbd_frame& { return frames[static_cast<std::size_t>(t.start_frame) + k]; });
      ++judged;
      agree += r.is_static(t) == batch;
      static_count += batch;
    };
    r.enrol(live_after(0), frames[0]);
    for (int k = 1; k < n_frames; ++k) {
      r.observe(live_after(k - 1), frames[static_cast<std::size_t>(k)], k);
      for (const auto& t : all)
        if (t.end_frame() == k) judge(t);
      r.enrol(live_after(k), frames[static_cast<std::size_t>(k)]);
    }
    for (const auto& t : all)
      if (t.end_frame() == n_frames) judge(t);
    INFO("changed_frames " << changed_frames << ": " << judged << " tracks judged, " << static_count << " static, " << agree
                           << " agree");
    REQUIRE(judged == all.size());
    CHECK(agree == judged);
    CHECK(static_count > judged / 4);  // both kinds occur, so agreement means something
    CHECK(static_count < judged * 3 / 4);
    CHECK(r.size() == live_after(n_frames - 1).size());
    r.enrol(std::vector<trajectory>{}, frames[0]);
    CHECK(r.size() == 0);  // finished tracks are forgotten
    static_by_rule[changed_frames] = static_count;
  }
  CHECK(static_by_rule[2] > static_by_rule[1]);  // the one-frame dropout decided some tracks
  const seed_pixel_test s = at_twice_the_noise();
  seed_pixel_register r(s);
  const auto all = std::vector<trajectory>{drifting(10, 10, 0, 0)};
  r.enrol(all, frames[0]);

  trajectory stranger = all.front();
  stranger.id = 1'000'000;
  CHECK_FALSE(r.is_static(stranger));  // never enrolled: nothing was looked at
  rgbd_frame small;
  small.intensity = image<float>(W / 2, H / 2);
  small.depth_m = image<float>(W / 2, H / 2);
  CHECK_THROWS_AS(r.observe(std::vector<trajectory>{}, small, 1), invalid_argument);
  seed_pixel_test bad;
  bad.radius_px = -1;
  CHECK_THROWS_AS(seed_pixel_register(bad), invalid_argument);
  bad = s;
  bad.changed_frames = 0;
  CHECK_THROWS_AS(seed_pixel_register(bad), invalid_argument);
}

TEST_CASE("seed pixel test: parameters are validated", "[track]") {
  seed_pixel_test s;
  CHECK_NOTHROW(s.validate());
  s.z_score = 0;
  CHECK_THROWS_AS(s.validate(), invalid_argument);
  s = {};
  s.intensity_change = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_AS(s.validate(), invalid_argument);
  s = {};
  s.radius_px = -1;
  CHECK_THROWS_AS(s.validate(), invalid_argument);
  s = {};
  s.noise.scale = 0;
  CHECK_THROWS_AS(s.validate(), invalid_argument);
}
