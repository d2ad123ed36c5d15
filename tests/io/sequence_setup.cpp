#include "kintraj/io/sequence_setup.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "test_support.hpp"

namespace {

namespace io = kintraj::io;
namespace fs = std::filesystem;
using Catch::Contains;

// n frames of w x h (a flat wall at 1.5 m with a gradient), camera of the Kinect v1 scaled.
std::vector<kintraj::rgbd_frame> setup_test_frames(int n, int w, int h) {
  std::vector<kintraj::rgbd_frame> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat bgr(h, w, CV_8UC3), depth(h, w, CV_16UC1, cv::Scalar(1500));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(10 * x + i), static_cast<std::uint8_t>(5 * y), 80);
    out.push_back(kintraj::make_rgbd_frame(bgr, depth, kintraj::kinect_v1_camera<double>().scaled(w / 640.0)));
  }
  return out;
}

// A folder-layout sequence at `fps`; without its camera.yaml when `with_camera` is false.
void write_setup_test_sequence(const fs::path& dir, int w, int h, double fps, bool with_camera = true) {
  io::write_sequence(dir, setup_test_frames(2, w, h), fps);
  if (!with_camera) fs::remove(dir / "camera.yaml");
}

}  // namespace

TEST_CASE("survey_sequences groups folders by camera setup and names a shared camera file", "[io]") {
  kintraj::testing_support::temp_dir tmp;
  write_setup_test_sequence(tmp / "a", 16, 12, 30);
  write_setup_test_sequence(tmp / "b", 16, 12, 30);  // its own camera.yaml, the same contents
  write_setup_test_sequence(tmp / "c", 16, 12, 10);  // another frame rate
  fs::create_directories(tmp / "shared");
  io::write_camera(tmp / "shared" / "camera.yaml", kintraj::kinect_v1_camera<double>().scaled(0.05), 30.0);
  write_setup_test_sequence(tmp / "shared" / "x", 32, 24, 30, false);
  write_setup_test_sequence(tmp / "shared" / "y", 32, 24, 30, false);
  const auto s = io::survey_sequences({tmp / "a", tmp / "shared" / "x", tmp / "b", tmp / "c", tmp / "shared" / "y"});
  CHECK(s.unopened.empty());
  REQUIRE(s.setups.size() == 3);
  // In the order of the first folder of each setup.
  const auto& ab = s.setups[0];
  CHECK(ab.folders == std::vector<fs::path>{tmp / "a", tmp / "b"});
  CHECK(ab.camera_source == "camera.yaml (2 files)");
  CHECK(ab.fps == 30);
  CHECK(ab.fps_source == "camera.yaml");
  CHECK(ab.width == 16);
  CHECK(ab.height == 12);
  const auto& xy = s.setups[1];
  CHECK(xy.folders == std::vector<fs::path>{tmp / "shared" / "x", tmp / "shared" / "y"});
  CHECK(xy.camera_source == "camera.yaml " + (tmp / "shared" / "camera.yaml").string());
  CHECK(xy.camera == kintraj::kinect_v1_camera<double>().scaled(0.05));
  CHECK(xy.width == 32);
  const auto& c = s.setups[2];
  CHECK(c.folders == std::vector<fs::path>{tmp / "c"});
  CHECK(c.fps == 10);
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(16 / 640.0);
  char expected[300];
  std::snprintf(expected, sizeof expected, "1 sequence of 16x12; camera fx %.6g fy %.6g cx %.6g cy %.6g, depth 1000 units/m (camera.yaml %s); 10 fps (camera.yaml)",
                cam.fx, cam.fy, cam.cx, cam.cy, (tmp / "c" / "camera.yaml").string().c_str());
  CHECK(c.describe() == expected);
  CHECK_THAT(ab.describe(), Contains("2 sequences of 16x12") && Contains("(camera.yaml (2 files)); 30 fps (camera.yaml)"));
  // A caller's frame rate makes the three 16x12 folders one setup.
  const auto given = io::survey_sequences({tmp / "a", tmp / "b", tmp / "c"}, {.fps = 25.0});
  REQUIRE(given.setups.size() == 1);
  CHECK(given.setups[0].folders.size() == 3);
  CHECK(given.setups[0].fps_source == "given");
  CHECK(given.setups[0].describe().find("25 fps (given)") != std::string::npos);
  // A sensor fps serves only sequences that state none: these camera.yaml files do.
  const auto fallback = io::survey_sequences({tmp / "a", tmp / "c"}, {.sensor_fps = 25.0});
  REQUIRE(fallback.setups.size() == 2);
  CHECK(fallback.setups[0].fps == 30);
  CHECK(fallback.setups[1].fps == 10);
  CHECK(fallback.setups[1].describe().find("10 fps (camera.yaml, not the sensor fps given (25))") != std::string::npos);
}

