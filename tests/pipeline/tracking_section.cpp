#include "kintraj/pipeline/tracking_section.hpp"

#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <opencv2/core/persistence.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

namespace {

void ts_write_yaml(const std::filesystem::path& p, const std::string& text) {
  FILE* f = std::fopen(p.string().c_str(), "w");
  REQUIRE(f != nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

}  // namespace

TEST_CASE("the tracking section round-trips the settings a program exposes", "[pipeline]") {
  temp_dir tmp;
  const auto path = tmp / "model.yml";
  using params = kintraj::pipeline::video_tracking_params;
  params a;  // the default
  params b;
  b.flow_preset = kintraj::flow::preset::balanced;
  b.static_camera = kintraj::flow::motion_region_params{};
  b.static_camera->noise = kintraj::sensor_noise{};
  b.sampling.stride_px = 3;
  b.pruning.length = 9;
  b.pruning.min_spread_m = 0.02;
  b.noise_aware.reset();
  params c = b;
  c.static_camera->noise.reset();
  params d = c;
  d.seed_test.reset();
  REQUIRE(d.key() != c.key());
  params e = c;  // the seed test's first bound, and two frames in a row
  e.seed_test->z_score = 3.09;
  REQUIRE(e.key() != c.key());
  params f = c;
  f.seed_test->changed_frames = 2;
  REQUIRE(f.key() != c.key());
  params g = b;  // at the input's size, and shrunk to another width
  g.max_width = 0;
  REQUIRE(g.key() != b.key());
  params h = b;
  h.max_width = 160;
  REQUIRE(h.key() != b.key());
  for (const params& p : {a, b, c, d, e, f, g, h}) {
    {
      cv::FileStorage fs(path.string(), cv::FileStorage::WRITE);
      kintraj::pipeline::write_tracking_section(fs, p);
    }
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    const auto back = kintraj::pipeline::read_tracking_section(fs, path);
    REQUIRE(back);
    CHECK(back->key() == p.key());  // the key holds every setting
  }
}

TEST_CASE("the tracking section: absent is nullopt, older models read with the absolute test, bad ones name the file", "[pipeline]") {
  temp_dir tmp;
  const auto path = tmp / "model.yml";
  ts_write_yaml(path, "%YAML:1.0\n---\nother: 1\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    CHECK_FALSE(kintraj::pipeline::read_tracking_section(fs, path));
  }
  ts_write_yaml(path, "%YAML:1.0\n---\ntracking:\n   flow_preset: fast\n   static_camera: 1\n   stride_px: 5\n   length: 15\n   min_spread_m: 0.03\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    const auto old = kintraj::pipeline::read_tracking_section(fs, path);
    REQUIRE(old);
    CHECK_FALSE(old->noise_aware);  // before the noise-aware test
    REQUIRE(old->static_camera);
    CHECK_FALSE(old->static_camera->noise);
    CHECK_FALSE(old->seed_test);  // before the seed-pixel test
    CHECK(old->max_width == 0);     // before max_width: tracked at the frames' own size
    CHECK(kintraj::pipeline::video_tracking_params{}.max_width != 0);
  }
  ts_write_yaml(path, "%YAML:1.0\n---\ntracking:\n   flow_preset: fast\n   static_camera: 1\n   stride_px: 5\n   length: 15\n"
                      "   min_spread_m: 0.03\n   noise_aware: 1\n   region_noise: 0\n   seed_test: 1\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    const auto old = kintraj::pipeline::read_tracking_section(fs, path);
    REQUIRE(old);
    REQUIRE(old->seed_test);
    CHECK(old->seed_test->z_score == 3.09);  // before seed_z_score: the first bound
    CHECK(old->seed_test->changed_frames == 1);
    CHECK(kintraj::pipeline::video_tracking_params{}.seed_test->z_score != 3.09);  // so the key says which
  }
  ts_write_yaml(path, "%YAML:1.0\n---\ntracking:\n   flow_preset: fast\n   static_camera: 1\n   stride_px: 5\n   length: 15\n"
                      "   min_spread_m: 0.03\n   noise_aware: 1\n   region_noise: 0\n   seed_test: 1\n   seed_changed_frames: 0\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    CHECK_THROWS_WITH(kintraj::pipeline::read_tracking_section(fs, path),
                      Catch::Contains("model.yml") && Catch::Contains("changed_frames"));
  }
  ts_write_yaml(path, "%YAML:1.0\n---\ntracking:\n   flow_preset: quick\n   static_camera: 0\n   stride_px: 5\n   length: 15\n   min_spread_m: 0.03\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    CHECK_THROWS_WITH(kintraj::pipeline::read_tracking_section(fs, path),
                      Catch::Contains("model.yml") && Catch::Contains("tracking") && Catch::Contains("quick"));
  }
  ts_write_yaml(path, "%YAML:1.0\n---\ntracking:\n   flow_preset: fast\n   static_camera: 0\n   stride_px: 0\n   length: 15\n   min_spread_m: 0.03\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    CHECK_THROWS_WITH(kintraj::pipeline::read_tracking_section(fs, path), Catch::Contains("model.yml") && Catch::Contains("stride_px"));
  }
  ts_write_yaml(path, "%YAML:1.0\n---\ntracking:\n   flow_preset: fast\n   static_camera: 0\n   stride_px: 5\n   length: 15\n   min_spread_m: 0.03\n"
                      "   max_width: 8\n");
  {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    CHECK_THROWS_WITH(kintraj::pipeline::read_tracking_section(fs, path), Catch::Contains("model.yml") && Catch::Contains("max_width"));
  }
}
