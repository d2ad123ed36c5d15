#include "kintraj/pipeline/video_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include <catch2/catch.hpp>

#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/io/sequence.hpp"
#include "kintraj/io/vector_frame_source.hpp"
#include "kintraj/pipeline/online_recognizer.hpp"
#include "kintraj/pipeline/rgbd_provider.hpp"
#include "kintraj/pipeline/track_video.hpp"
#include "kintraj/synth/video.hpp"
#include "pipeline/planes.hpp"
#include "test_support.hpp"

using kintraj::testing_support::temp_dir;
using kintraj::testing_support::translating_plane;

namespace {

bool vt_same_tracks(const std::vector<kintraj::trajectory>& a, const std::vector<kintraj::trajectory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].id != b[i].id || a[i].start_frame != b[i].start_frame || a[i].points != b[i].points || a[i].pixels != b[i].pixels)
      return false;
  return true;
}

// The `realtime` flow, the absolute static test at 1 cm, 4-step tracks on a 4-pixel grid.
kintraj::pipeline::video_tracking_params vt_plain_params() {
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  p.noise_aware.reset();
  p.pruning.min_spread_m = 0.01;
  p.pruning.length = 4;
  p.sampling.stride_px = 4;
  return p;
}

// track_video of `frames` with the uniform scene flow `t` given for every step (at the frames'
// size): more than 20 tracks, each moving by exactly t per frame.
void vt_follow_uniform_flow(const std::vector<kintraj::rgbd_frame>& frames, const Eigen::Vector3d& t,
                            const kintraj::pipeline::video_tracking_params& p) {
  kintraj::scene_flow_field truth(frames[0].width(), frames[0].height());
  truth.vx.fill(static_cast<float>(t.x()));
  truth.vy.fill(static_cast<float>(t.y()));
  truth.vz.fill(static_cast<float>(t.z()));
  kintraj::io::vector_frame_source src(frames);
  const auto tracks = kintraj::pipeline::track_video(src, [&](std::size_t) { return truth; }, p);
  REQUIRE(tracks.size() > 20);
  for (const auto& tr : tracks)
    for (std::size_t i = 1; i < tr.size(); ++i) CHECK((tr.points[i] - tr.points[i - 1] - t).norm() < 1e-6);
}

}  // namespace

TEST_CASE("video_tracker with the absolute static test is the preset's solver feeding the plain dense tracker", "[pipeline]") {
  const Eigen::Vector3d t(0.012, -0.006, 0.0);
  const auto frames = translating_plane(7, t);
  kintraj::pipeline::video_tracking_params p = vt_plain_params();

  std::vector<kintraj::trajectory> mine, plain;
  auto to_mine = [&](kintraj::trajectory&& x) { mine.push_back(std::move(x)); };
  kintraj::pipeline::video_tracker<> tracker(p);
  CHECK(tracker.push(frames[0], to_mine) == nullptr);
  CHECK(tracker.live().empty());  // the tracker starts at the second frame (noise calibration)
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const kintraj::scene_flow_field* v = tracker.push(frames[i], to_mine);
    REQUIRE(v != nullptr);
    CHECK(v->width() == 96);
    CHECK_FALSE(tracker.live().empty());
  }
  tracker.finish(to_mine);
  CHECK(tracker.frames() == frames.size());
  CHECK(tracker.noise_scale() == 1.0);  // no noise model in use: nothing calibrated

  auto solver = kintraj::flow::make_solver(p.flow_preset);
  kintraj::track::dense_tracker<> reference(p.sampling, {}, p.pruning, p.tracker);
  auto to_plain = [&](kintraj::trajectory&& x) { plain.push_back(std::move(x)); };
  reference.push(frames[0], to_plain);
  for (std::size_t i = 1; i < frames.size(); ++i) reference.push(frames[i], solver.solve(frames[i - 1], frames[i]), nullptr, to_plain);
  reference.finish(to_plain);
  REQUIRE(mine.size() > 20);
  CHECK(vt_same_tracks(mine, plain));
  CHECK(tracker.statistics().seeded == reference.statistics().seeded);
}

