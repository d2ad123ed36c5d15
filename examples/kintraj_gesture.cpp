// kintraj_gesture: bag-of-kinematic-words gesture recognition on a dataset manifest.
//   kintraj_gesture eval    --dataset manifest.csv [--protocol loso|kfold:K|subjects:a+b|train:K] [--report DIR]
//   kintraj_gesture train   --dataset manifest.csv --model model.yml
//   kintraj_gesture predict --model model.yml --tracks tracks.csv | --sequence DIR
// Sequence manifests and --sequence run scene flow + the dense tracker: --flow-preset P
//   --static-camera on|off  --track-stride W  --track-length L  --min-spread M
//   --static-test noise|spread (default noise: relative to the Kinect v1 noise at the track's depth,
//   calibrated per video; spread: the absolute --min-spread)  --region-noise on|off
//   eval, train: videos with no descriptors are named in a warning; --strict on makes it an error (exit 1).
//   A video that cannot be processed (unreadable, wrong frame rate, ...) is named in a warning, left
//   out of the folds and listed in the report ("failed"); with --strict on eval then exits 1, and
//   train exits 1 without writing the model.
// Sequence folders without camera.yaml: --sensor NAME (camera, depth units), --sensor-fps F (their
//   frame rate; a camera.yaml's fps wins), or --camera FILE.  train on a tracks manifest writes no
//   tracking section (the tracks were made elsewhere).
//   kintraj_gesture demo    [--report DIR] [--size WxH] [--subjects N] [--reps N] [--gestures a,b]
//                           [--track-stride PX] [--track-length FRAMES] [--min-spread METRES]
//                           [--difficulty X] [--noise X] [--variation X] [--protocol loso|train:K|...]
//                           [--flow-preset fast|realtime|balanced|accurate] [--static-camera on|off]
//                           [--static-test noise|spread] [--region-noise on|off] [--normalise on|off] [--strict on|off]
// Protocols: loso (leave one subject out), kfold:K, subjects:a+b (test on those), train:K (every
//   K-subject training set, testing on the other subjects: the paper's Table 4 is train:3 of 4);
//   when folds test a video more than once, a per-fold table (training subjects -> accuracy)
//   follows the report, which then counts every (fold, test video) pair.
// --difficulty X scales the person-to-person variation and the sensor noise together (0..4);
//   --noise X and --variation X set either scale alone (docs/synth.md).
// Common options: --codebook K  --gestures a,b,c  --cache DIR  --feature-preset dense|paper|skeleton
//   --kernel chi2|rbf|linear  --encoding hard|soft  --window-frames L[:STRIDE]  --channels all|0-3/4-7/...
//   --features kin,tshape|bkin,pos,disp,shape  --depth-sigma FRAMES  --pyramid LEVELS  --normalise on|off (kin: per-video scale and tempo)
//   --step METRES  --sigma FRAMES  --fps F  --seed N  --C c1,c2,...
// `kintraj_gesture <command> --help` lists every option with its default (README.md, "Options").
// docs/learning.md describes the pipeline, the cache and the report.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>
#include <kintraj/pipeline/dataset.hpp>
#include <kintraj/pipeline/evaluation.hpp>
#include <kintraj/pipeline/extraction.hpp>
#include <kintraj/pipeline/feature_spec.hpp>
#include <kintraj/pipeline/model_file.hpp>
#include <kintraj/pipeline/video_descriptors.hpp>

#include "cli.hpp"
#include "gesture_data.hpp"
#include "learning_options.hpp"
#include "tracking_options.hpp"

namespace fs = std::filesystem;
namespace cli = kintraj::cli;
using namespace kintraj;

namespace {

using namespace kintraj::cli::gesture;

/// extract: every video's descriptors into an extraction folder (pipeline/extraction.hpp),
/// for the shard `--shard I/N`, `--jobs` videos at a time; exit 1 when some video failed.
int extract(const options& o) {
  const auto m = io::read_manifest(o.dataset);
  const auto provider = manifest_provider(o, m);
  if (fs::exists(o.out) && !fs::is_directory(o.out)) throw file_error(o.out, "extraction folder: exists and is not a folder");
  print_sequence_setups(o, m, m.entries);
  pipeline::extraction_folder out(o.out, extraction_settings(o, provider));
  const std::string shard = std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count);
  auto bar = kintraj::detail::progress_bar::on_stderr(std::nullopt, "videos", "extract " + shard);
  const auto s = pipeline::extract(m, provider, [&](const std::vector<trajectory>& t) { return pipeline::describe_video(t, o.desc); }, out, o.shard,
                                   o.jobs, [&](std::size_t done, std::size_t) { bar.update(done); });
  bar.finish();
  for (const auto& [video, error] : s.failures)
    std::fprintf(stderr, "kintraj_gesture: warning: %s: failed: %s\n", video.c_str(), error.c_str());
  std::printf("shard %s: %zu videos: %zu extracted, %zu reused, %zu failed; %s\n", shard.c_str(), s.owned, s.computed, s.reused,
              s.failed, s.index_written ? ("index written to " + (fs::path(o.out) / "index.csv").string()).c_str()
                                        : "the index waits for the other shards");
  return s.failed > 0 ? 1 : 0;
}


