#ifndef KINTRAJ_EXAMPLES_COMMON_GESTURE_DEMO_HPP
#define KINTRAJ_EXAMPLES_COMMON_GESTURE_DEMO_HPP

/// \file
/// `kintraj_gesture demo`: render the built-in synthetic RGB-D gesture dataset (kintraj/synth),
/// run the whole pipeline (scene flow, dense 3D+t trajectories, kinematic words, SVM) on every
/// video, and evaluate leave-one-subject-out, as the paper's Tables 1-3 and Fig. 7, or by
/// another protocol (--protocol train:3 on 4 subjects: Table 4).  Its options
/// (`add_demo_options`, `finish_demo_options`) have the demo's own defaults: a fixed camera,
/// whole-track descriptors, the synthetic data's frame rate.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include <kintraj/detail/openmp.hpp>
#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>
#include <kintraj/pipeline/evaluation.hpp>

#include "cli.hpp"
#include "gesture_data.hpp"
#include "learning_options.hpp"
#include "tracking_options.hpp"

namespace kintraj::cli::gesture {

/// The demo's tracker settings (see demo_options::tracking).
inline pipeline::video_tracking_params demo_tracking() {
  pipeline::video_tracking_params t;
  t.static_camera = flow::motion_region_params{};
  return t;
}

/// The demo's settings: the synthetic data, the tracker, the protocol and the learning.
struct demo_options {
  std::string report = "kintraj-demo";
  synth::dataset_options data{};
  /// The library's tracker default (the noise-aware static test) with the demo's fixed camera
  /// (the motion region); docs/results.md measures both static tests: with the dense features
  /// the noise-aware one is the better, and it leaves no video without tracks.
  pipeline::video_tracking_params tracking = demo_tracking();
  bool strict = false;
  std::string protocol = "loso";
  options learning{};
};

/// Runs the demo (see the file comment): prints the pipeline, the report and the accuracy, and
/// writes the report, confusion.png, scene_flow.png and trajectories.png to `d.report`.
inline int demo(const demo_options& d) {
  namespace fs = std::filesystem;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto specs = synth::make_dataset(d.data);
  std::vector<std::string> classes;
  for (const auto g : d.data.gestures) classes.emplace_back(synth::to_string(g));
  std::sort(classes.begin(), classes.end());
  std::vector<int> labels;
  std::vector<std::string> subjects, names;
  for (const auto& s : specs) {
    const std::string g(synth::to_string(s.motion.kind));
    labels.push_back(static_cast<int>(std::lower_bound(classes.begin(), classes.end(), g) - classes.begin()));
    subjects.push_back(s.subject);
    names.push_back(s.name);
  }
  // The folds before any rendering, so that a protocol the data cannot serve fails at once.
  const auto proto = learn::protocol::parse(d.protocol);
  auto folds = learn::make_folds(proto, subjects, labels, d.learning.seed);
  std::size_t total_frames = 0;
  for (const auto& s : specs) total_frames += static_cast<std::size_t>(s.frame_count());
  std::printf("kintraj demo: %zu synthetic RGB-D videos (%d subjects x %zu gestures x %d repetitions), %dx%d at %g fps, %zu frames\n",
              specs.size(), d.data.subjects, d.data.gestures.size(), d.data.repetitions, d.data.width, d.data.height,
              d.data.fps, total_frames);
  const pipeline::video_tracking_params& tp = d.tracking;
  const bool region_noise = tp.static_camera && tp.static_camera->noise;
  const learn::classifier_params c = classifier(d.learning);  // printed here, evaluated below
  const std::string encoding = c.encoding == bow::assignment::fisher
                                   ? "Fisher vectors (" + std::to_string(c.mixture.k) + " Gaussians)"
                                   : "kinematic words (k = " + std::to_string(c.codebook.k) + ", " + bow::to_string(c.encoding) + ")";
  std::printf("pipeline: scene flow (%s preset%s) -> dense trajectories (W = %d px, L = %d, static test %s%s) -> %s -> %s SVM\n",
              flow::to_string(tp.flow_preset), tp.static_camera ? (region_noise ? ", noise-aware static-camera motion region" : ", static-camera motion region") : "",
              tp.sampling.stride_px, tp.pruning.length, tp.noise_aware ? "noise-aware" : "absolute spread",
              tp.uses_seed_test() ? " + seed pixel" : "", encoding.c_str(), learn::to_string(learn::effective_kernel(c)));
  std::fflush(stdout);

  std::vector<learn::video_features> videos(specs.size());
  std::vector<std::size_t> track_counts(specs.size());
  std::vector<trajectory> figure_tracks;
  std::size_t done_frames = 0;
  auto bar = kintraj::detail::progress_bar::on_stderr(total_frames, "frames", "scene flow and tracks");
  std::mutex mu;
  kintraj::detail::parallel_jobs(static_cast<int>(specs.size()), true, [&](int j) {
    const auto i = static_cast<std::size_t>(j);
    synth::video v(specs[i]);  // a FrameSource: frames rendered on demand
    auto tracks = pipeline::track_video(v, tp);
    track_counts[i] = tracks.size();
    videos[i] = pipeline::describe_video(tracks, d.learning.desc);
    if (i == 0) figure_tracks = std::move(tracks);
    std::lock_guard lock(mu);
    done_frames += static_cast<std::size_t>(v.size());
    bar.update(done_frames);
  });
  bar.finish();
  const double t_tracks = std::chrono::duration<double>(clock::now() - t0).count();
  std::size_t all_tracks = 0;
  for (auto n : track_counts) all_tracks += n;
  std::printf("trajectories: %zu accepted (%.0f per video) in %.1f s (%.0f frames/s)\n", all_tracks,
              double(all_tracks) / double(specs.size()), t_tracks, double(total_frames) / t_tracks);
  check_descriptors(videos, names, d.strict);

  auto params = pipeline::report_params(d.learning.preset, c, d.learning.desc);
  params.emplace_back("flow_preset", std::string("\"") + flow::to_string(tp.flow_preset) + "\"");
  params.emplace_back("difficulty", std::to_string(d.data.difficulty));
  params.emplace_back("noise", std::to_string(d.data.noise()));
  params.emplace_back("variation", std::to_string(d.data.variation()));
  params.emplace_back("size", "\"" + std::to_string(d.data.width) + "x" + std::to_string(d.data.height) + "\"");
  params.emplace_back("tracker_stride", std::to_string(tp.sampling.stride_px));
  params.emplace_back("tracker_length", std::to_string(tp.pruning.length));
  params.emplace_back("static_test", tp.noise_aware ? "\"noise\"" : "\"spread\"");
  params.emplace_back("region_noise", region_noise ? "true" : "false");
  params.emplace_back("seed_test", tp.uses_seed_test() ? "true" : "false");
  params.emplace_back("normalise", d.learning.desc.normalise ? "true" : "false");
  const auto e = pipeline::evaluate(videos, labels, subjects, classes, proto, std::move(folds), c, std::move(params));
  print_notes(e.outcome.notes);
  std::printf("\n");
  learn::print_report(stdout, e.report);

  // Figures: the scene flow of one frame pair (the paper's Fig. 1) and one video's
  // trajectories (Fig. 5), both from the first video.
  fs::create_directories(d.report);
  learn::write_report(d.report, e.report);
  if (e.by_fold) report_folds(e, subjects, specs.size(), d.report);
  const synth::video v0(specs.front());
  const int mid = v0.size() / 2;
  const rgbd_frame fa = v0.frame(mid), fb = v0.frame(mid + 1);
  auto solver = flow::make_solver(tp.flow_preset);
  const scene_flow_field sf = solver.solve(fa, fb);
  io::write_image_file(fs::path(d.report) / "scene_flow.png", scene_flow_panel(sf, to_optical_flow(sf, fa.depth_m, fa.camera)));
  io::write_image_file(fs::path(d.report) / "trajectories.png", opencv::track_figure(colour_to_mat_bgr(fa), figure_tracks));
  const double total = std::chrono::duration<double>(clock::now() - t0).count();
  std::printf("\nreport, confusion.png, scene_flow.png and trajectories.png written to %s\n", d.report.c_str());
  if (e.by_fold) {
    const auto s = pipeline::summarise(e.outcome);
    std::printf("mean accuracy over the %zu folds of %s %.1f%% (min %.1f%%, max %.1f%%); total %.1f s wall\n", e.folds.size(),
                d.protocol.c_str(), 100.0 * s.mean, 100.0 * s.min, 100.0 * s.max, total);
  } else if (proto.type == learn::protocol::kind::loso) {
    std::printf("mean leave-one-subject-out accuracy %.1f%%; total %.1f s wall\n", 100.0 * e.report.mean_subject_accuracy, total);
  } else {
    std::printf("accuracy (%s) %.1f%%, mean of subjects %.1f%%; total %.1f s wall\n", d.protocol.c_str(), 100.0 * e.report.accuracy,
                100.0 * e.report.mean_subject_accuracy, total);
  }
  return 0;
}

/// --size WxH.
inline void parse_size(const std::string& v, int& w, int& h) {
  const auto x = v.find('x');
  if (x == std::string::npos) throw invalid_argument("expected WxH, got '" + v + "'");
  w = static_cast<int>(integer("W", v.substr(0, x), 1, 100000));
  h = static_cast<int>(integer("H", v.substr(x + 1), 1, 100000));
}

/// --gestures a,b (demo): the synthetic gestures, by the library's names.
inline std::vector<synth::gesture> parse_gestures(const std::string& v) {
  std::vector<synth::gesture> out;
  for (const auto& g : split(v, ',')) {
    const auto parsed = synth::parse_gesture(g);
    if (!parsed) throw invalid_argument("unknown gesture '" + g + "' (expected ring, triangle, flexion, rotation, push)");
    out.push_back(*parsed);
  }
  if (out.empty()) throw invalid_argument("no gestures in '" + v + "'");
  return out;
}

/// demo's options; its own learning defaults (`d.learning`) and the synthetic data's.
struct demo_texts {
  std::string size, gestures, strict = "off", normalise = "off";
  cli::tracking_texts tracking;
  std::string window = "0";
  double noise = 1, variation = 1;
  CLI::Option *noise_opt = nullptr, *variation_opt = nullptr, *window_opt = nullptr;
};

/// Adds demo's options to `c`; their defaults are the values `d` holds.
inline void add_demo_options(CLI::App& c, demo_options& d, demo_texts& t) {
  c.add_option("--report", d.report, "Report folder (report.json, confusion.png, scene_flow.png, trajectories.png)");
  c.add_option("--size", t.size, "Frame size WxH, pixels (4:3)")
      ->default_str(std::to_string(d.data.width) + "x" + std::to_string(d.data.height))
      ->check(cli::parsed_by([](const std::string& v) { int w = 0, h = 0; parse_size(v, w, h); }, "WxH"));
  c.add_option("--subjects", d.data.subjects, "Synthetic subjects")->check(cli::integer(1, 99));
  c.add_option("--reps", d.data.repetitions, "Repetitions of each gesture per subject")->check(cli::integer(1, 999));
  c.add_option("--gestures", t.gestures, "Gestures, comma-separated: ring, triangle, flexion, rotation, push")
      ->default_str("ring,triangle,flexion,rotation,push")
      ->check(cli::parsed_by(parse_gestures, ""));
  c.add_option("--seed", d.data.seed, "Seed of the synthetic data")->check(cli::integer(0, 1LL << 53));
  // The ranges (0..4) are checked by synth::dataset_options::validate, before any rendering.
  const auto finite = cli::in_range(-HUGE_VAL, HUGE_VAL, "finite");
  c.add_option("--difficulty", d.data.difficulty, "Variation and sensor noise together (0..4)")->check(finite);
  t.noise_opt = c.add_option("--noise", t.noise, "Sensor-noise scale alone (0..4; default: --difficulty)")->check(finite);
  t.variation_opt = c.add_option("--variation", t.variation, "Person-to-person variation scale alone (0..4; default: --difficulty)")
                        ->check(finite);
  c.add_option("--fps", d.data.fps, "Frame rate, frames per second")->check(cli::positive());
  c.add_option("--protocol", d.protocol, "Evaluation protocol")->check(protocol_validator());
  cli::add_tracking_options(c, d.tracking, t.tracking);
  c.add_option("--strict", t.strict, "Videos without descriptors are an error, not a warning")->check(cli::on_off_values());
  c.add_option("--normalise", t.normalise, "kin features: per-video scale and tempo first")->check(cli::on_off_values());
  c.add_option("--encoding", d.learning.encoding, "Word assignment, or fisher: Fisher vectors of a Gaussian mixture, linear kernel")
      ->check(cli::one_of({"hard", "soft", "fisher"}));
  c.add_option("--components", d.learning.components, "Gaussians per channel of --encoding fisher")->check(cli::integer(1, 100000));
  c.add_option("--kernel", d.learning.kernel, "SVM kernel")->check(kernel_validator());
  c.add_option("--codebook", d.learning.codebook, "Codebook size k (words)")->check(cli::integer(1, 1000000));
  add_mirror_option(c, d.learning);
  c.add_option("--step", d.learning.desc.kin.step_m, "Resampling step along the trajectory, metres")->check(cli::positive());
  c.add_option("--sigma", d.learning.desc.kin.smoothing_sigma_frames, "Smoothing, frames")->check(cli::non_negative());
  c.add_option("--features", d.learning.desc.features, "Per-window features, comma-separated: kin, tshape")
      ->check(cli::parsed_by(
          [](const std::string& v) {
            for (const auto f : pipeline::parse_features(v))
              if (pipeline::in_body_frame(f))
                throw invalid_argument(std::string("feature '") + pipeline::to_string(f) +
                                       "' needs skeleton joints (the demo's tracks: kin, tshape)");
          },
          ""));
  c.add_option("--depth-sigma", d.learning.desc.depth_sigma_frames, "Depth smoothing along the tracks before the features, frames (0: off)")
      ->check(cli::non_negative());
  t.window_opt = c.add_option("--window-frames", t.window, "Descriptor windows: L frames every STRIDE frames (0: whole tracks)")
                     ->check(window_validator());
}

/// Applies demo's option texts to `d` after parsing and checks the synthetic data's settings
/// and the protocol; `invalid_argument` becomes a usage error.
inline void finish_demo_options(demo_options& d, const demo_texts& t) {
  try {
    if (!t.size.empty()) parse_size(t.size, d.data.width, d.data.height);
    if (!t.gestures.empty()) d.data.gestures = parse_gestures(t.gestures);
    if (t.noise_opt->count() > 0) d.data.noise_scale = t.noise;
    if (t.variation_opt->count() > 0) d.data.variation_scale = t.variation;
    if (t.window_opt->count() > 0) parse_window(t.window, d.learning.desc.window, d.learning.desc.stride);
    cli::apply_tracking_options(t.tracking, d.tracking);
    d.strict = cli::on_off(t.strict);
    d.learning.desc.normalise = cli::on_off(t.normalise);
    d.data.validate();
    learn::protocol::parse(d.protocol);
  } catch (const invalid_argument& e) {
    throw cli::usage_error(e.what());
  }
  d.learning.desc.kin.fps = d.data.fps;
}

}  // namespace kintraj::cli::gesture

#endif  // KINTRAJ_EXAMPLES_COMMON_GESTURE_DEMO_HPP
