// kintraj_info: reads one RGB-D frame pair and prints what kintraj sees in it.
//   kintraj_info [--rgb A.png --depth A_d.png] [--camera camera.yaml]
// Without arguments it reads the first Teddy frame of the shared data.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include <kintraj/kintraj.hpp>

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  fs::path rgb, depth, camera;
  const fs::path data = KINTRAJ_DEFAULT_DATA_DIR;
  if (argc == 1 && !data.empty()) {
    rgb = data / "middlebury-teddy/rgb1.png";
    depth = data / "middlebury-teddy/depth1.png";
    camera = data / "middlebury-teddy/camera.yaml";
  }
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--rgb")) rgb = argv[i + 1];
    else if (!std::strcmp(argv[i], "--depth")) depth = argv[i + 1];
    else if (!std::strcmp(argv[i], "--camera")) camera = argv[i + 1];
  }
  try {
    if (rgb.empty() || depth.empty()) throw kintraj::invalid_argument("usage: kintraj_info --rgb A.png --depth A_d.png [--camera camera.yaml]");
    const auto cam = camera.empty() ? kintraj::kinect_v1_camera<double>() : kintraj::io::read_camera(camera);
    const auto f = kintraj::io::read_rgbd_frame(rgb, depth, cam);
    std::printf("%s: %dx%d, %.1f%% of pixels with depth\n", rgb.c_str(), f.width(), f.height(),
                100.0 * double(f.valid_depth_count()) / double(f.width() * f.height()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kintraj_info: %s\n", e.what());
    return 1;
  }
}
