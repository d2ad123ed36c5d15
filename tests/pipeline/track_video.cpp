#include "kintraj/pipeline/track_video.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include <catch2/catch.hpp>

#include "kintraj/io/vector_frame_source.hpp"
#include "pipeline/planes.hpp"
#include "kintraj/synth/video.hpp"
#include "kintraj/synth/variation.hpp"

namespace {

using kintraj::testing_support::translating_plane;

// The settings of the plane tests: the realtime flow and the absolute 1 cm static test (the
// plane moves 13 mm a frame, under a pixel at this size, which the default noise-aware test,
// judging lateral motion in the image, and its 3 cm spread would both call static).
kintraj::pipeline::video_tracking_params plane_tracking(int length) {
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  p.noise_aware.reset();
  p.pruning.min_spread_m = 0.01;
  p.pruning.length = length;
  return p;
}

}  // namespace

TEST_CASE("track_video follows a translating plane with its true motion", "[pipeline]") {
  const Eigen::Vector3d t(0.012, -0.006, 0.0);  // 13 mm per frame: moving, not static
  kintraj::io::vector_frame_source src(translating_plane(8, t));
  const auto p = plane_tracking(5);
  std::size_t observed = 0, flows = 0, live_after_1 = 0;
  const auto tracks = kintraj::pipeline::track_video(src, p, [&](const kintraj::pipeline::video_step& s) {
    CHECK(s.index == observed++);
    flows += s.flow != nullptr;
    if (s.index == 1) live_after_1 = s.live.size();
    CHECK(s.statistics.frames == (s.index == 0 ? 0 : s.index + 1));
  });
  CHECK(live_after_1 > 20);
  CHECK(observed == 8);
  CHECK(flows == 7);
  REQUIRE(tracks.size() > 20);
  double worst = 0;
  for (const auto& tr : tracks) {
    REQUIRE(tr.size() >= 2);
    for (std::size_t i = 1; i < tr.size(); ++i) worst = std::max(worst, (tr.points[i] - tr.points[i - 1] - t).norm());
  }
  CHECK(worst < 2e-3);  // metres per step; the motion is 13.4 mm per frame
}

TEST_CASE("track_video rejects empty, one-frame and size-changing videos", "[pipeline]") {
  kintraj::io::vector_frame_source none(std::vector<kintraj::rgbd_frame>{});
  CHECK_THROWS_WITH(kintraj::pipeline::track_video(none), Catch::Contains("no frames"));
  kintraj::io::vector_frame_source one(translating_plane(1, {0, 0, 0}));
  CHECK_THROWS_WITH(kintraj::pipeline::track_video(one), Catch::Contains("one-frame"));
  auto frames = translating_plane(2, {0, 0, 0});
  frames.push_back(translating_plane(1, {0, 0, 0}, 64, 48)[0]);
  kintraj::io::vector_frame_source mixed(std::move(frames));
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  CHECK_THROWS_WITH(kintraj::pipeline::track_video(mixed, p), Catch::Contains("64x48"));
}

TEST_CASE("track_video goes on past frames without depth: no flow there, tracks resume after", "[pipeline]") {
  // A clip whose first frame comes before the depth stream, and a dropout at frame 4.
  const Eigen::Vector3d t(0.012, -0.006, 0.0);
  auto frames = translating_plane(9, t);
  for (const int k : {0, 4})
    for (int y = 0; y < frames[static_cast<std::size_t>(k)].height(); ++y)
      for (int x = 0; x < frames[static_cast<std::size_t>(k)].width(); ++x)
        frames[static_cast<std::size_t>(k)].depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  kintraj::io::vector_frame_source src(std::move(frames));
  const auto p = plane_tracking(3);
  std::vector<bool> flowed;
  std::vector<kintraj::trajectory> tracks;
  REQUIRE_NOTHROW(tracks = kintraj::pipeline::track_video(src, p, [&](const kintraj::pipeline::video_step& s) {
    if (s.index > 0) flowed.push_back(s.flow->valid(48, 36));
  }));
  REQUIRE(flowed.size() == 8);
  CHECK_FALSE(flowed[0]);  // 0 -> 1: frame 0 has no depth
  CHECK(flowed[1]);
  CHECK_FALSE(flowed[4]);  // 4 -> 5
  CHECK(flowed[5]);
  REQUIRE_FALSE(tracks.empty());
  for (const auto& tr : tracks) {
    // No track holds a depthless frame, none crosses the dropout, and each moves truly.
    CHECK(tr.start_frame >= 1);
    CHECK((tr.end_frame() <= 4 || tr.start_frame >= 5));
    for (std::size_t i = 1; i < tr.size(); ++i) CHECK((tr.points[i] - tr.points[i - 1] - t).norm() < 2e-3);
  }
}

