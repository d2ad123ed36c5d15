// kintraj_flow_eval: scores kintraj's presets and OpenCV's optical-flow peers (lifted to 3-D
// through the depth maps) on Middlebury Teddy and prints a Markdown table.
//   kintraj_flow_eval [TEDDY_DIR] [--repeat N]
// Without TEDDY_DIR it reads $KINTRAJ_DATA_DIR/middlebury-teddy and says so on stderr; with
// neither it is a usage error (exit 2).  Times are the median wall time of N runs (default 3)
// of one pair, reading excluded.  --help lists every option.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/video/tracking.hpp>
#if defined(KINTRAJ_HAVE_OPTFLOW)
#include <opencv2/optflow.hpp>
#endif

#include <kintraj/kintraj.hpp>

#include "cli.hpp"

namespace fs = std::filesystem;
namespace kf = kintraj::flow;


namespace {

int evaluate(const fs::path& dir, int repeat) {
  const auto cam = kintraj::io::read_camera(dir / "camera.yaml");
  const auto t = kintraj::io::read_rgbd_frame(dir / "rgb1.png", dir / "depth1.png", cam);
  const auto t1 = kintraj::io::read_rgbd_frame(dir / "rgb2.png", dir / "depth2.png", cam);
  const auto gt = kintraj::io::read_pfm(dir / "gt_scene_flow.pfm");
  const auto gt_of = kintraj::io::read_flo(dir / "gt_optical_flow.flo");
  const auto mask = kintraj::to_image<std::uint8_t>(kintraj::io::read_image_file(dir / "gt_mask.png"));
  const cv::Mat a = kintraj::intensity_to_mat8(t.intensity), b = kintraj::intensity_to_mat8(t1.intensity);

  struct method {
    std::string name;
    std::function<kintraj::scene_flow_field()> run;
  };
  std::vector<method> methods;
  for (const auto p : {kf::preset::fast, kf::preset::realtime, kf::preset::balanced, kf::preset::accurate})
    methods.push_back({std::string("kintraj ") + kf::to_string(p), [&, p] { return kf::estimate_scene_flow(t, t1, p); }});
  auto lifted = [&](std::function<cv::Mat()> of) {
    return [&, of] { return kf::lift_optical_flow(kintraj::optical_flow_from_mat(of()), t, t1); };
  };
  methods.push_back({"DIS medium + depth", lifted([&] {
                       cv::Mat f;
                       cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)->calc(a, b, f);
                       return f;
                     })});
  methods.push_back({"Farneback + depth", lifted([&] {
                       cv::Mat f;
                       cv::calcOpticalFlowFarneback(a, b, f, 0.5, 5, 15, 3, 5, 1.2, 0);
                       return f;
                     })});
#if defined(KINTRAJ_HAVE_OPTFLOW)
  methods.push_back({"DeepFlow + depth", lifted([&] {
                       cv::Mat f;
                       cv::optflow::createOptFlow_DeepFlow()->calc(a, b, f);
                       return f;
                     })});
  methods.push_back({"DualTVL1 (defaults) + depth", lifted([&] {
                       cv::Mat f;
                       cv::optflow::DualTVL1OpticalFlow::create()->calc(a, b, f);
                       return f;
                     })});
#endif
  std::printf("| method | EPE3D mm | RMS_OF px | AAE deg | RMS vz mm | > 5 cm | density | time ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& m : methods) {
    std::vector<double> ms;
    kintraj::scene_flow_field v;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      v = m.run();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    const auto s = kf::score_scene_flow(v, gt, gt_of, mask, t.depth_m, cam);
    std::printf("| %s | %.2f | %.3f | %.3f | %.2f | %.2f%% | %.2f%% | %.0f |\n", m.name.c_str(), s.epe3d_mm, s.rms_of_px,
                s.aae_deg, s.rms_vz_mm, 100 * s.outliers_5cm, 100 * s.density, ms[ms.size() / 2]);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = kintraj::cli;
  CLI::App app{"Scores kintraj's scene-flow presets and OpenCV's optical-flow peers (lifted to 3-D) on Middlebury Teddy.",
               "kintraj_flow_eval"};
  cli::setup(app, "kintraj_flow_eval /data/middlebury-teddy --repeat 5\n"
                  "KINTRAJ_DATA_DIR=/data kintraj_flow_eval    (reads /data/middlebury-teddy)");
  std::string dir;
  int repeat = 3;
  app.add_option("teddy_dir", dir, "Folder with rgb1/2.png, depth1/2.png, camera.yaml and the ground truth")
      ->check(cli::existing_folder("data folder"));
  app.add_option("--repeat", repeat, "Runs per method; the median time is reported")->check(cli::integer(1, 1000));
  return cli::run(app, argc, argv, {}, [&] {
    fs::path d = dir;
    if (d.empty()) {
      const fs::path data = cli::data_dir_from_environment();
      if (data.empty()) throw cli::usage_error("give the Teddy folder (TEDDY_DIR) or set KINTRAJ_DATA_DIR to the shared data");
      d = data / "middlebury-teddy";
      std::fprintf(stderr, "kintraj_flow_eval: reading %s (from KINTRAJ_DATA_DIR)\n", d.c_str());
    }
    return evaluate(d, repeat);
  });
}
