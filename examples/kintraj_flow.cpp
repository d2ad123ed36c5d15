// kintraj_flow: dense scene flow between two registered RGB-D frames.
//   kintraj_flow --rgb1 A.png --depth1 A_d.png --rgb2 B.png --depth2 B_d.png
//                [--camera camera.yaml | --intrinsics fx,fy,cx,cy [--depth-scale S]]
//                --out flow.pfm [--optical-flow flow.flo] [--flow-preset fast|realtime|balanced|accurate]
//                [--visualize flow.png] [--timing]        (--help lists every option)
// Writes the scene flow (metres per frame) as a 3-channel PFM; optionally the implied optical
// flow as .flo and a picture (vx, vy, vz grey maps and the colour-coded image-plane flow).
// `--out -` / `--optical-flow -` stream the PFM / .flo to standard output (not both at once);
// an output naming an input is refused; SIGINT / SIGTERM remove the temporaries (exit 130 / 143).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <kintraj/kintraj.hpp>
#include <kintraj/opencv/flow_colour.hpp>

#include "cli.hpp"

namespace fs = std::filesystem;

namespace {

/// fx,fy,cx,cy (4 comma-separated numbers) as a camera with depth scale `scale`; throws
/// `invalid_argument` naming what is wrong.
kintraj::pinhole_camera<double> parse_intrinsics(const std::string& s, double scale) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') throw kintraj::invalid_argument("'" + item + "' is not a number");
    v.push_back(d);
  }
  if (v.size() != 4) throw kintraj::invalid_argument("expected fx,fy,cx,cy (4 numbers), got '" + s + "'");
  kintraj::pinhole_camera<double> cam{v[0], v[1], v[2], v[3], scale};
  cam.validate();
  return cam;
}

struct arguments {
  std::string rgb1, depth1, rgb2, depth2, camera, intrinsics, out, optical_flow, visualize, occlusion_mask;
  double depth_scale = 1000;
  std::string flow_preset = "balanced";
  bool timing = false;
  bool occlusion_fill = false;
};

}  // namespace

