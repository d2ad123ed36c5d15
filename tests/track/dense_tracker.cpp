#include "kintraj/track/dense_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include <catch2/catch.hpp>

#include "track/render.hpp"

using namespace kintraj;
using namespace kintraj::track;
using testing_support::layered_scene;
using testing_support::planar_layer;

using kintraj::testing_support::nan_f;
namespace {

// A textured disc of radius 0.4 m, 1.5 m away, tilted 0.5 rad about x, turning 0.03 rad per
// frame about its normal, in front of a static wall at 2.5 m.
struct disc_fixture {
  layered_scene scene;
  planar_layer disc = testing_support::turning_disc({0, 0, 1.5}, 0.4, 0.5, 0.03);
  disc_fixture() {
    scene.layers.push_back(testing_support::background_wall(2.5));
    scene.layers.push_back(disc);
  }
  // On the disc and at least 2 cm (about 3.5 px) inside its rim, where the 3 x 3 median
  // window sees the disc only.
  bool interior(const trajectory& t) const {
    const Eigen::Vector3d q = t.points.front() - disc.centre;
    return std::abs(q.dot(disc.normal())) < 1e-3 && q.norm() < disc.radius - 0.02;
  }
  // The exact position of the track's material point at its i-th frame.
  Eigen::Vector3d truth(const trajectory& t, std::size_t i) const {
    return disc.centre + disc.rotation(static_cast<double>(i)) * (t.points.front() - disc.centre);
  }
};

struct error_stats {
  double mean_m = 0, max_m = 0, max_radius_m = 0;
  std::size_t tracks = 0;
};

error_stats disc_errors(const disc_fixture& fx, const std::vector<trajectory>& tracks) {
  error_stats e;
  std::size_t n = 0;
  for (const auto& t : tracks) {
    if (!fx.interior(t)) continue;
    ++e.tracks;
    const double r0 = (t.points.front() - fx.disc.centre).norm();
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      const double err = (t.points[i] - fx.truth(t, i)).norm();
      e.mean_m += err;
      e.max_m = std::max(e.max_m, err);
      e.max_radius_m = std::max(e.max_radius_m, std::abs((t.points[i] - fx.disc.centre).norm() - r0));
      ++n;
    }
  }
  if (n) e.mean_m /= static_cast<double>(n);
  return e;
}

std::size_t interior_seeds(const disc_fixture& fx, const rgbd_frame& f0) {
  const grid_sampling s;
  std::size_t n = 0;
  for (const auto& px : s.seed(f0, cell_grid(f0.width(), f0.height(), s.stride()))) {
    trajectory t;
    t.points.push_back(f0.camera.back_project(px.x(), px.y(), f0.depth_m(int(px.x()), int(px.y()))));
    n += fx.interior(t) ? 1 : 0;
  }
  return n;
}

layered_scene wall_scene(double z, const Eigen::Vector3d& velocity) {
  layered_scene sc;
  auto wall = testing_support::background_wall(z);
  wall.velocity = velocity;
  sc.layers.push_back(wall);
  return sc;
}

bool same(const std::vector<trajectory>& a, const std::vector<trajectory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].id != b[i].id || a[i].start_frame != b[i].start_frame || a[i].points != b[i].points ||
        a[i].pixels != b[i].pixels)
      return false;
  return true;
}
}  // namespace

TEST_CASE("a turning disc gives arcs of the right radius and angle with the exact scene flow", "[track]") {
  const disc_fixture fx;
  const auto frames = fx.scene.frames(16);
  const auto flows = fx.scene.flows(16);
  dense_tracker<> tracker;
  const auto tracks = track_sequence(tracker, frames, flows);
  const auto e = disc_errors(fx, tracks);
  INFO("interior tracks " << e.tracks << ", mean error " << e.mean_m << " m, max " << e.max_m);
  // Only the frame-0 seeds can reach L = 15 steps in 16 frames.
  CHECK(e.tracks >= 0.9 * static_cast<double>(interior_seeds(fx, frames[0])));
  CHECK(e.max_m < 1.5e-3);
  CHECK(e.max_radius_m < 1.0e-3);
  for (const auto& t : tracks) {
    CHECK(t.size() == 16u);
    CHECK(t.pixels.size() == t.size());
    CHECK(t.start_frame == 0);
    if (!fx.interior(t)) continue;
    const Eigen::Vector3d a = t.points.front() - fx.disc.centre, b = t.points.back() - fx.disc.centre;
    if (a.norm() < 0.1) continue;  // the angle is ill-conditioned near the centre
    CHECK(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) == Approx(15 * 0.03).margin(0.02));
  }
  CHECK(tracker.statistics().judged(verdict::static_track) > 0);  // the wall
}

