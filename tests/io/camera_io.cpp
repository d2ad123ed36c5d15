#include "kintraj/io/camera_io.hpp"

#include <fstream>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

TEST_CASE("camera.yaml round trips", "[io]") {
  temp_dir tmp;
  const kintraj::pinhole_camera<double> cam{517.3, 516.5, 318.6, 255.3, 5000};
  kintraj::io::write_camera(tmp / "camera.yaml", cam);
  CHECK(kintraj::io::read_camera(tmp / "camera.yaml") == cam);
}

TEST_CASE("camera.yaml is the nearest one in the sequence folder or above it", "[io]") {
  temp_dir tmp;
  // A dataset with one camera.yaml at its root over subject/gesture/repetition folders.
  const auto rep = tmp / "data" / "s1" / "wave" / "r0";
  std::filesystem::create_directories(rep);
  const auto nearest = kintraj::io::find_camera_file(rep);
  CHECK((!nearest || !nearest->string().starts_with(tmp.path().string())));  // none inside the dataset yet
  kintraj::io::write_camera(tmp / "data" / "camera.yaml", {});
  CHECK(kintraj::io::find_camera_file(rep) == tmp / "data" / "camera.yaml");
  CHECK(kintraj::io::find_camera_file(rep / "") == tmp / "data" / "camera.yaml");  // trailing separator
  kintraj::io::write_camera(tmp / "data" / "s1" / "camera.yaml", {});
  CHECK(kintraj::io::find_camera_file(rep) == tmp / "data" / "s1" / "camera.yaml");
  kintraj::io::write_camera(rep / "camera.yaml", {});
  CHECK(kintraj::io::find_camera_file(rep) == rep / "camera.yaml");
}

TEST_CASE("camera.yaml keeps the frame rate, and files without one read as unknown", "[io]") {
  temp_dir tmp;
  const kintraj::pinhole_camera<double> cam{262.5, 262.5, 159.5, 119.5, 1000};
  kintraj::io::write_camera(tmp / "a.yaml", cam, 10.0);
  const auto a = kintraj::io::read_camera_file(tmp / "a.yaml");
  CHECK(a.camera == cam);
  REQUIRE(a.fps);
  CHECK(*a.fps == 10.0);
  kintraj::io::write_camera(tmp / "b.yaml", cam);
  CHECK_FALSE(kintraj::io::read_camera_file(tmp / "b.yaml").fps);
  CHECK_THROWS_AS(kintraj::io::write_camera(tmp / "c.yaml", cam, 0.0), kintraj::invalid_argument);
  std::ofstream(tmp / "d.yaml") << "%YAML:1.0\nfx: 1\nfy: 1\ncx: 0\ncy: 0\ndepth_scale: 1000\nfps: -5\n";
  CHECK_THROWS_WITH(kintraj::io::read_camera_file(tmp / "d.yaml"), Catch::Contains("d.yaml") && Catch::Contains("fps"));
}

TEST_CASE("named sensors scale their intrinsics to the frame size and refuse other aspect ratios", "[io]") {
  using kintraj::io::sensor_model_named;
  const auto& v1 = sensor_model_named("kinect-v1");
  CHECK(v1.camera_for(640, 480) == kintraj::kinect_v1_camera<double>());
  const auto half = v1.camera_for(320, 240);
  CHECK(half == kintraj::kinect_v1_camera<double>().scaled(0.5));
  // The law of a rescaled camera: a 3-D point lands on the same place of the picture, pixel
  // centres mapped by x' = (x + 0.5) s - 0.5.
  const Eigen::Vector3d P(0.31, -0.22, 1.7);
  const auto full_px = v1.camera.project(P), half_px = half.project(P);
  CHECK(half_px.x() == Approx((full_px.x() + 0.5) * 0.5 - 0.5));
  CHECK(half_px.y() == Approx((full_px.y() + 0.5) * 0.5 - 0.5));
  CHECK(sensor_model_named("tum").camera_for(640, 480).depth_scale == 5000);
  CHECK(sensor_model_named("kinect-v2").camera_for(512, 424).cx == Approx(255.5));
  CHECK_THROWS_WITH(v1.camera_for(320, 200), Catch::Contains("320x200") && Catch::Contains("640x480"));
  CHECK_THROWS_WITH(sensor_model_named("kinect-v3"), Catch::Contains("kinect-v3") && Catch::Contains("kinect-v1, tum, kinect-v2"));
}

TEST_CASE("the shared Teddy camera reads as documented", "[io]") {
  auto dir = kintraj::testing_support::data_path("middlebury-teddy");
  if (!dir) return;
  const auto cam = kintraj::io::read_camera(*dir / "camera.yaml");
  CHECK(cam.fx == 450);
  CHECK(cam.cx == Approx(224.5));
  CHECK(cam.depth_scale == 1000);
}

TEST_CASE("malformed camera files fail naming the file and the problem", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "camera.yaml";
  auto write = [&](const std::string& text) { std::ofstream(p) << text; };
  CHECK_THROWS_WITH(kintraj::io::read_camera(tmp / "none.yaml"),
                    Catch::Contains("none.yaml") && Catch::Contains("not found"));
  write("%YAML:1.0\n---\nfx: 500.\nfy: 500.\ncx: 320.\ndepth_scale: 1000.\n");
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("camera.yaml") && Catch::Contains("'cy'"));
  write("%YAML:1.0\n---\nfx: 0.\nfy: 500.\ncx: 320.\ncy: 240.\ndepth_scale: 1000.\n");
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("camera.yaml") && Catch::Contains("focal"));
  write("%YAML:1.0\n---\nfx: abc\nfy: 500.\ncx: 320.\ncy: 240.\ndepth_scale: 1000.\n");
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("'fx'"));
  write("this is { not yaml ::: [");
  CHECK_THROWS_AS(kintraj::io::read_camera(p), kintraj::file_error);
}

TEST_CASE("a camera file whose top level is not a map fails as a file_error", "[io]") {
  // Found by fuzz_camera: cv::FileStorage's operator[] asserts (cv::Exception) on a sequence root.
  temp_dir tmp;
  const auto p = tmp / "camera.yaml";
  std::ofstream(p) << "%YAML:1.0\n--- [1, 2, 3]\n";
  CHECK_THROWS_AS(kintraj::io::read_camera(p), kintraj::file_error);
  std::ofstream(p, std::ios::trunc) << "%YAML:1.0\n--f\n-x: 525.\n";
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("camera.yaml"));
}

TEST_CASE("camera files on which OpenCV's YAML reader loops forever fail at once", "[io]") {
  // Found by fuzz_camera in CI (a timeout) and then by hand: a '-' where OpenCV looks for the
  // next document (kintraj/io/file_storage.hpp says why).
  temp_dir tmp;
  const auto p = tmp / "camera.yaml";
  std::ofstream(p) << "%YAML:1.0\n---fyx: 525.\nfy: -1.\nfy: 525.\ncx: 1.\ncy: 1.\nde%YAML:0le: 100\n";
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("camera.yaml, line"));
  std::ofstream(p, std::ios::trunc) << "%YAML:1.\n----d\n-\n";
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("camera.yaml, line 2"));
  std::ofstream(p, std::ios::trunc) << "%YAML:1.\n---f: .\ny: -\n";
  CHECK_THROWS_WITH(kintraj::io::read_camera(p), Catch::Contains("camera.yaml, line 2"));
}