/// The first of the models' notes (e.g. a codebook clamped to the descriptors there were),
/// and how many more there are: usually one per fold and channel, all alike.
void print_notes(const std::vector<std::string>& notes) {
  if (!notes.empty())
    std::fprintf(stderr, "kintraj_gesture: warning: %s%s\n", notes.front().c_str(),
                 notes.size() > 1 ? (" (and " + std::to_string(notes.size() - 1) + " more such notes)").c_str() : "");
}

int eval(const options& o) {
  if (!o.report.empty() && fs::exists(o.report) && !fs::is_directory(o.report))
    throw file_error(o.report, "report folder: exists and is not a folder");
  const auto d = load(o);
  check_descriptors(d.videos, d.names, o.strict);
  const auto proto = learn::protocol::parse(o.protocol);
  auto folds = learn::make_folds(proto, d.subjects, d.labels, o.seed);
  auto bar = kintraj::detail::progress_bar::on_stderr(folds.size(), "folds", "cross-validation");
  const auto c = classifier(o);
  auto e = pipeline::evaluate(d.videos, d.labels, d.subjects, d.classes, proto, std::move(folds), c,
                              pipeline::report_params(o.preset, c, o.desc), [&](std::size_t a, std::size_t) { bar.update(a); });
  bar.finish();
  print_notes(e.outcome.notes);
  e.report.failed = d.failed;
  learn::print_report(stdout, e.report);
  if (!o.report.empty()) learn::write_report(o.report, e.report);
  if (e.by_fold) report_folds(e, d.subjects, d.videos.size(), o.report);
  if (!o.report.empty()) std::printf("\nreport written to %s\n", o.report.c_str());
  if (o.strict && !d.failed.empty()) {
    std::fprintf(stderr, "kintraj_gesture: %zu video%s failed (--strict on)\n", d.failed.size(), d.failed.size() == 1 ? "" : "s");
    return 1;
  }
  return 0;
}

int train(const options& o) {
  if (o.model.empty()) throw invalid_argument("--model model.yml is required");
  io::check_output_path(o.model);
  if (!o.dataset.empty()) io::refuse_output_equal_to_inputs({o.model}, {o.dataset});
  io::manifest_kind kind{};
  const auto d = load(o, &kind);
  check_descriptors(d.videos, d.names, o.strict);  // named, as in eval; an error under --strict on
  // Under --strict on a failed video (named by load) is an error too: no model is written.
  if (o.strict && !d.failed.empty()) {
    std::vector<std::string> failed;
    for (const auto& f : d.failed) failed.push_back(f.first);
    throw error(std::to_string(failed.size()) + " of " + std::to_string(failed.size() + d.videos.size()) +
                " videos failed (--strict on; no model written): " + joined(failed));
  }
  std::vector<const learn::video_features*> v;
  for (const auto& x : d.videos) v.push_back(&x);
  learn::bow_classifier m(classifier(o));
  m.fit(v, d.labels, d.classes);
  for (const auto& n : m.notes()) std::fprintf(stderr, "kintraj_gesture: warning: %s\n", n.c_str());
  // The tracking section says how the training videos were tracked: a tracks manifest's were
  // tracked elsewhere (kintraj_track, another tool), so its model has none (pipeline/model_file.hpp).
  const auto tracking = kind == io::manifest_kind::sequences ? std::optional(o.tracking) : std::nullopt;
  pipeline::save_gesture_model(o.model, m, o.desc, tracking);
  std::printf("trained on %zu videos, %zu classes (C = %g); model written to %s%s\n", d.videos.size(), d.classes.size(), m.chosen_c(),
              o.model.c_str(), tracking ? "" : " (no tracking section: the videos were tracks files)");
  return 0;
}