int main(int argc, char** argv) {
  using clock = std::chrono::steady_clock;
  namespace cli = kintraj::cli;
  kintraj::io::remove_temporaries_on_signals();
  CLI::App app{"Dense scene flow (metres per frame) between two registered RGB-D frames.", "kintraj_flow"};
  cli::setup(app,
             "kintraj_flow --rgb1 a.png --depth1 a_d.png --rgb2 b.png --depth2 b_d.png --camera camera.yaml "
             "--out flow.pfm --visualize flow.png");
  arguments a;
  app.add_option("--rgb1", a.rgb1, "Colour image of frame t")->required()->check(cli::existing_file());
  app.add_option("--depth1", a.depth1, "16-bit depth image of frame t")->required()->check(cli::existing_file());
  app.add_option("--rgb2", a.rgb2, "Colour image of frame t+1")->required()->check(cli::existing_file());
  app.add_option("--depth2", a.depth2, "16-bit depth image of frame t+1")->required()->check(cli::existing_file());
  auto* camera = app.add_option("--camera", a.camera, "camera.yaml (intrinsics, depth scale)")->check(cli::existing_file("camera file"));
  auto* intrinsics =
      app.add_option("--intrinsics", a.intrinsics, "fx,fy,cx,cy in pixels (instead of --camera)")
          ->type_name("FX,FY,CX,CY")
          ->check(cli::parsed_by([](const std::string& s) { parse_intrinsics(s, 1000); }, ""))
          ->excludes(camera);
  app.add_option("--depth-scale", a.depth_scale, "Depth image units per metre (with --intrinsics)")
      ->check(cli::positive())
      ->needs(intrinsics);
  app.add_option("--out", a.out, "Scene flow as a 3-channel PFM ('-': standard output)")->required();
  app.add_option("--optical-flow", a.optical_flow, "The implied optical flow as .flo ('-': standard output)");
  app.add_option("--visualize", a.visualize, "A picture: vx, vy, vz and the colour-coded image-plane flow (PNG)");
  namespace kf = kintraj::flow;
  cli::add_flow_preset(app, a.flow_preset);
  app.add_flag("--occlusion-fill", a.occlusion_fill,
               "Also solve t+1 -> t; where the two flows disagree (occlusions, outliers) take the flow of the "
               "consistent pixels at the same depth nearby (twice the time; docs/scene_flow.md, \"Occlusions\")");
  app.add_option("--occlusion-mask", a.occlusion_mask,
                 "Write the forward-backward check as an 8-bit PNG (255: inconsistent); solves t+1 -> t too");
  app.add_flag("--timing", a.timing, "Print the time of each stage");
  return cli::run(app, argc, argv, {{"--preset", "--flow-preset"}}, [&] {
    if (a.camera.empty() && a.intrinsics.empty())
      throw cli::usage_error("no camera: give --camera camera.yaml or --intrinsics fx,fy,cx,cy");
    const auto t0 = clock::now();
    kintraj::pinhole_camera<double> cam;
    if (!a.camera.empty()) cam = kintraj::io::read_camera(a.camera);
    else cam = parse_intrinsics(a.intrinsics, a.depth_scale);
    const auto preset = kf::preset_from_string(a.flow_preset);
    using kintraj::io::standard_output;
    kintraj::io::check_output_path(a.out, standard_output::allowed);
    if (!a.optical_flow.empty()) kintraj::io::check_output_path(a.optical_flow, standard_output::allowed);
    if (!a.visualize.empty()) kintraj::io::check_output_path(a.visualize, standard_output::refused);
    if (!a.occlusion_mask.empty()) kintraj::io::check_output_path(a.occlusion_mask, standard_output::refused);
    std::vector<fs::path> outputs, inputs;
    for (const std::string* p : {&a.out, &a.optical_flow, &a.visualize, &a.occlusion_mask})
      if (!p->empty()) outputs.emplace_back(*p);
    for (const std::string* p : {&a.rgb1, &a.depth1, &a.rgb2, &a.depth2, &a.camera})
      if (!p->empty()) inputs.emplace_back(*p);
    kintraj::io::refuse_output_equal_to_inputs(outputs, inputs);
    const auto f1 = kintraj::io::read_rgbd_frame(a.rgb1, a.depth1, cam);
    if (f1.width() < kintraj::flow::min_frame_side || f1.height() < kintraj::flow::min_frame_side)
      throw kintraj::file_error(a.rgb1, "is " + std::to_string(f1.width()) + "x" + std::to_string(f1.height()) +
                                                 ", too small: scene flow needs at least " +
                                                 std::to_string(kintraj::flow::min_frame_side) + " pixels each way");
    const auto f2 = kintraj::io::read_rgbd_frame(a.rgb2, a.depth2, cam);
    if (f1.width() != f2.width() || f1.height() != f2.height())
      throw kintraj::file_error(a.rgb2, "is " + std::to_string(f2.width()) + "x" + std::to_string(f2.height()) +
                                                 " but " + a.rgb1 + " is " + std::to_string(f1.width()) + "x" +
                                                 std::to_string(f1.height()));
    if (f1.valid_depth_count() == 0) throw kintraj::file_error(a.depth1, "no valid depth (every pixel is 0)");
    if (f2.valid_depth_count() == 0) throw kintraj::file_error(a.depth2, "no valid depth (every pixel is 0)");
    const double read_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();

    auto solver = kintraj::flow::make_solver(preset);
    kintraj::scene_flow_field v;
    kintraj::image<std::uint8_t> inconsistent;
    const auto t_solve = clock::now();
    v = solver.solve(f1, f2);
    if (a.occlusion_fill || !a.occlusion_mask.empty()) {  // as kf::solve_with_occlusion_fill does
      inconsistent = kf::forward_backward_check(v, f1, solver.solve(f2, f1), f2);
      if (a.occlusion_fill) v = kf::fill_inconsistent(v, inconsistent, f1.depth_m);
    }
    const double solve_all_ms = std::chrono::duration<double, std::milli>(clock::now() - t_solve).count();

    const auto t_out = clock::now();
    kintraj::io::write_pfm(a.out, v);
    const kintraj::optical_flow_field of = kintraj::to_optical_flow(v, f1.depth_m, cam);
    if (!a.optical_flow.empty()) kintraj::io::write_flo(a.optical_flow, of);
    if (!a.occlusion_mask.empty()) kintraj::io::write_image_file(a.occlusion_mask, kintraj::as_mat(inconsistent));
    if (!a.visualize.empty()) {
      const cv::Mat panel = kintraj::scene_flow_panel(v, of);
      kintraj::io::write_image_file(a.visualize, panel);
    }
    const double out_ms = std::chrono::duration<double, std::milli>(clock::now() - t_out).count();
    if (a.timing) {
      const auto& r = solver.report();
      // Standard output may carry the flow ("--out -"): the timing line then goes to stderr.
      const bool streamed = kintraj::io::is_standard_output(a.out) ||
                            (!a.optical_flow.empty() && kintraj::io::is_standard_output(a.optical_flow));
      std::fprintf(streamed ? stderr : stdout, "read %.1f ms, pyramid %.1f ms, matching %.1f ms, solve %.1f ms, output %.1f ms (%s, %dx%d, %d levels)\n",
                  read_ms, r.pyramid_ms, r.matching_ms, r.solve_ms, out_ms, kintraj::flow::to_string(preset),
                  f1.width(), f1.height(), r.levels);
      if (!inconsistent.empty())
        std::fprintf(streamed ? stderr : stdout, "(the stages of the last solve, t+1 -> t; all solves, check and fill %.1f ms)\n",
                     solve_all_ms);
    }
    return 0;
  });
}