TEST_CASE("survey_sequences refuses a folder whose camera is unknown, naming it, and leaves other bad folders to the caller", "[io]") {
  kintraj::testing_support::temp_dir tmp;
  write_setup_test_sequence(tmp / "good", 16, 12, 30);
  write_setup_test_sequence(tmp / "bare", 16, 12, 30, false);
  fs::create_directories(tmp / "empty" / "rgb");
  fs::create_directories(tmp / "empty" / "depth");
  io::write_camera(tmp / "empty" / "camera.yaml", kintraj::kinect_v1_camera<double>());
  if (io::find_camera_file(tmp / "bare")) {
    WARN("a camera.yaml above the temporary folder (" << io::find_camera_file(tmp / "bare")->string() << "): check skipped");
  } else {
    try {
      (void)io::survey_sequences({tmp / "good", tmp / "empty", tmp / "bare"});
      FAIL("a folder without camera.yaml was accepted");
    } catch (const io::camera_setup_error& e) {
      CHECK(e.path() == tmp / "bare");
      CHECK_THAT(e.what(), Contains("bare") && Contains("no camera.yaml") && Contains("kinect-v1"));
    }
  }
  // Named as a Kinect v1, the bare folder gets the sensor's camera for its size; the empty
  // folder is one bad video, reported and skipped, not the end of the survey.
  const auto s = io::survey_sequences({tmp / "good", tmp / "empty", tmp / "bare"}, {.sensor = "kinect-v1"});
  REQUIRE(s.unopened.size() == 1);
  CHECK(s.unopened[0].first == tmp / "empty");
  CHECK_THAT(s.unopened[0].second, Contains("empty sequence"));
  REQUIRE(s.setups.size() == 2);
  CHECK(s.setups[1].camera_source == "sensor kinect-v1");
  CHECK(s.setups[1].fps_source == "sensor kinect-v1");
  CHECK(s.setups[1].camera == io::sensor_model_named("kinect-v1").camera_for(16, 12));
  // A sensor of another aspect ratio than the frames is a camera error naming the folder.
  write_setup_test_sequence(tmp / "square", 12, 12, 30, false);
  if (!io::find_camera_file(tmp / "square"))
    CHECK_THROWS_AS(io::survey_sequences({tmp / "good", tmp / "square"}, {.sensor = "kinect-v1"}), io::camera_setup_error);
  CHECK_THROWS_WITH(io::survey_sequences({tmp / "square"}, {.sensor = "kinect-v1"}), Contains("square") && Contains("not a scaled"));
  CHECK_THROWS_WITH(io::survey_sequences({tmp / "good"}, {.sensor = "kinect"}), Contains("good") && Contains("unknown sensor 'kinect'"));
}

TEST_CASE("survey_sequences names a camera file given, with its frame rate, and refuses one it cannot read", "[io]") {
  kintraj::testing_support::temp_dir tmp;
  write_setup_test_sequence(tmp / "a", 16, 12, 30);  // its own camera.yaml, which the given file replaces
  write_setup_test_sequence(tmp / "b", 16, 12, 30, false);
  const auto cam = kintraj::kinect_v1_camera<double>().scaled(16 / 640.0);
  const fs::path file = tmp / "calib.yaml";
  io::write_camera(file, cam, 10.0);
  const auto s = io::survey_sequences({tmp / "a", tmp / "b"}, {.camera_file = file});
  CHECK(s.unopened.empty());
  REQUIRE(s.setups.size() == 1);
  CHECK(s.setups[0].folders.size() == 2);
  CHECK(s.setups[0].camera_source == "camera.yaml " + file.string() + " (given)");
  CHECK(s.setups[0].fps == 10);
  CHECK(s.setups[0].fps_source == "camera.yaml");
  CHECK_THAT(s.setups[0].describe(), Contains("2 sequences of 16x12") && Contains("(given)); 10 fps (camera.yaml)"));
  // A given file that cannot be read is a setting to fix before any work, not one bad video each.
  kintraj::testing_support::write_text(tmp / "broken.yaml", "%YAML:1.0\nfx: 20.\n");
  try {
    (void)io::survey_sequences({tmp / "a", tmp / "b"}, {.camera_file = tmp / "broken.yaml"});
    FAIL("a broken camera file was accepted");
  } catch (const io::camera_setup_error& e) {
    CHECK(e.path() == tmp / "broken.yaml");
    CHECK_THAT(e.what(), Contains("missing key 'fy'"));
  }
  CHECK_THROWS_AS(io::survey_sequences({tmp / "a"}, {.camera = cam, .camera_file = file}), io::camera_setup_error);
}