/// `cmd` and `tracking` are the subcommand and its tracker option texts: an option given there
/// overrides the model's tracking section (as in kintraj_online), and the settings are checked
/// once merged (`cli::tracking_over`); a model without one: the library default with the options
/// given.
int predict(options o, const CLI::App& cmd, const cli::tracking_texts& tracking) {
  if (o.model.empty()) throw invalid_argument("--model model.yml is required");
  const int inputs = !o.tracks.empty() + !o.sequence.empty() + !o.extracted.empty();
  if (inputs != 1) throw invalid_argument("predict needs exactly one of --tracks tracks.csv, --sequence DIR and --extracted DIR");
  // The descriptors and the tracker the model was trained with (pipeline/model_file.hpp;
  // models without a tracking section: the options').
  auto model = pipeline::load_gesture_model(o.model);
  static_cast<pipeline::feature_spec&>(o.desc) = model.descriptors;
  std::vector<std::string> given;
  o.tracking = cli::tracking_over(cmd, tracking, o.tracking, model.tracking.value_or(pipeline::video_tracking_params{}), given);
  const auto& m = model.classifier;
  if (!o.extracted.empty()) {
    // Every video of an extraction folder made with the model's descriptor settings: one
    // line per video (video, truth, prediction), then the accuracy; no frames read.
    const auto man = io::read_manifest(fs::path(o.extracted) / "manifest.csv", false);
    const auto x = pipeline::read_extracted(o.extracted, extraction_settings(o, manifest_provider(o, man)));
    std::size_t right = 0;
    std::printf("video,gesture,predicted\n");
    for (std::size_t i = 0; i < x.videos.size(); ++i) {
      const auto& name = m.class_names()[static_cast<std::size_t>(m.predict(x.videos[i]).label)];
      right += name == x.gestures[i];
      std::printf("%s,%s,%s\n", x.sources[i].c_str(), x.gestures[i].c_str(), name.c_str());
    }
    for (const auto& f : x.failed) std::fprintf(stderr, "kintraj_gesture: warning: %s: not predicted (extraction failed: %s)\n", f.video.c_str(), f.error.c_str());
    std::fprintf(stderr, "kintraj_gesture: %zu of %zu videos predicted as their gesture (%.1f%%)\n", right, x.videos.size(),
                 x.videos.empty() ? 0.0 : 100.0 * static_cast<double>(right) / static_cast<double>(x.videos.size()));
    return 0;
  }
  if (!o.sequence.empty()) {
    const std::string from = cli::tracking_origin(o.model, model.tracking.has_value(), "the library default", given);
    std::fprintf(stderr, "kintraj_gesture: tracking: %s\n", from.c_str());
    std::fprintf(stderr, "kintraj_gesture: %s: %s; tracking: %s\n", o.sequence.c_str(),
                 io::rgbd_sequence(o.sequence, o.seq.options()).setup().c_str(), o.tracking.describe().c_str());
  }
  const auto tracks = o.tracks.empty() ? pipeline::rgbd_sequence_provider(o.tracking, o.seq.options(), o.desc.kin.fps).tracks(o.sequence) : io::read_trajectories(o.tracks);
  const auto p = m.predict(pipeline::describe_video(tracks, o.desc));
  std::printf("%s\n", m.class_names()[static_cast<std::size_t>(p.label)].c_str());
  for (std::size_t c = 0; c < m.class_names().size(); ++c)
    std::printf("  %-20s %9.4f\n", m.class_names()[c].c_str(), p.scores(static_cast<Eigen::Index>(c)));
  return 0;
}

// ---------------------------------------------------------------------------------------------
// demo: render the built-in synthetic RGB-D gesture dataset (kintraj/synth), run the whole
// pipeline (scene flow, dense 3D+t trajectories, kinematic words, SVM) on every video, and
// evaluate leave-one-subject-out, as the paper's Tables 1-3 and Fig. 7, or by another
// protocol (--protocol train:3 on 4 subjects: Table 4).

/// The demo's tracker settings (see demo_options::tracking).
pipeline::video_tracking_params demo_tracking() {
  pipeline::video_tracking_params t;
  t.static_camera = flow::motion_region_params{};
  return t;
}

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