TEST_CASE("video_tracker with the noise-aware test is noise_aware_pruning with the calibrated noise", "[pipeline]") {
  // Depth noise on a still plane: the calibration measures it, and the tracker then prunes
  // exactly as a dense tracker with noise_aware_pruning at that scale.
  auto frames = translating_plane(6, {0.02, 0.0, 0.0});
  std::uint64_t s = 7;
  for (auto& f : frames)
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        f.depth_m(x, y) += static_cast<float>(0.004 * ((static_cast<double>(s >> 11) / 9007199254740992.0) - 0.5));
      }
  kintraj::pipeline::video_tracking_params p;  // the default: noise-aware, calibrated
  p.pruning.length = 4;
  REQUIRE(p.noise_aware);
  kintraj::pipeline::video_tracker<> tracker(p);
  std::vector<kintraj::trajectory> mine, reference_out;
  auto to_mine = [&](kintraj::trajectory&& x) { mine.push_back(std::move(x)); };
  for (const auto& f : frames) tracker.push(f, to_mine);
  tracker.finish(to_mine);
  const double scale = kintraj::estimate_noise_scale(frames[0], frames[1], p.noise_aware->noise);
  REQUIRE(scale > 0);
  CHECK(tracker.noise_scale() == scale);

  kintraj::track::noise_aware_pruning pruning{p.pruning, *p.noise_aware};
  pruning.static_test.noise.scale *= scale;
  kintraj::track::dense_tracker<kintraj::track::grid_sampling, kintraj::track::median_flow_motion, kintraj::track::noise_aware_pruning>
      reference(p.sampling, {}, pruning, p.tracker);
  auto solver = kintraj::flow::make_solver(p.flow_preset);
  auto to_ref = [&](kintraj::trajectory&& x) { reference_out.push_back(std::move(x)); };
  reference.push(frames[0], to_ref);
  for (std::size_t i = 1; i < frames.size(); ++i) reference.push(frames[i], solver.solve(frames[i - 1], frames[i]), nullptr, to_ref);
  reference.finish(to_ref);
  CHECK(vt_same_tracks(mine, reference_out));
  CHECK(tracker.statistics().verdicts == reference.statistics().verdicts);
}

TEST_CASE("video_tracker with the seed test drops exactly the accepted tracks its seed pixel calls static", "[pipeline]") {
  // A person drawing a ring before a wall at 2 m, twice the Kinect v1 noise, the fixed camera:
  // with the seed test the tracker accepts the tracks it accepts without it, less those that
  // seed_pixel_test (at the calibrated noise) calls static over their own frames, and counts
  // those as static.
  kintraj::synth::sequence_spec s;
  s.motion.kind = kintraj::synth::gesture::ring;
  s.stage.distance_m = 1.2;
  s.wall_distance_m = 2.0;
  s.sensor = kintraj::synth::sensor_at(s.sensor, 2.0);
  const kintraj::synth::video v(s);
  std::vector<kintraj::rgbd_frame> frames;
  for (int i = 10; i < std::min(v.size(), 36); ++i) frames.push_back(v.frame(i));
  kintraj::pipeline::video_tracking_params with;
  with.static_camera = kintraj::flow::motion_region_params{};
  REQUIRE(with.seed_test);
  REQUIRE(with.uses_seed_test());
  kintraj::pipeline::video_tracking_params without = with;
  without.seed_test.reset();
  CHECK(with.key() != without.key());
  const auto run = [&](const kintraj::pipeline::video_tracking_params& p, kintraj::track::tracker_statistics& st, double& scale) {
    kintraj::pipeline::video_tracker<> tracker(p);
    std::vector<kintraj::trajectory> out;
    auto sink = [&](kintraj::trajectory&& x) { out.push_back(std::move(x)); };
    for (const auto& f : frames) tracker.push(f, sink);
    tracker.finish(sink);
    st = tracker.statistics();
    scale = tracker.noise_scale();
    return out;
  };
  kintraj::track::tracker_statistics st_with, st_without;
  double scale_with = 0, scale_without = 0;
  const auto kept = run(with, st_with, scale_with);
  const auto all = run(without, st_without, scale_without);
  REQUIRE(scale_with == scale_without);
  kintraj::track::seed_pixel_test test = *with.seed_test;
  test.noise.scale *= scale_with;
  std::vector<kintraj::trajectory> expected;
  for (const auto& t : all)
    if (!test.is_static(t, [&](std::size_t k) -> const kintraj::rgbd_frame& { return frames[static_cast<std::size_t>(t.start_frame) + k]; }))
      expected.push_back(t);
  INFO(all.size() << " tracks without the seed test, " << kept.size() << " with it, " << expected.size() << " expected");
  REQUIRE(all.size() > 50);
  CHECK(expected.size() < all.size());  // it removes some at this noise
  CHECK(vt_same_tracks(kept, expected));
  using kintraj::track::verdict;
  CHECK(st_with.judged(verdict::static_track) == st_without.judged(verdict::static_track) + (all.size() - kept.size()));
  CHECK(st_with.seeded == st_without.seeded);

  // Without the static camera the seed test is not used: same key, same tracks.
  kintraj::pipeline::video_tracking_params moving = with;
  moving.static_camera.reset();
  kintraj::pipeline::video_tracking_params moving_off = moving;
  moving_off.seed_test.reset();
  CHECK_FALSE(moving.uses_seed_test());
  CHECK(moving.key() == moving_off.key());
}

