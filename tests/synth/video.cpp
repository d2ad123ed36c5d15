#include <kintraj/synth/video.hpp>

#include <kintraj/testing/frame_source_laws.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace kintraj;
using namespace kintraj::synth;

namespace {
sequence_spec small_spec(gesture g, bool noisy = true) {
  sequence_spec s;
  s.motion.kind = g;
  s.width = 160;
  s.height = 120;
  s.noisy = noisy;
  s.stage.distance_m = 1.8;
  return s;
}

bool same_frame(const rgbd_frame& a, const rgbd_frame& b) {
  if (!a.depth_m.same_size(b.depth_m)) return false;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float za = a.depth_m(x, y), zb = b.depth_m(x, y);
      if (!(za == zb || (std::isnan(za) && std::isnan(zb)))) return false;
      if (!(a.colour(x, y) == b.colour(x, y))) return false;
    }
  return true;
}
}  // namespace

TEST_CASE("a video is deterministic for its spec and differs for another seed", "[synth]") {
  const video a(small_spec(gesture::ring)), b(small_spec(gesture::ring));
  sequence_spec other = small_spec(gesture::ring);
  other.noise_seed = 2;
  const video c(other);
  const int i = a.size() / 2;
  CHECK(same_frame(a.frame(i), b.frame(i)));
  CHECK_FALSE(same_frame(a.frame(i), c.frame(i)));
  // Random access and streaming give the same frames, in any order.
  sequence_spec tiny = small_spec(gesture::ring);
  tiny.width = 64;
  tiny.height = 48;
  const video t(tiny);
  video s(tiny);
  rgbd_frame f;
  int n = 0;
  while (s.next(f)) {
    if (n == i) CHECK(same_frame(f, t.frame(i)));
    ++n;
  }
  CHECK(n == t.size());
  CHECK(s.position() == t.size());
  s.rewind();
  CHECK(s.next(f));
  CHECK(same_frame(f, t.frame(0)));
}

TEST_CASE("frames do not depend on the number of threads", "[synth]") {
  const video v(small_spec(gesture::rotation));
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const rgbd_frame one = v.frame(30);
  omp_set_num_threads(2);
  const rgbd_frame two = v.frame(30);
  omp_set_num_threads(before);
  CHECK(same_frame(one, two));
#else
  CHECK(same_frame(v.frame(30), v.frame(30)));
#endif
}

TEST_CASE("frames are valid rgbd frames of a person in front of a wall", "[synth]") {
  const video v(small_spec(gesture::push));
  const rgbd_frame f = v.frame(v.size() / 2);
  REQUIRE_NOTHROW(f.validate());
  CHECK(f.width() == 160);
  CHECK(f.camera == kinect_v1_camera<double>().scaled(0.25));
  CHECK(f.timestamp_s == Approx((v.size() / 2) / 30.0));
  // The centre column sees the person nearer than the wall; depth is in millimetres.
  const float body = f.depth_m(80, 60), wall = f.depth_m(5, 5);
  CHECK(body < 2.2f);
  CHECK(wall == Approx(v.spec().wall_distance_m).margin(0.05));
  CHECK(std::abs(body * 1000 - std::round(body * 1000)) < 1e-3);
  CHECK(f.valid_depth_count() > 0.9 * 160 * 120);
  CHECK(f.valid_depth_count() < 160 * 120);  // some holes
}