TEST_CASE("with noisy flow the disc arcs stay close and depth correction beats trusting the flow", "[track]") {
  const disc_fixture fx;
  const auto frames = fx.scene.frames(16);
  auto flows = fx.scene.flows(16);
  for (std::size_t i = 0; i < flows.size(); ++i)
    testing_support::add_flow_noise(flows[i], 0.003, 100 + static_cast<std::uint32_t>(i));
  median_flow_motion observed, trusted;
  trusted.update = depth_update::flow;
  dense_tracker<> a({}, observed), b({}, trusted);
  const auto ea = disc_errors(fx, track_sequence(a, frames, flows));
  const auto eb = disc_errors(fx, track_sequence(b, frames, flows));
  INFO("observed: " << ea.tracks << " tracks, mean " << ea.mean_m << " m; flow: " << eb.tracks << " tracks, mean "
                    << eb.mean_m << " m");
  CHECK(ea.tracks > 150);
  CHECK(ea.mean_m < 6e-3);  // sigma 3 mm per component per pixel, 15 steps
  CHECK(ea.mean_m < eb.mean_m);
}

TEST_CASE("a static scene leaves no accepted tracks", "[track]") {
  disc_fixture fx;
  fx.scene.layers[1].omega = 0;
  const auto frames = fx.scene.frames(20);
  auto flows = fx.scene.flows(20);
  for (std::size_t i = 0; i < flows.size(); ++i)
    testing_support::add_flow_noise(flows[i], 0.0005, 7 + static_cast<std::uint32_t>(i));
  for (const int length : {15, 0}) {
    trajectory_pruning p;
    p.length = length;
    dense_tracker<> tracker({}, {}, p);
    CHECK(track_sequence(tracker, frames, flows).empty());
    CHECK(tracker.statistics().judged(verdict::static_track) > 1000);
  }
}

TEST_CASE("an injected flow spike makes the tracks through it erratic", "[track]") {
  const auto sc = wall_scene(2.0, {0.004, 0, 0});
  const auto frames = sc.frames(16);
  auto flows = sc.flows(16);
  for (int y = 40; y < 100; ++y)
    for (int x = 40; x < 100; ++x) flows[7].vx(x, y) += 0.14f;  // 140 mm in one frame
  dense_tracker<> tracker({}, {}, {}, {crowding::keep_all});
  const auto tracks = track_sequence(tracker, frames, flows);
  CHECK(tracker.statistics().judged(verdict::erratic) > 50);
  CHECK(tracks.size() > 1000);
  for (const auto& t : tracks)
    for (std::size_t i = 1; i < t.size(); ++i) CHECK((t.points[i] - t.points[i - 1]).norm() < 0.05);
}

TEST_CASE("tracks stop where an occluder hides them instead of jumping onto it", "[track]") {
  layered_scene sc = wall_scene(2.0, {0.008, 0, 0});
  planar_layer occluder;
  occluder.centre = {0, 0, 1.0};
  occluder.half_u = 0.1;
  occluder.half_v = 0.2;
  occluder.texture_phase = 2.0;
  sc.layers.push_back(occluder);
  const int n = 30;
  const auto frames = sc.frames(n);
  const auto flows = sc.flows(n);
  for (const auto mode : {depth_update::observed, depth_update::flow}) {
    median_flow_motion m;
    m.update = mode;
    trajectory_pruning p;
    p.length = 0;
    dense_tracker<> tracker({}, m, p);
    const auto tracks = track_sequence(tracker, frames, flows);
    CHECK(tracker.statistics().stopped(stop_reason::occluded) > 20);
    std::size_t hidden_ends = 0;
    for (const auto& t : tracks) {
      for (std::size_t i = 0; i < t.size(); ++i) {
        const auto& f = frames[static_cast<std::size_t>(t.start_frame) + i];
        const float seen = f.depth_m(static_cast<int>(std::lround(t.pixels[i].x())), static_cast<int>(std::lround(t.pixels[i].y())));
        CHECK(std::abs(seen - t.points[i].z()) < 0.05);
      }
      if (t.end_frame() < n && std::abs(t.points.back().z() - 2.0) < 0.01) {
        const Eigen::Vector2d next = frames[0].camera.project(t.points.back() + Eigen::Vector3d(0.008, 0, 0));
        const float z = frames[static_cast<std::size_t>(t.end_frame())].depth_m(static_cast<int>(std::lround(next.x())),
                                                                                 static_cast<int>(std::lround(next.y())));
        hidden_ends += z < 1.5f ? 1 : 0;
      }
    }
    CHECK(hidden_ends > 20);
  }
}