TEST_CASE("video_tracker follows given flows exactly and refuses a flow of another size", "[pipeline]") {
  const Eigen::Vector3d t(0.015, 0.0, 0.0);
  const auto frames = translating_plane(5, t);
  kintraj::pipeline::video_tracking_params p;
  p.noise_aware.reset();
  p.pruning.min_spread_m = 0.01;
  p.pruning.length = 3;
  vt_follow_uniform_flow(frames, t, p);

  kintraj::pipeline::video_tracker<> tracker(p);
  auto ignore = [](kintraj::trajectory&&) {};
  tracker.push(frames[0], ignore);
  CHECK_THROWS_WITH(tracker.push(frames[1], kintraj::scene_flow_field(48, 36), ignore), Catch::Contains("48x36"));
}

TEST_CASE("video_tracker with max_width tracks the shrunk frames and gives the input's pixels", "[pipeline]") {
  // The law: tracking W x H frames with max_width is tracking flow::downscale of them at their
  // own size, with each track pixel mapped back by u = (u' + 0.5) W / W' - 0.5.
  const Eigen::Vector3d t(0.012, -0.006, 0.0);
  const auto frames = translating_plane(6, t, 192, 144);
  kintraj::pipeline::video_tracking_params p = vt_plain_params();
  p.max_width = 100;  // 192 / 2 = 96 <= 100: factor 2
  kintraj::pipeline::video_tracking_params at_size = p;
  at_size.max_width = 0;

  std::vector<kintraj::trajectory> big, small;
  kintraj::pipeline::video_tracker<> shrinking(p), reference(at_size);
  auto to_big = [&](kintraj::trajectory&& x) { big.push_back(std::move(x)); };
  auto to_small = [&](kintraj::trajectory&& x) { small.push_back(std::move(x)); };
  for (const auto& f : frames) {
    const kintraj::scene_flow_field* v = shrinking.push(f, to_big);
    reference.push(kintraj::flow::downscale(f, {96, 72}), to_small);
    CHECK(shrinking.last_frame().width() == 96);
    if (v) CHECK(v->width() == 96);
  }
  shrinking.finish(to_big);
  reference.finish(to_small);
  CHECK(shrinking.input_size() == kintraj::flow::frame_size{192, 144});
  CHECK(shrinking.working_size() == kintraj::flow::frame_size{96, 72});
  CHECK(reference.working_size() == reference.input_size());
  REQUIRE(small.size() > 20);
  REQUIRE(big.size() == small.size());
  double worst = 0;  // the input camera projects each point onto its reported pixel
  for (std::size_t k = 0; k < big.size(); ++k) {
    REQUIRE(big[k].points == small[k].points);
    REQUIRE(big[k].pixels.size() == small[k].pixels.size());
    for (std::size_t i = 0; i < big[k].pixels.size(); ++i) {
      CHECK(big[k].pixels[i].x() == Approx((small[k].pixels[i].x() + 0.5f) * 2.f - 0.5f));
      CHECK(big[k].pixels[i].y() == Approx((small[k].pixels[i].y() + 0.5f) * 2.f - 0.5f));
      const Eigen::Vector2d u = frames[0].camera.project(big[k].points[i]);
      worst = std::max(worst, (u - big[k].pixels[i].cast<double>()).norm());
    }
  }
  CHECK(worst < 0.05);
  // A live track in the input's pixels, as a finished one.
  kintraj::pipeline::video_tracker<> live(p);
  for (int i = 0; i < 3; ++i) live.push(frames[i], to_big);
  REQUIRE_FALSE(live.live().empty());
  const kintraj::trajectory& l = live.live().front();
  CHECK(live.in_input_pixels(l).pixels.back().x() == Approx((l.pixels.back().x() + 0.5f) * 2.f - 0.5f));
  // A frame of another size is named by the input's sizes; a flow at the input's size is shrunk.
  CHECK_THROWS_WITH(live.push(kintraj::flow::downscale(frames[3], {96, 72}), to_big),
                    Catch::Contains("96x72") && Catch::Contains("192x144"));
  // A bad input frame is refused before it is shrunk, naming its own pixel (a zero depth that
  // the block mean would hide).
  auto zero_depth = frames[4];
  zero_depth.depth_m(101, 37) = 0.f;
  CHECK_THROWS_WITH(live.push(zero_depth, to_big), Catch::Contains("(101, 37)"));
  vt_follow_uniform_flow(frames, t, p);  // given at the input's size: shrunk as the frames are
}