int demo(const demo_options& d) {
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
  std::printf("pipeline: scene flow (%s preset%s) -> dense trajectories (W = %d px, L = %d, static test %s%s) -> kinematic words (k = %d) -> %s SVM\n",
              flow::to_string(tp.flow_preset), tp.static_camera ? (region_noise ? ", noise-aware static-camera motion region" : ", static-camera motion region") : "",
              tp.sampling.stride_px, tp.pruning.length, tp.noise_aware ? "noise-aware" : "absolute spread",
              tp.uses_seed_test() ? " + seed pixel" : "", d.learning.codebook, d.learning.kernel.c_str());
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

  const auto c = classifier(d.learning);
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

// ---------------------------------------------------------------------------------------------
// The command line (examples/common/cli.hpp): every option of every subcommand is checked by
// a validator before any work, so a bad value fails at once (exit 2) whatever the data size.

/// --gestures a,b (demo): the synthetic gestures, by the library's names.
std::vector<synth::gesture> parse_gestures(const std::string& v) {
  std::vector<synth::gesture> out;
  for (const auto& g : split(v, ',')) {
    const auto parsed = synth::parse_gesture(g);
    if (!parsed) throw invalid_argument("unknown gesture '" + g + "' (expected ring, triangle, flexion, rotation, push)");
    out.push_back(*parsed);
  }
  if (out.empty()) throw invalid_argument("no gestures in '" + v + "'");
  return out;
}

/// --size WxH.
void parse_size(const std::string& v, int& w, int& h) {
  const auto x = v.find('x');
  if (x == std::string::npos) throw invalid_argument("expected WxH, got '" + v + "'");
  w = static_cast<int>(integer("W", v.substr(0, x), 1, 100000));
  h = static_cast<int>(integer("H", v.substr(x + 1), 1, 100000));
}

/// demo's options; its own learning defaults (`d.learning`) and the synthetic data's.
struct demo_texts {
  std::string size, gestures, strict = "off", normalise = "off";
  cli::tracking_texts tracking;
  std::string window = "0";
  double noise = 1, variation = 1;
  CLI::Option *noise_opt = nullptr, *variation_opt = nullptr, *window_opt = nullptr;
};

void add_demo_options(CLI::App& c, demo_options& d, demo_texts& t) {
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
  c.add_option("--encoding", d.learning.encoding, "Word assignment")->check(cli::one_of({"hard", "soft"}));
  c.add_option("--kernel", d.learning.kernel, "SVM kernel")->check(kernel_validator());
  c.add_option("--codebook", d.learning.codebook, "Codebook size k (words)")->check(cli::integer(1, 1000000));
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

void finish_demo_options(demo_options& d, const demo_texts& t) {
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

}  // namespace

int main(int argc, char** argv) {
  kintraj::io::remove_temporaries_on_signals();
  CLI::App app{"Bag-of-kinematic-words gesture recognition (docs/learning.md).", "kintraj_gesture"};
  cli::setup(app,
             "kintraj_gesture demo --report kintraj-demo\n"
             "kintraj_gesture eval --dataset manifest.csv --protocol loso --report report/\n"
             "kintraj_gesture train --dataset manifest.csv --model model.yml\n"
             "kintraj_gesture extract --dataset manifest.csv --out features/ --shard 0/4\n"
             "kintraj_gesture eval --extracted features/ --report report/\n"
             "kintraj_gesture predict --model model.yml --sequence recording/");
  app.require_subcommand(1);
  options o;
  option_texts t;

  CLI::App* eval_cmd = app.add_subcommand("eval", "Cross-validate on a dataset manifest and print (and write) the report");
  cli::set_example(*eval_cmd, "kintraj_gesture eval --dataset manifest.csv --protocol train:3 --report report/ --cache cache/");
  auto* eval_dataset = eval_cmd->add_option("--dataset", o.dataset, "Dataset manifest (docs/formats.md)")->check(cli::existing_file());
  eval_cmd->add_option("--extracted", o.extracted, "Extraction folder (kintraj_gesture extract) instead of --dataset: no frames read")
      ->check(cli::existing_folder("extraction folder"))
      ->excludes(eval_dataset);
  eval_cmd->add_option("--protocol", o.protocol,
                       "loso (leave one subject out), kfold:K, subjects:a+b (test on those), train:K (every K-subject training set)")
      ->check(protocol_validator());
  eval_cmd->add_option("--report", o.report, "Report folder (report.json, confusion.png, per_fold.csv)");
  eval_cmd->add_option("--gestures", o.gestures, "Only these gestures of the manifest, comma-separated");
  eval_cmd->add_option("--strict", t.strict, "Videos without descriptors are an error, not a warning")->check(cli::on_off_values());

  CLI::App* train_cmd = app.add_subcommand("train", "Train on a dataset manifest and write the model");
  cli::set_example(*train_cmd, "kintraj_gesture train --dataset manifest.csv --model model.yml");
  auto* train_dataset = train_cmd->add_option("--dataset", o.dataset, "Dataset manifest (docs/formats.md)")->check(cli::existing_file());
  train_cmd->add_option("--extracted", o.extracted, "Extraction folder (kintraj_gesture extract) instead of --dataset: no frames read")
      ->check(cli::existing_folder("extraction folder"))
      ->excludes(train_dataset);
  train_cmd->add_option("--model", o.model, "Model to write (YAML)")->required();
  train_cmd->add_option("--gestures", o.gestures, "Only these gestures of the manifest, comma-separated");
  train_cmd->add_option("--strict", t.strict, "Videos without descriptors, or failed, are an error (no model written), not a warning")
      ->check(cli::on_off_values());

  CLI::App* predict_cmd = app.add_subcommand("predict", "Classify one video (tracks CSV or RGB-D sequence) with a model");
  cli::set_example(*predict_cmd, "kintraj_gesture predict --model model.yml --sequence recording/");
  predict_cmd->add_option("--model", o.model, "Model (kintraj_gesture train)")->required()->check(cli::existing_file("model file"));
  auto* tracks = predict_cmd->add_option("--tracks", o.tracks, "Trajectories CSV (kintraj_track)")->check(cli::existing_file());
  auto* sequence = predict_cmd->add_option("--sequence", o.sequence, "RGB-D sequence folder")
                       ->check(cli::existing_folder("sequence folder"))
                       ->excludes(tracks);
  predict_cmd->add_option("--extracted", o.extracted, "Every video of an extraction folder (kintraj_gesture extract): video,gesture,predicted")
      ->check(cli::existing_folder("extraction folder"))
      ->excludes(tracks)
      ->excludes(sequence);
  for (CLI::App* c : {eval_cmd, train_cmd, predict_cmd}) add_learning_options(*c, o, t);

  CLI::App* extract_cmd = app.add_subcommand("extract", "Compute every video's trajectories and descriptors into a folder (one shard of it)");
  cli::set_example(*extract_cmd, "kintraj_gesture extract --dataset manifest.csv --out features/ --shard 0/4 --jobs 2");
  extract_cmd->add_option("--dataset", o.dataset, "Dataset manifest (docs/formats.md)")->required()->check(cli::existing_file());
  extract_cmd->add_option("--out", o.out, "Extraction folder (created; shared by all shards)")->required();
  std::string shard_text = "0/1";
  extract_cmd->add_option("--shard", shard_text, "This process's part I/N of the manifest (entries i with i % N == I)")
      ->check(cli::parsed_by([](const std::string& v) { (void)pipeline::shard_spec::parse(v); }, "I/N"));
  add_learning_options(*extract_cmd, o, t, /*with_classifier=*/false);

  demo_options d;
  d.learning.command = "eval";
  demo_texts dt;
  CLI::App* demo_cmd = app.add_subcommand("demo", "Render the synthetic RGB-D gesture dataset and run the whole pipeline on it");
  cli::set_example(*demo_cmd, "kintraj_gesture demo --report kintraj-demo --subjects 4 --protocol train:3");
  add_demo_options(*demo_cmd, d, dt);

  const std::vector<cli::alias> aliases = {{"--preset", "--feature-preset"},
                                           {"--window", "--window-frames"},
                                           {"--stride", "--track-stride"},
                                           {"--length", "--track-length"},
                                           {"--roi", "--static-camera"}};
  return cli::run(app, argc, argv, aliases, [&] {
    if (demo_cmd->parsed()) {
      finish_demo_options(d, dt);
      return demo(d);
    }
    const CLI::App* parsed = eval_cmd->parsed()      ? eval_cmd
                             : train_cmd->parsed()   ? train_cmd
                             : extract_cmd->parsed() ? extract_cmd
                                                     : predict_cmd;
    finish_learning_options(*parsed, o, t);
    if (extract_cmd->parsed()) {
      o.command = "extract";
      o.shard = pipeline::shard_spec::parse(shard_text);
      return extract(o);
    }
    if ((eval_cmd->parsed() || train_cmd->parsed()) && o.dataset.empty() == o.extracted.empty())
      throw cli::usage_error(std::string(eval_cmd->parsed() ? "eval" : "train") + " needs exactly one of --dataset manifest.csv and --extracted DIR");
    if (eval_cmd->parsed()) {
      o.command = "eval";
      return eval(o);
    }
    if (train_cmd->parsed()) {
      o.command = "train";
      return train(o);
    }
    o.command = "predict";
    if (!o.tracks.empty() + !o.sequence.empty() + !o.extracted.empty() != 1)
      throw cli::usage_error("predict needs exactly one of --tracks tracks.csv, --sequence DIR and --extracted DIR");
    return predict(o, *predict_cmd, t.tracking);
  });
}