TEST_CASE("track_video of a static scene accepts no tracks", "[pipeline]") {
  for (const bool noise_aware : {true, false}) {
    kintraj::io::vector_frame_source src(translating_plane(6, {0, 0, 0}));
    auto p = plane_tracking(4);
    if (noise_aware) p.noise_aware = kintraj::pipeline::video_tracking_params{}.noise_aware;  // the default test
    CHECK(kintraj::pipeline::track_video(src, p).empty());
  }
}

namespace {

// A rendered gesture (kintraj/synth, the demo's renderer) as a frame source over frames [first, last).
struct rendered_frames {
  const kintraj::synth::video* v;
  int i, last;
  std::optional<kintraj::rgbd_frame> next() {
    if (i >= last) return std::nullopt;
    return v->frame(i++);
  }
};

// Accepted tracks of a rendered video, split by the surface their first pixel sees in the
// noise-free render: static (wall, floor) or the body; body tracks count as moving when the
// true path of their material point has an RMS spread of at least 1 cm (the old static threshold).
struct surface_counts {
  std::size_t total = 0, on_static = 0, moving = 0;
};

// `flows`: the scene flows of frames [first, last) (flows[i] into frame first + i; flows[0]
// unused).  When empty, they are solved with `p` and stored there; when given, the tracker
// reads them instead of solving them again (the settings compared below differ in their
// static tests only, so they share one flow per frame: a third of the solver's work).
surface_counts count_surfaces(const kintraj::synth::video& v, int first, int last, const kintraj::pipeline::video_tracking_params& p,
                              std::vector<kintraj::scene_flow_field>& flows) {
  using kintraj::synth::video;
  rendered_frames src{&v, first, last};
  std::vector<kintraj::trajectory> tracks;
  if (flows.empty()) {
    tracks = kintraj::pipeline::track_video(src, p, [&](const kintraj::pipeline::video_step& s) {
      flows.push_back(s.flow ? *s.flow : kintraj::scene_flow_field{});
    });
  } else {
    REQUIRE(flows.size() == static_cast<std::size_t>(last - first));
    tracks = kintraj::pipeline::track_video(src, kintraj::pipeline::flow_reader([&](std::size_t i) { return flows.at(i); }), p);
  }
  surface_counts c;
  c.total = tracks.size();
  // One clean render per start frame, not per track: at x2 noise the absolute test keeps
  // thousands of tracks, and rendering for each one made this test take minutes.
  std::map<int, kintraj::synth::render_buffers> renders;
  for (const auto& t : tracks) {
    auto [it, fresh] = renders.try_emplace(first + t.start_frame);
    if (fresh) v.render_clean(it->first, it->second);
    const auto& clean = it->second;
    const int x = static_cast<int>(std::lround(t.pixels.front().x())), y = static_cast<int>(std::lround(t.pixels.front().y()));
    const int part = clean.part(x, y);
    if (part < 0 || part == video::wall_part || part == video::floor_part) {
      ++c.on_static;
      continue;
    }
    const Eigen::Vector3d local = clean.local(x, y).cast<double>();
    std::vector<Eigen::Vector3d> truth;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      truth.push_back(v.scene_at(first + t.start_frame + static_cast<int>(i)).parts[static_cast<std::size_t>(part)].to_camera(local));
      mean += truth.back();
    }
    mean /= static_cast<double>(truth.size());
    double ss = 0;
    for (const auto& q : truth) ss += (q - mean).squaredNorm();
    c.moving += std::sqrt(ss / static_cast<double>(truth.size())) >= 0.01;
  }
  return c;
}

}  // namespace

