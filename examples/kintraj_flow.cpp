// kintraj_flow: dense scene flow between two registered RGB-D frames.
//   kintraj_flow --rgb1 A.png --depth1 A_d.png --rgb2 B.png --depth2 B_d.png
//                [--camera camera.yaml | --intrinsics fx,fy,cx,cy [--depth-scale S]]
//                --out flow.pfm [--optical-flow flow.flo] [--preset fast|realtime|balanced|accurate]
//                [--visualize flow.png] [--timing]
// Writes the scene flow (metres per frame) as a 3-channel PFM; optionally the implied optical
// flow as .flo and a picture (vx, vy, vz grey maps and the colour-coded image-plane flow).
// `--out -` / `--optical-flow -` stream the PFM / .flo to standard output (not both at once);
// an output naming an input is refused; SIGINT / SIGTERM remove the temporaries (exit 130 / 143).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <kintraj/kintraj.hpp>
#include <kintraj/opencv/flow_colour.hpp>

namespace fs = std::filesystem;

namespace {
const char* usage =
    "usage: kintraj_flow --rgb1 A.png --depth1 A_d.png --rgb2 B.png --depth2 B_d.png "
    "[--camera camera.yaml | --intrinsics fx,fy,cx,cy [--depth-scale S]] --out flow.pfm "
    "[--optical-flow flow.flo] [--preset fast|realtime|balanced|accurate] [--visualize flow.png] [--timing]";

kintraj::pinhole_camera<double> parse_intrinsics(const std::string& s, const std::string& scale) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') throw kintraj::invalid_argument("--intrinsics: '" + item + "' is not a number");
    v.push_back(d);
  }
  if (v.size() != 4) throw kintraj::invalid_argument("--intrinsics: expected fx,fy,cx,cy (4 numbers), got '" + s + "'");
  kintraj::pinhole_camera<double> cam{v[0], v[1], v[2], v[3], 1000.0};
  if (!scale.empty()) {
    char* end = nullptr;
    cam.depth_scale = std::strtod(scale.c_str(), &end);
    if (*end != '\0') throw kintraj::invalid_argument("--depth-scale: '" + scale + "' is not a number");
  }
  try {
    cam.validate();
  } catch (const kintraj::invalid_argument& e) {
    throw kintraj::invalid_argument(std::string("--intrinsics: ") + e.what());
  }
  return cam;
}
}  // namespace

int main(int argc, char** argv) {
  using clock = std::chrono::steady_clock;
  kintraj::io::remove_temporaries_on_signals();
  std::map<std::string, std::string> a;
  bool timing = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--timing") {
      timing = true;
    } else if (k.rfind("--", 0) == 0 && i + 1 < argc) {
      a[k] = argv[++i];
    } else {
      std::fprintf(stderr, "kintraj_flow: unexpected argument '%s'\n%s\n", k.c_str(), usage);
      return 2;
    }
  }
  for (const char* k : {"--rgb1", "--depth1", "--rgb2", "--depth2", "--out"})
    if (!a.count(k)) {
      std::fprintf(stderr, "kintraj_flow: missing %s\n%s\n", k, usage);
      return 2;
    }
  try {
    const auto t0 = clock::now();
    kintraj::pinhole_camera<double> cam;
    if (a.count("--camera")) cam = kintraj::io::read_camera(a["--camera"]);
    else if (a.count("--intrinsics")) cam = parse_intrinsics(a["--intrinsics"], a.count("--depth-scale") ? a["--depth-scale"] : "");
    else throw kintraj::invalid_argument("no camera: give --camera camera.yaml or --intrinsics fx,fy,cx,cy");
    const auto preset = kintraj::flow::preset_from_string(a.count("--preset") ? a["--preset"] : "balanced");
    using kintraj::io::standard_output;
    kintraj::io::check_output_path(a["--out"], standard_output::allowed);
    if (a.count("--optical-flow")) kintraj::io::check_output_path(a["--optical-flow"], standard_output::allowed);
    if (a.count("--visualize")) kintraj::io::check_output_path(a["--visualize"], standard_output::refused);
    std::vector<fs::path> outputs, inputs;
    for (const char* k : {"--out", "--optical-flow", "--visualize"})
      if (a.count(k)) outputs.emplace_back(a[k]);
    for (const char* k : {"--rgb1", "--depth1", "--rgb2", "--depth2", "--camera"})
      if (a.count(k)) inputs.emplace_back(a[k]);
    kintraj::io::refuse_output_equal_to_inputs(outputs, inputs);
    const auto f1 = kintraj::io::read_rgbd_frame(a["--rgb1"], a["--depth1"], cam);
    if (f1.width() < kintraj::flow::min_frame_side || f1.height() < kintraj::flow::min_frame_side)
      throw kintraj::file_error(a["--rgb1"], "is " + std::to_string(f1.width()) + "x" + std::to_string(f1.height()) +
                                                 ", too small: scene flow needs at least " +
                                                 std::to_string(kintraj::flow::min_frame_side) + " pixels each way");
    const auto f2 = kintraj::io::read_rgbd_frame(a["--rgb2"], a["--depth2"], cam);
    if (f1.width() != f2.width() || f1.height() != f2.height())
      throw kintraj::file_error(a["--rgb2"], "is " + std::to_string(f2.width()) + "x" + std::to_string(f2.height()) +
                                                 " but " + a["--rgb1"] + " is " + std::to_string(f1.width()) + "x" +
                                                 std::to_string(f1.height()));
    if (f1.valid_depth_count() == 0) throw kintraj::file_error(a["--depth1"], "no valid depth (every pixel is 0)");
    if (f2.valid_depth_count() == 0) throw kintraj::file_error(a["--depth2"], "no valid depth (every pixel is 0)");
    const double read_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();

    auto solver = kintraj::flow::make_solver(preset);
    const kintraj::scene_flow_field v = solver.solve(f1, f2);

    const auto t_out = clock::now();
    kintraj::io::write_pfm(a["--out"], v);
    const kintraj::optical_flow_field of = kintraj::to_optical_flow(v, f1.depth_m, cam);
    if (a.count("--optical-flow")) kintraj::io::write_flo(a["--optical-flow"], of);
    if (a.count("--visualize")) {
      const cv::Mat panel = kintraj::scene_flow_panel(v, of);
      kintraj::io::write_image_file(a["--visualize"], panel);
    }
    const double out_ms = std::chrono::duration<double, std::milli>(clock::now() - t_out).count();
    if (timing) {
      const auto& r = solver.report();
      // Standard output may carry the flow ("--out -"): the timing line then goes to stderr.
      const bool streamed = kintraj::io::is_standard_output(a["--out"]) ||
                            (a.count("--optical-flow") && kintraj::io::is_standard_output(a["--optical-flow"]));
      std::fprintf(streamed ? stderr : stdout, "read %.1f ms, pyramid %.1f ms, matching %.1f ms, solve %.1f ms, output %.1f ms (%s, %dx%d, %d levels)\n",
                  read_ms, r.pyramid_ms, r.matching_ms, r.solve_ms, out_ms, kintraj::flow::to_string(preset),
                  f1.width(), f1.height(), r.levels);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kintraj_flow: %s\n", e.what());
    return 1;
  }
  return 0;
}