TEST_CASE("streaming frame by frame gives the same trajectories as the batch call", "[track]") {
  const disc_fixture fx;
  const int n = 24;
  const auto frames = fx.scene.frames(n);
  auto flows = fx.scene.flows(n);
  std::vector<scene_flow_field> backward;
  for (int t = 0; t + 1 < n; ++t) backward.push_back(fx.scene.backward_flow(t));
  for (std::size_t i = 0; i < flows.size(); ++i)
    testing_support::add_flow_noise(flows[i], 0.002, 40 + static_cast<std::uint32_t>(i));
  trajectory_pruning p;
  p.length = 8;
  dense_tracker<> batch_tracker({}, {}, p);
  const auto batch = track_sequence(batch_tracker, frames, flows, backward);
  REQUIRE(batch.size() > 500);

  dense_tracker<> stream({}, {}, p);
  std::vector<trajectory> by_sink, by_return;
  std::vector<int> emitted_at;
  auto sink = [&](trajectory&& t) {
    emitted_at.push_back(stream.frame_index());
    by_sink.push_back(std::move(t));
  };
  stream.push(frames[0], sink);
  for (int t = 1; t < n; ++t) stream.push(frames[static_cast<std::size_t>(t)], flows[static_cast<std::size_t>(t - 1)], &backward[static_cast<std::size_t>(t - 1)], sink);
  const std::size_t before_finish = by_sink.size();
  stream.finish(sink);
  CHECK(same(batch, by_sink));
  CHECK(before_finish > 0);  // tracks came out while streaming, not only at the end
  for (std::size_t i = 0; i < before_finish; ++i) CHECK(emitted_at[i] == by_sink[i].end_frame() - 1 + (by_sink[i].size() < 9 ? 1 : 0));

  dense_tracker<> returning({}, {}, p);
  auto out = returning.push(frames[0]);
  by_return.insert(by_return.end(), out.begin(), out.end());
  for (int t = 1; t < n; ++t) {
    out = returning.push(frames[static_cast<std::size_t>(t)], flows[static_cast<std::size_t>(t - 1)], &backward[static_cast<std::size_t>(t - 1)]);
    by_return.insert(by_return.end(), out.begin(), out.end());
  }
  out = returning.finish();
  by_return.insert(by_return.end(), out.begin(), out.end());
  CHECK(same(batch, by_return));
  CHECK(returning.live().empty());
}

TEST_CASE("live tracks stay bounded by the grid where the flow converges", "[track]") {
  const auto sc = wall_scene(1.0, {0, 0, 0.05});  // receding: the image contracts
  const int n = 20;
  const auto frames = sc.frames(n);
  const auto flows = sc.flows(n);
  const int stride = 5;
  const cell_grid empty(sc.width, sc.height, stride);
  std::map<crowding, int> worst_per_cell;
  for (const auto rule : {crowding::one_per_cell, crowding::min_separation, crowding::keep_all}) {
    trajectory_pruning p;
    p.length = 0;
    dense_tracker<> tracker({}, {}, p, {rule});
    tracker.push(frames[0]);
    int worst = 0;
    for (int t = 1; t < n; ++t) {
      tracker.push(frames[static_cast<std::size_t>(t)], flows[static_cast<std::size_t>(t - 1)]);
      cell_grid g(sc.width, sc.height, stride);
      std::vector<Eigen::Vector2f> at;
      for (const auto& tr : tracker.live()) {
        const auto c = g.mark(tr.pixels.back().x(), tr.pixels.back().y());
        REQUIRE(c >= 0);
        worst = std::max(worst, g.count(c));
        at.push_back(tr.pixels.back());
      }
      if (rule == crowding::one_per_cell) CHECK(tracker.live().size() <= empty.cell_count());
      if (rule == crowding::min_separation) {
        CHECK(static_cast<double>(tracker.live().size()) <= 8 / std::sqrt(3.0) * static_cast<double>(empty.cell_count()));
        for (std::size_t i = 0; i < at.size(); ++i)
          for (std::size_t j = i + 1; j < at.size(); ++j)
            if (std::abs(at[i].x() - at[j].x()) < 3 && std::abs(at[i].y() - at[j].y()) < 3)
              REQUIRE((at[i] - at[j]).norm() >= 0.5f * stride - 1e-4f);
      }
    }
    worst_per_cell[rule] = worst;
    if (rule != crowding::keep_all) CHECK(tracker.statistics().stopped(stop_reason::crowded) > 100);
  }
  CHECK(worst_per_cell[crowding::one_per_cell] == 1);
  CHECK(worst_per_cell[crowding::keep_all] > 1);  // without a rule they do pile up
}

