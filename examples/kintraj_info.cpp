// kintraj_info: reads one RGB-D frame pair and prints what kintraj sees in it.
//   kintraj_info --rgb A.png --depth A_d.png [--camera camera.yaml]
// Without --rgb/--depth it reads the first Middlebury Teddy frame under $KINTRAJ_DATA_DIR and
// says so; with neither it is a usage error (exit 2).  --help lists every option.
#include <cstdio>
#include <filesystem>
#include <string>

#include <kintraj/kintraj.hpp>

#include "cli.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  namespace cli = kintraj::cli;
  CLI::App app{"Reads one RGB-D frame and prints its size and depth coverage.", "kintraj_info"};
  cli::setup(app, "kintraj_info --rgb rgb1.png --depth depth1.png --camera camera.yaml\n"
                  "KINTRAJ_DATA_DIR=/data kintraj_info    (reads /data/middlebury-teddy/rgb1.png)");
  std::string rgb, depth, camera;
  auto* rgb_opt = app.add_option("--rgb", rgb, "Colour image")->check(cli::existing_file());
  auto* depth_opt = app.add_option("--depth", depth, "16-bit depth image")->check(cli::existing_file());
  rgb_opt->needs(depth_opt);
  depth_opt->needs(rgb_opt);
  app.add_option("--camera", camera, "camera.yaml (default: the Kinect v1 intrinsics)")->check(cli::existing_file("camera file"));
  return cli::run(app, argc, argv, {}, [&] {
    if (rgb.empty()) {
      const fs::path data = cli::data_dir_from_environment();
      if (data.empty()) throw cli::usage_error("give --rgb A.png --depth A_d.png (or set KINTRAJ_DATA_DIR to the shared data)");
      const fs::path teddy = data / "middlebury-teddy";
      rgb = (teddy / "rgb1.png").string();
      depth = (teddy / "depth1.png").string();
      if (camera.empty()) camera = (teddy / "camera.yaml").string();
      std::fprintf(stderr, "kintraj_info: reading %s (from KINTRAJ_DATA_DIR)\n", rgb.c_str());
    }
    const auto cam = camera.empty() ? kintraj::kinect_v1_camera<double>() : kintraj::io::read_camera(camera);
    const auto f = kintraj::io::read_rgbd_frame(rgb, depth, cam);
    std::printf("%s: %dx%d, %.1f%% of pixels with depth\n", rgb.c_str(), f.width(), f.height(),
                100.0 * double(f.valid_depth_count()) / double(f.width() * f.height()));
    return 0;
  });
}