TEST_CASE("video_tracker refuses bad settings and a one-frame video", "[pipeline]") {
  kintraj::pipeline::video_tracking_params bad;
  bad.sampling.stride_px = 0;
  CHECK_THROWS_WITH(kintraj::pipeline::video_tracker<>(bad), Catch::Contains("stride_px"));
  bad = {};
  bad.pruning.length = -1;
  CHECK_THROWS_AS(kintraj::pipeline::video_tracker<>(bad), kintraj::invalid_argument);
  bad = {};
  bad.max_width = 16;
  CHECK_THROWS_WITH(kintraj::pipeline::video_tracker<>(bad), Catch::Contains("max_width"));
  kintraj::pipeline::video_tracker<> one;
  auto ignore = [](kintraj::trajectory&&) {};
  one.push(translating_plane(1, {0, 0, 0})[0], ignore);
  CHECK_THROWS_WITH(one.finish(ignore), Catch::Contains("one-frame"));
}

TEST_CASE("one tracker default: online recognition tracks with the settings of track_video and of the sequence provider", "[pipeline]") {
  // The key holds every setting, so equal keys are equal settings.
  CHECK(kintraj::pipeline::online_params{}.tracking.key() == kintraj::pipeline::video_tracking_params{}.key());
}

TEST_CASE("the gesture pipeline's tracking of a sequence folder, from the headers alone", "[pipeline][slow]") {
  // What kintraj_gesture does with a sequence manifest entry (pipeline::rgbd_sequence_provider
  // with the default settings), what kintraj_track does (track_video over the folder) and a
  // stream through video_tracker (online recognition) give the same trajectories of a
  // rendered 160x120 gesture, and they follow the hand.
  temp_dir tmp;
  kintraj::synth::sequence_spec spec;
  spec.motion.kind = kintraj::synth::gesture::ring;
  spec.width = 160;
  spec.height = 120;
  spec.fps = 10;
  const kintraj::synth::video v(spec);
  const auto dir = tmp / "ring";
  std::filesystem::create_directories(dir / "rgb");
  std::filesystem::create_directories(dir / "depth");
  kintraj::io::write_camera(dir / "camera.yaml", spec.camera(), spec.fps);
  for (int i = 0; i < v.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    kintraj::io::write_rgbd_frame(dir / "rgb" / name, dir / "depth" / name, v.frame(i));
  }

  const auto provided = kintraj::pipeline::rgbd_sequence_provider({}, {}, 10.0).tracks(dir);
  kintraj::io::rgbd_sequence seq(dir);
  const auto tracked = kintraj::pipeline::track_video(seq);
  kintraj::io::rgbd_sequence stream(dir);
  kintraj::pipeline::video_tracker<> tracker(kintraj::pipeline::online_params{}.tracking);
  std::vector<kintraj::trajectory> streamed;
  auto sink = [&](kintraj::trajectory&& x) { streamed.push_back(std::move(x)); };
  while (auto f = stream.next()) tracker.push(std::move(*f), sink);
  tracker.finish(sink);

  INFO(provided.size() << " tracks");
  REQUIRE(provided.size() >= 3);
  CHECK(vt_same_tracks(provided, tracked));
  CHECK(vt_same_tracks(provided, streamed));
  // The accepted tracks move (the static test), by at least a centimetre end to end on average.
  double travel = 0;
  for (const auto& t : provided) travel += (t.points.back() - t.points.front()).norm();
  CHECK(travel / static_cast<double>(provided.size()) > 0.01);
}

TEST_CASE("video_tracking_params::describe names every setting the programs expose", "[pipeline]") {
  kintraj::pipeline::video_tracking_params p;
  CHECK(p.describe() ==
        "flow preset fast, track stride 5 px, track length 15 frames, static test noise (Kinect v1 noise model, calibrated on "
        "frames 0 and 1), static camera off, max width 320 px");
  p.flow_preset = kintraj::flow::preset::realtime;
  p.sampling.stride_px = 4;
  p.pruning.length = 10;
  p.pruning.min_spread_m = 0.02;
  p.noise_aware.reset();
  p.static_camera = kintraj::flow::motion_region_params{};
  p.max_width = 0;
  CHECK(p.describe() ==
        "flow preset realtime, track stride 4 px, track length 10 frames, static test spread (min spread 0.02 m), static camera on "
        "(seed test on), max width off");
  p.static_camera->noise = kintraj::sensor_noise{};
  CHECK(p.describe().find("static camera on (region noise on, seed test on)") != std::string::npos);
  p.seed_test.reset();
  CHECK(p.describe().find("static camera on (region noise on, seed test off)") != std::string::npos);
}