TEST_CASE("track_video with the noise-aware and seed-pixel tests keeps static surfaces out under Kinect v1 noise", "[track][slow]") {
  // A person drawing a ring in front of a wall at 1.5, 2 and 3 m (person at 0.6 times that)
  // and at 4 m (person at 2.5 m), the demo's static-camera motion region, the Kinect v1 model
  // at 1 and 2 times its noise; "moving" tracks are those on the body whose material point
  // truly moves >= 1 cm RMS.
  // Measured (docs/trajectories.md): the noise-aware test alone keeps 1.6 % and 2.6 % of its
  // tracks on the wall and floor at x1 (the absolute 1 cm: 4.6 % and 96 %), but 20 % and 80 %
  // at x2: wall points the noisy flow drags along beside the moving arm, which no test on the
  // track's own path tells from lateral motion.  The seed-pixel test (on by default with the
  // static camera) sees that their first pixel never changes: at 2 and 4 m 0.8 % and 0 % at
  // x1, 1.5 % and 0 % at x2, with every moving track kept (with its first bound, z 3.09 per
  // frame instead of 3.38 per track, 1.8 % and 8.7 %, 2 of 23, at x2: false changes at the
  // normal model's rate); at 1.5 and 3 m 1.5 % and 2.9 % at x1, 3.9 % and 1.3 % at x2.
  for (const double wall : {1.5, 2.0, 3.0, 4.0})
    for (const double scale : {1.0, 2.0}) {
      kintraj::synth::sequence_spec s;
      s.motion.kind = kintraj::synth::gesture::ring;
      s.stage.distance_m = wall == 4.0 ? 2.5 : 0.6 * wall;
      s.wall_distance_m = wall;
      s.sensor = kintraj::synth::sensor_at(s.sensor, scale);
      const kintraj::synth::video v(s);
      const int first = 10, last = std::min(v.size(), 70);
      kintraj::pipeline::video_tracking_params absolute;
      absolute.flow_preset = kintraj::flow::preset::fast;
      absolute.static_camera = kintraj::flow::motion_region_params{};
      absolute.noise_aware.reset();
      absolute.seed_test.reset();
      absolute.pruning.min_spread_m = 0.01;
      kintraj::pipeline::video_tracking_params aware = absolute;
      aware.noise_aware = kintraj::track::noise_static_test{};
      kintraj::pipeline::video_tracking_params seed = aware;
      seed.seed_test = kintraj::track::seed_pixel_test{};
      std::vector<kintraj::scene_flow_field> flows;
      const auto before = count_surfaces(v, first, last, absolute, flows), after = count_surfaces(v, first, last, aware, flows),
                 both = count_surfaces(v, first, last, seed, flows);
      INFO("wall " << wall << " m, noise x" << scale << ": absolute 1 cm " << before.total << " tracks, " << before.on_static
                   << " static, " << before.moving << " moving; noise-aware " << after.total << ", " << after.on_static << ", "
                   << after.moving << "; with the seed test " << both.total << ", " << both.on_static << ", " << both.moving);
      const auto share = [](const surface_counts& c) { return static_cast<double>(c.on_static) / static_cast<double>(c.total); };
      REQUIRE(both.total > 10);
      // The noise-aware test alone, at the two walls it was introduced with (nearer, the
      // absolute 1 cm is already above the noise and the two differ less: at 1.5 m and x2 they
      // keep 223 and 396 static tracks; at 3 m and x1 the noise-aware one 7.4 %).
      if (wall == 2.0 || wall == 4.0) {
        if (scale == 1.0) {
          CHECK(share(after) <= 0.05);
          CHECK(after.moving >= 0.9 * static_cast<double>(before.moving));
        } else {
          CHECK(share(after) <= 0.95 * share(before));
          CHECK(after.on_static * 10 <= before.on_static);
          CHECK(after.moving >= 0.8 * static_cast<double>(before.moving));
        }
      }
      // The default with a fixed camera, the seed test on: few static tracks at every wall and
      // either noise (the issue's <= 5 %), the moving ones kept.
      CHECK(share(both) <= 0.05);
      CHECK(both.moving >= 0.9 * static_cast<double>(after.moving));
    }
}

TEST_CASE("track_video with the noise-aware test finds tracks in every gesture at its smallest amplitude under x2 noise", "[track][slow]") {
  // No gesture may be recognised by the absence of tracks: each of the renderer's five gestures,
  // at its smallest documented amplitude (person 0.8 x repetition 0.9, docs/synth.md), slow
  // (speed 0.8), the person at the far end of the range (2.5 m, wall at 4 m), twice the Kinect v1 noise.
  for (const auto g : kintraj::synth::all_gestures) {
    kintraj::synth::sequence_spec s;
    s.motion.kind = g;
    s.motion.amplitude = 0.72;
    s.motion.speed = 0.8;
    s.stage.distance_m = 2.5;
    s.wall_distance_m = 4.0;
    s.sensor = kintraj::synth::sensor_at(s.sensor, 2.0);
    const kintraj::synth::video v(s);
    double hand_moves = 0;
    for (const auto& h : v.hand_paths())
      for (const auto& p : h.points) hand_moves = std::max(hand_moves, (p - h.points.front()).norm());
    kintraj::pipeline::video_tracking_params p;
    p.flow_preset = kintraj::flow::preset::fast;
    p.static_camera = kintraj::flow::motion_region_params{};
    p.noise_aware = kintraj::track::noise_static_test{};
    rendered_frames src{&v, 0, v.size()};
    const auto tracks = kintraj::pipeline::track_video(src, p);
    INFO(kintraj::synth::to_string(g) << ": the hand moves " << hand_moves << " m, " << tracks.size() << " tracks");
    REQUIRE(hand_moves >= 0.05);
    CHECK(tracks.size() >= 3);
  }
}