TEST_CASE("a track that leaves the image stops at its edge", "[track]") {
  const auto sc = wall_scene(2.0, {0.02, 0, 0});  // 2.6 px per frame to the right
  const int n = 20;
  const auto frames = sc.frames(n);
  const auto flows = sc.flows(n);
  trajectory_pruning p;
  p.length = 0;
  dense_tracker<> tracker({}, {}, p);
  const auto tracks = track_sequence(tracker, frames, flows);
  CHECK(tracker.statistics().stopped(stop_reason::left_image) > 100);
  std::size_t at_edge = 0;
  for (const auto& t : tracks)
    for (const auto& px : t.pixels) {
      CHECK(px.x() >= 0);
      CHECK(px.x() <= sc.width - 1);
      CHECK(px.y() >= 0);
      CHECK(px.y() <= sc.height - 1);
    }
  for (const auto& t : tracks)
    if (t.end_frame() < n) {
      const Eigen::Vector2d next = frames[0].camera.project(t.points.back() + Eigen::Vector3d(0.02, 0, 0));
      at_edge += next.x() > sc.width - 1 ? 1 : 0;
    }
  CHECK(at_edge > 100);
}

TEST_CASE("a track stops where the scene flow is NaN", "[track]") {
  const auto sc = wall_scene(2.0, {0.01, 0, 0});  // 1.3 px per frame to the right
  const int n = 30;
  const auto frames = sc.frames(n);
  auto flows = sc.flows(n);
  for (auto& f : flows)
    for (int y = 0; y < f.height(); ++y)
      for (int x = 150; x <= 170; ++x) f.set(x, y, {nan_f, nan_f, nan_f});
  trajectory_pruning p;
  p.length = 0;
  dense_tracker<> tracker({}, {}, p);
  const auto tracks = track_sequence(tracker, frames, flows);
  CHECK(tracker.statistics().stopped(stop_reason::no_flow) > 100);
  std::size_t ending_at_band = 0;
  for (const auto& t : tracks) {
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      const long x = std::lround(t.pixels[i].x());
      CHECK((x < 150 || x > 170));
    }
    const long last = std::lround(t.pixels.back().x());
    ending_at_band += (last >= 148 && last <= 150) ? 1 : 0;
  }
  CHECK(ending_at_band > 50);
}

TEST_CASE("the forward-backward check passes consistent flows and stops tracks at a broken one", "[track]") {
  const disc_fixture fx;
  const int n = 16;
  const auto frames = fx.scene.frames(n);
  const auto flows = fx.scene.flows(n);
  std::vector<scene_flow_field> backward;
  for (int t = 0; t + 1 < n; ++t) backward.push_back(fx.scene.backward_flow(t));
  dense_tracker<> plain, checked;
  const auto without = track_sequence(plain, frames, flows);
  const auto with = track_sequence(checked, frames, flows, backward);
  CHECK(checked.statistics().stopped(stop_reason::inconsistent) < checked.statistics().seeded / 50);
  CHECK(static_cast<double>(with.size()) >= 0.95 * static_cast<double>(without.size()));

  auto broken = backward;
  for (int y = 0; y < broken[6].height(); ++y)
    for (int x = 0; x < broken[6].width(); ++x) broken[6].vy(x, y) += 0.02f;  // 2 cm off at frame 7
  dense_tracker<> failing;
  CHECK(track_sequence(failing, frames, flows, broken).empty());
  CHECK(failing.statistics().stopped(stop_reason::inconsistent) > 500);
}

TEST_CASE("dense_tracker restarts after a gap and rejects mismatched sizes", "[track]") {
  const disc_fixture fx;
  const auto frames = fx.scene.frames(3);
  const auto flows = fx.scene.flows(3);
  dense_tracker<> tracker;
  tracker.push(frames[0]);
  const auto seeded = tracker.live().size();
  REQUIRE(seeded > 0);
  tracker.push(frames[1], flows[0]);
  CHECK(tracker.frame_index() == 1);
  tracker.push(frames[2]);  // no flow: a gap, everything restarts
  CHECK(tracker.statistics().stopped(stop_reason::end_of_stream) > 0);
  for (const auto& t : tracker.live()) CHECK(t.start_frame == 2);
  CHECK(tracker.live().front().id >= static_cast<std::int64_t>(seeded));

  rgbd_frame small;
  small.camera = frames[0].camera;
  small.intensity = image<float>(10, 10, 0.5f);
  small.depth_m = image<float>(10, 10, 1.0f);
  CHECK_THROWS_AS(tracker.push(small, scene_flow_field(10, 10)), invalid_argument);
  CHECK_THROWS_AS(tracker.push(frames[0], scene_flow_field(10, 10)), invalid_argument);
  const scene_flow_field bad_back(10, 10);
  CHECK_THROWS_AS(tracker.push(frames[0], flows[0], &bad_back), invalid_argument);
  rgbd_frame empty_frame;
  CHECK_THROWS_AS(tracker.push(empty_frame), invalid_argument);
  CHECK_THROWS_AS(track_sequence(std::span<const rgbd_frame>(frames), std::span<const scene_flow_field>(flows).first(1)),
                  invalid_argument);
  trajectory_pruning negative;
  negative.max_step_m = -1;
  CHECK_THROWS_AS(dense_tracker<>({}, {}, negative), invalid_argument);
}
