// kintraj_flow_eval: scores kintraj's presets and OpenCV's optical-flow peers (lifted to 3-D
// through the depth maps) on Middlebury Teddy, on the real TUM fr2/desk pair against the rigid
// reference flow of OpenCV's RGB-D odometry (built with opencv_rgbd; the pair is read from
// TEDDY_DIR/../tum-fr2-desk-pair when present), and on three rendered gesture pairs with exact
// truth (synth::video, Kinect noise); prints one Markdown table each.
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

#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>
#if defined(KINTRAJ_HAVE_OPTFLOW)
#include <opencv2/optflow.hpp>
#endif

#include <kintraj/kintraj.hpp>
#if defined(KINTRAJ_HAVE_RGBD)
#include <kintraj/flow/rgbd_odometry.hpp>
#endif

#include "cli.hpp"

namespace fs = std::filesystem;
namespace kf = kintraj::flow;

namespace {
/// One scored frame pair: frames, true scene flow and image-plane flow, scored pixels.
struct scored_pair {
  kintraj::rgbd_frame t, t1;
  kintraj::scene_flow_field gt;
  kintraj::optical_flow_field gt_of;
  kintraj::image<std::uint8_t> mask;
};

int evaluate(const fs::path& dir, int repeat) {
  std::vector<std::pair<std::string, std::vector<scored_pair>>> sets;
  {
    const auto cam = kintraj::io::read_camera(dir / "camera.yaml");
    scored_pair p{kintraj::io::read_rgbd_frame(dir / "rgb1.png", dir / "depth1.png", cam),
                  kintraj::io::read_rgbd_frame(dir / "rgb2.png", dir / "depth2.png", cam),
                  kintraj::io::read_pfm(dir / "gt_scene_flow.pfm"), kintraj::io::read_flo(dir / "gt_optical_flow.flo"),
                  kintraj::to_image<std::uint8_t>(kintraj::io::read_image_file(dir / "gt_mask.png"))};
    sets.push_back({"Middlebury Teddy", {std::move(p)}});
  }
  // Middlebury's own masks, when the original files are there: every pixel with a true
  // disparity (all.png), so the occluded ones (not in nonocc.png) are scored too.
  kintraj::image<std::uint8_t> teddy_every, teddy_occluded;  // all.png's scored pixels, and the occluded ones
  if (const fs::path all = dir / "original" / "all.png", nonocc = dir / "original" / "nonocc.png";
      fs::exists(all) && fs::exists(nonocc)) {
    scored_pair p = sets.front().second.front();
    const cv::Mat a = cv::imread(all.string(), cv::IMREAD_GRAYSCALE), n = cv::imread(nonocc.string(), cv::IMREAD_GRAYSCALE);
    if (a.cols != p.t.width() || a.rows != p.t.height() || n.size() != a.size())
      throw kintraj::file_error(all, "the masks do not match the frames' size (or could not be read)");
    teddy_occluded = kintraj::image<std::uint8_t>(p.t.width(), p.t.height(), std::uint8_t{0});
    for (int y = 0; y < p.t.height(); ++y)
      for (int x = 0; x < p.t.width(); ++x) {
        const bool scored = a.at<std::uint8_t>(y, x) == 255 && p.gt.valid(x, y) && std::isfinite(p.t.depth_m(x, y));
        p.mask(x, y) = scored ? 255 : 0;
        teddy_occluded(x, y) = scored && n.at<std::uint8_t>(y, x) != 255 ? 255 : 0;
      }
    teddy_every = p.mask;
    sets.push_back({"Middlebury Teddy, every pixel with a true disparity (original/all.png: occluded pixels scored too)", {std::move(p)}});
  }
#if defined(KINTRAJ_HAVE_RGBD)
  if (const fs::path tum = (dir / "..").lexically_normal() / "tum-fr2-desk-pair"; fs::exists(tum / "rgb1.png")) {
    // docs/scene_flow.md, "Accuracy on real Kinect frames": the static scene's rigid flow.
    const auto cam = kintraj::io::read_camera(tum / "camera.yaml");
    scored_pair p;
    p.t = kintraj::io::read_rgbd_frame(tum / "rgb1.png", tum / "depth1.png", cam);
    p.t1 = kintraj::io::read_rgbd_frame(tum / "rgb2.png", tum / "depth2.png", cam);
    const kf::rigid_motion T = kf::estimate_rigid_motion(p.t, p.t1);
    p.gt = kf::rigid_scene_flow(p.t.depth_m, cam, T);
    p.gt_of = kintraj::to_optical_flow(p.gt, p.t.depth_m, cam);
    p.mask = kf::rigid_reference_mask(p.t.depth_m, cam, T, &p.t1.depth_m, 0.05);  // seen in both frames
    sets.push_back({"TUM fr2/desk pair (rigid reference)", {std::move(p)}});
  }
#endif
  {
    // Three rendered gestures, 320x240 with Kinect v1 noise, the pair in the middle of each.
    std::vector<scored_pair> synth;
    for (const auto g : {kintraj::synth::gesture::ring, kintraj::synth::gesture::rotation, kintraj::synth::gesture::flexion}) {
      kintraj::synth::sequence_spec spec;
      spec.motion.kind = g;
      const kintraj::synth::video v(spec);
      const int i = v.size() / 2;
      kintraj::synth::render_buffers clean;
      scored_pair p;
      p.t = v.frame(i, clean);
      p.t1 = v.frame(i + 1);
      p.gt = v.scene_flow(i, clean, p.t);
      p.gt_of = kintraj::to_optical_flow(p.gt, p.t.depth_m, v.camera());
      p.mask = kintraj::image<std::uint8_t>(p.t.width(), p.t.height(), std::uint8_t{0});
      for (int y = 0; y < p.t.height(); ++y)
        for (int x = 0; x < p.t.width(); ++x) p.mask(x, y) = p.gt.valid(x, y) ? 255 : 0;
      synth.push_back(std::move(p));
    }
    sets.push_back({"rendered gestures, exact truth (ring, rotation, flexion; mean of 3 pairs)", std::move(synth)});
  }

  using run_fn = std::function<kintraj::scene_flow_field(const kintraj::rgbd_frame&, const kintraj::rgbd_frame&)>;
  struct method {
    std::string name;
    run_fn run;
  };
  std::vector<method> methods;
  for (const auto p : {kf::preset::fast, kf::preset::realtime, kf::preset::balanced, kf::preset::accurate})
    methods.push_back({std::string("kintraj ") + kf::to_string(p),
                       [p](const kintraj::rgbd_frame& a, const kintraj::rgbd_frame& b) { return kf::estimate_scene_flow(a, b, p); }});
  // The forward-backward check and the depth-guided fill (flow/occlusion.hpp): twice the solves.
  for (const auto p : {kf::preset::realtime, kf::preset::balanced})
    methods.push_back({std::string("kintraj ") + kf::to_string(p) + " + occlusion fill",
                       [p](const kintraj::rgbd_frame& a, const kintraj::rgbd_frame& b) {
                         auto solver = kf::make_solver(p);
                         return kf::solve_with_occlusion_fill(solver, a, b).flow;
                       }});
  auto lifted = [](std::function<void(const cv::Mat&, const cv::Mat&, cv::Mat&)> of) -> run_fn {
    return [of](const kintraj::rgbd_frame& a, const kintraj::rgbd_frame& b) {
      cv::Mat f;
      of(kintraj::intensity_to_mat8(a.intensity), kintraj::intensity_to_mat8(b.intensity), f);
      return kf::lift_optical_flow(kintraj::optical_flow_from_mat(f), a, b);
    };
  };
  methods.push_back({"DIS medium + depth", lifted([](const cv::Mat& a, const cv::Mat& b, cv::Mat& f) {
                       cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)->calc(a, b, f);
                     })});
  methods.push_back({"Farneback + depth", lifted([](const cv::Mat& a, const cv::Mat& b, cv::Mat& f) {
                       cv::calcOpticalFlowFarneback(a, b, f, 0.5, 5, 15, 3, 5, 1.2, 0);
                     })});
#if defined(KINTRAJ_HAVE_OPTFLOW)
  methods.push_back({"DeepFlow + depth", lifted([](const cv::Mat& a, const cv::Mat& b, cv::Mat& f) {
                       cv::optflow::createOptFlow_DeepFlow()->calc(a, b, f);
                     })});
  methods.push_back({"DualTVL1 (defaults) + depth", lifted([](const cv::Mat& a, const cv::Mat& b, cv::Mat& f) {
                       cv::optflow::DualTVL1OpticalFlow::create()->calc(a, b, f);
                     })});
#endif
  for (const auto& [set_name, pairs] : sets) {
    std::printf("\n%s\n\n", set_name.c_str());
    std::printf("| method | EPE3D mm | RMS_OF px | mean OF px | 99th pct OF px | AAE deg | RMS vz mm | > 5 cm | density | time ms |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& m : methods) {
      if (m.name.find("DualTVL1") != std::string::npos && set_name.rfind("Middlebury", 0) != 0) continue;  // 47 s a pair
      kf::scene_flow_metrics s;
      std::vector<double> ms;
      for (const auto& p : pairs) {
        kintraj::scene_flow_field v;
        for (int r = 0; r < repeat; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          v = m.run(p.t, p.t1);
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        const auto q = kf::score_scene_flow(v, p.gt, p.gt_of, p.mask, p.t.depth_m, p.t.camera);
        const double k = 1.0 / static_cast<double>(pairs.size());
        s.epe3d_mm += k * q.epe3d_mm;
        s.rms_of_px += k * q.rms_of_px;
        s.mean_of_px += k * q.mean_of_px;
        s.p99_of_px += k * q.p99_of_px;
        s.aae_deg += k * q.aae_deg;
        s.rms_vz_mm += k * q.rms_vz_mm;
        s.outliers_5cm += k * q.outliers_5cm;
        s.density += k * q.density;
      }
      std::sort(ms.begin(), ms.end());
      std::printf("| %s | %.2f | %.3f | %.3f | %.2f | %.3f | %.2f | %.2f%% | %.2f%% | %.0f |\n", m.name.c_str(), s.epe3d_mm,
                  s.rms_of_px, s.mean_of_px, s.p99_of_px, s.aae_deg, s.rms_vz_mm, 100 * s.outliers_5cm, 100 * s.density,
                  ms[ms.size() / 2]);
      std::fflush(stdout);
    }
  }
  if (!teddy_occluded.empty()) {
    // How well the check finds Middlebury's true occlusions (all.png minus nonocc.png).
    const scored_pair& p = sets.front().second.front();
    std::printf("\nForward-backward check on Teddy against Middlebury's occlusion masks\n\n");
    std::printf("| preset | occluded | flagged | precision | recall |\n|---|---|---|---|---|\n");
    for (const auto pre : {kf::preset::realtime, kf::preset::balanced}) {
      auto solver = kf::make_solver(pre);
      const auto r = kf::solve_with_occlusion_fill(solver, p.t, p.t1);
      long truth = 0, flagged = 0, hit = 0, scored = 0;
      for (int y = 0; y < p.t.height(); ++y)
        for (int x = 0; x < p.t.width(); ++x) {
          if (!teddy_every(x, y)) continue;
          const bool o = teddy_occluded(x, y) != 0, f = r.inconsistent(x, y) != 0;
          ++scored, truth += o, flagged += f, hit += o && f;
        }
      std::printf("| kintraj %s | %.2f%% | %.2f%% | %.1f%% | %.1f%% |\n", kf::to_string(pre), 100.0 * truth / scored,
                  100.0 * flagged / scored, flagged ? 100.0 * hit / flagged : 0.0, truth ? 100.0 * hit / truth : 0.0);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = kintraj::cli;
  CLI::App app{"Scores kintraj's scene-flow presets and OpenCV's optical-flow peers (lifted to 3-D) on Middlebury Teddy, "
               "the TUM fr2/desk pair (rigid reference, TEDDY_DIR/../tum-fr2-desk-pair) and rendered gestures.",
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
