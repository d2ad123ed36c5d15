#include "kintraj/pipeline/track_video.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "kintraj/io/vector_frame_source.hpp"

namespace {

// A fronto-parallel textured plane at depth z0 translating by `t` metres per frame
// (x, y, z); frame k sees the texture of the plane's own coordinates, so brightness
// constancy holds exactly and the true scene flow is t everywhere.
std::vector<kintraj::rgbd_frame> translating_plane(int frames, const Eigen::Vector3d& t, int w = 96, int h = 72) {
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(w / 640.0);
  const double z0 = 1.5;
  auto texture = [](double X, double Y) {
    return 0.5 + 0.18 * std::sin(23 * X + 3 * Y) * std::cos(19 * Y - 5 * X) + 0.12 * std::sin(41 * X * Y + 7 * Y);
  };
  std::vector<kintraj::rgbd_frame> out;
  for (int k = 0; k < frames; ++k) {
    kintraj::rgbd_frame f;
    f.camera = cam;
    f.timestamp_s = k / 30.0;
    f.intensity = kintraj::image<float>(w, h);
    f.depth_m = kintraj::image<float>(w, h);
    const double z = z0 + k * t.z();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d P = cam.back_project(x, y, z);
        f.intensity(x, y) = static_cast<float>(texture(P.x() - k * t.x(), P.y() - k * t.y()));
        f.depth_m(x, y) = static_cast<float>(z);
      }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

TEST_CASE("track_video follows a translating plane with its true motion", "[pipeline]") {
  const Eigen::Vector3d t(0.012, -0.006, 0.0);  // 13 mm per frame: moving, not static
  kintraj::io::vector_frame_source src(translating_plane(8, t));
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  p.pruning.length = 5;
  std::size_t observed = 0, flows = 0;
  const auto tracks = kintraj::pipeline::track_video(src, p, [&](std::size_t i, const kintraj::rgbd_frame&, const kintraj::scene_flow_field* v) {
    CHECK(i == observed++);
    flows += v != nullptr;
  });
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

TEST_CASE("track_video of a static scene accepts no tracks", "[pipeline]") {
  kintraj::io::vector_frame_source src(translating_plane(6, {0, 0, 0}));
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  p.pruning.length = 4;
  CHECK(kintraj::pipeline::track_video(src, p).empty());
}
