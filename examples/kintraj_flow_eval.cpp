// kintraj_flow_eval: scores kintraj's presets and OpenCV's optical-flow peers (lifted to 3-D
// through the depth maps) on Middlebury Teddy and prints a Markdown table.
//   kintraj_flow_eval [teddy_dir] [--repeat N]
// Times are the median wall time of N runs (default 3) of one pair, reading excluded.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/video/tracking.hpp>
#if defined(KINTRAJ_HAVE_OPTFLOW)
#include <opencv2/optflow.hpp>
#endif

#include <kintraj/kintraj.hpp>

namespace fs = std::filesystem;
namespace kf = kintraj::flow;


int main(int argc, char** argv) try {
  fs::path dir = fs::path(KINTRAJ_DEFAULT_DATA_DIR) / "middlebury-teddy";
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else dir = argv[i];
  }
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
} catch (const std::exception& e) {
  std::fprintf(stderr, "kintraj_flow_eval: %s\n", e.what());
  return 1;
}
