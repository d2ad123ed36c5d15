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

TEST_CASE("camera.yaml is found in the sequence folder, then its parent", "[io]") {
  temp_dir tmp;
  std::filesystem::create_directories(tmp / "seq");
  CHECK_FALSE(kintraj::io::find_camera_file(tmp / "seq").has_value());
  kintraj::io::write_camera(tmp / "camera.yaml", {});
  CHECK(kintraj::io::find_camera_file(tmp / "seq") == tmp / "camera.yaml");
  kintraj::io::write_camera(tmp / "seq" / "camera.yaml", {});
  CHECK(kintraj::io::find_camera_file(tmp / "seq") == tmp / "seq" / "camera.yaml");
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
