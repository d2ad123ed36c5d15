#include "kintraj/pipeline/rgbd_provider.hpp"

#include <cmath>
#include <optional>

#include <catch2/catch.hpp>

#include "kintraj/io/frame_io.hpp"
#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

namespace {
// Writes a folder-layout sequence of a textured plane moving 5 mm per frame to the right.
void write_plane_sequence(const std::filesystem::path& dir, int frames, double shift_m = 0.005,
                          std::optional<double> fps = std::nullopt) {
  std::filesystem::create_directories(dir / "rgb");
  std::filesystem::create_directories(dir / "depth");
  const int w = 96, h = 72;
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(w / 640.0);
  kintraj::io::write_camera(dir / "camera.yaml", cam, fps);
  for (int k = 0; k < frames; ++k) {
    kintraj::rgbd_frame f;
    f.camera = cam;
    f.intensity = kintraj::image<float>(w, h);
    f.depth_m = kintraj::image<float>(w, h, 1.5f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto P = cam.back_project(x, y, 1.5);
        const double X = P.x() - k * shift_m, Y = P.y();
        f.intensity(x, y) = static_cast<float>(0.5 + 0.2 * std::sin(23 * X + 3 * Y) * std::cos(19 * Y - 5 * X) + 0.1 * std::sin(41 * X * Y));
      }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", k);
    kintraj::io::write_rgbd_frame(dir / "rgb" / name, dir / "depth" / name, f);
  }
}
}  // namespace

TEST_CASE("the RGB-D provider tracks a sequence folder and keys it by content", "[pipeline]") {
  temp_dir tmp;
  write_plane_sequence(tmp / "a", 7, 0.012);
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  p.pruning.length = 5;
  const auto provider = kintraj::pipeline::rgbd_sequence_provider(p);
  const auto tracks = provider.tracks(tmp / "a");
  REQUIRE(tracks.size() > 10);
  double mean_dx = 0;
  std::size_t n = 0;
  for (const auto& t : tracks)
    for (std::size_t i = 1; i < t.size(); ++i, ++n) mean_dx += t.points[i].x() - t.points[i - 1].x();
  CHECK(mean_dx / n == Approx(0.012).margin(1.5e-3));

  const std::string k1 = provider.content_key(tmp / "a");
  CHECK(provider.content_key(tmp / "a") == k1);  // deterministic
  write_plane_sequence(tmp / "a", 7, 0.013);     // same names, other content
  CHECK(provider.content_key(tmp / "a") != k1);
  auto q = p;
  q.pruning.length = 6;
  CHECK(kintraj::pipeline::rgbd_sequence_provider(q).content_key(tmp / "a") != provider.content_key(tmp / "a"));
}

TEST_CASE("the RGB-D provider names a sequence that is too short", "[pipeline]") {
  temp_dir tmp;
  write_plane_sequence(tmp / "short", 1);
  const auto provider = kintraj::pipeline::rgbd_sequence_provider();
  CHECK_THROWS_WITH(provider.tracks(tmp / "short"), Catch::Contains("short") && Catch::Contains("at least 2"));
  CHECK_THROWS_WITH(provider.tracks(tmp / "missing"), Catch::Contains("missing") && Catch::Contains("not found"));
}

TEST_CASE("the RGB-D provider refuses a sequence recorded at another frame rate than the descriptors'", "[pipeline]") {
  temp_dir tmp;
  write_plane_sequence(tmp / "ten", 3, 0.012, 10.0);
  write_plane_sequence(tmp / "old", 3, 0.012);  // a camera.yaml without fps: 30 assumed, not refused
  kintraj::pipeline::video_tracking_params p;
  p.flow_preset = kintraj::flow::preset::realtime;
  p.pruning.length = 2;
  const auto at30 = kintraj::pipeline::rgbd_sequence_provider(p, {}, 30.0);
  CHECK_THROWS_WITH(at30.tracks(tmp / "ten"), Catch::Contains("ten") && Catch::Contains("10 fps") && Catch::Contains("30 fps"));
  CHECK_NOTHROW(at30.tracks(tmp / "old"));
  CHECK_NOTHROW(kintraj::pipeline::rgbd_sequence_provider(p, {}, 10.0).tracks(tmp / "ten"));
  CHECK_NOTHROW(kintraj::pipeline::rgbd_sequence_provider(p, {.fps = 30.0}, 30.0).tracks(tmp / "ten"));  // the caller's rate
}