TEST_CASE("ground-truth scene flow is consistent with the rendering", "[synth]") {
  for (const gesture g : {gesture::ring, gesture::rotation, gesture::flexion}) {
    INFO(to_string(g));
    sequence_spec spec = small_spec(g, false);
    spec.width = 320;
    spec.height = 240;
    const video v(spec);
    const auto& cam = v.camera();
    int tested = 0, consistent = 0, colour_ok = 0, moving = 0;
    for (const int t : {v.size() / 3, v.size() / 2}) {
      render_buffers clean;
      const rgbd_frame ft = v.frame(t, clean);
      const scene_flow_field sf = v.scene_flow(t, clean, ft);
      const scene next = v.scene_at(t + 1);
      render_buffers clean_next;
      const rgbd_frame fn = v.frame(t + 1, clean_next);
      for (int y = 2; y < 238; ++y)
        for (int x = 2; x < 318; ++x) {
          const int k = clean.part(x, y);
          if (k < 0 || k >= body_part_count) continue;
          bool interior = true;  // away from edges: the 5x5 neighbourhood sees the same part
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) interior &= clean.part(x + dx, y + dy) == k;
          if (!interior) continue;
          REQUIRE(sf.valid(x, y));
          const Eigen::Vector3d X = cam.back_project(x, y, ft.depth_m(x, y)) + sf(x, y).cast<double>();
          const Eigen::Vector2d u = cam.project(X);
          const ray_hit h = cast_ray(next.parts, cam, u.x(), u.y());
          if (h.part != k) continue;  // occluded in frame t + 1
          ++tested;
          moving += sf(x, y).norm() > 1e-3;
          consistent += std::abs(h.depth_m - (ft.depth_m(x, y) + sf.vz(x, y))) < 1e-4;
          // Brightness constancy: the same texture point, so nearly the same colour (shading aside).
          const Eigen::Vector3f c = shade(next, cam, u.x(), u.y(), h);
          const rgb8 c0 = ft.colour(x, y);
          colour_ok += std::abs(c.x() - c0.r) < 4 && std::abs(c.y() - c0.g) < 4 && std::abs(c.z() - c0.b) < 4;
          CHECK((h.local - clean.local(x, y).cast<double>()).norm() < 2e-4);
        }
      (void)fn;
      // Static wall: zero flow.
      CHECK(sf(2, 2).norm() == 0);
    }
    REQUIRE(tested > 200);
    CHECK(moving > 50);
    CHECK(consistent >= 0.99 * tested);
    CHECK(colour_ok >= 0.97 * tested);
  }
}

TEST_CASE("flow is NaN exactly where the noisy frame has no depth", "[synth]") {
  const video v(small_spec(gesture::triangle));
  render_buffers clean;
  const rgbd_frame f = v.frame(40, clean);
  const scene_flow_field sf = v.scene_flow(40, clean, f);
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) CHECK(std::isnan(sf.vx(x, y)) == std::isnan(f.depth_m(x, y)));
}

TEST_CASE("hand paths cover every frame and project onto the hand", "[synth]") {
  const video v(small_spec(gesture::ring, false));
  const auto paths = v.hand_paths();
  REQUIRE(paths.size() == 2);
  CHECK(paths[0].id == 0);
  CHECK(paths[0].size() == static_cast<std::size_t>(v.size()));
  CHECK(paths[0].pixels.size() == paths[0].points.size());
  const int i = v.size() / 2;
  render_buffers clean;
  v.frame(i, clean);
  const Eigen::Vector2f p = paths[0].pixels[static_cast<std::size_t>(i)];
  CHECK(clean.part(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))) == right_hand);
  CHECK(paths[0].points[static_cast<std::size_t>(i)].x() < paths[1].points[static_cast<std::size_t>(i)].x());
}

TEST_CASE("video rejects bad specs and frame indices", "[synth]") {
  sequence_spec s = small_spec(gesture::ring);
  s.width = 100;  // not 4:3
  CHECK_THROWS_AS(video(s), invalid_argument);
  s = small_spec(gesture::ring);
  s.wall_distance_m = s.stage.distance_m;
  CHECK_THROWS_AS(video(s), invalid_argument);
  const video v(small_spec(gesture::ring));
  CHECK_THROWS_AS(v.frame(-1), invalid_argument);
  CHECK_THROWS_AS(v.frame(v.size()), invalid_argument);
  CHECK_THROWS_AS(v.scene_flow(v.size() - 1), invalid_argument);
}

TEST_CASE("a video is a sized frame source that keeps the frame source laws", "[synth]") {
  sequence_spec s = small_spec(gesture::push);
  s.width = 32;
  s.height = 24;
  video v(s);
  static_assert(kintraj::SizedFrameSource<video>);
  const auto r = testing::check_frame_source_laws(v);
  INFO(r.message());
  CHECK(r.ok());
  CHECK(r.exhausted);
  CHECK(static_cast<int>(r.frames) == v.size());
  v.rewind();
  const std::optional<rgbd_frame> f = v.next();
  REQUIRE(f);
  CHECK(same_frame(*f, v.frame(0)));
  CHECK(f->timestamp_s == 0.0);
}
