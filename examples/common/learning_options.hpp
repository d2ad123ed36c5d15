#ifndef KINTRAJ_EXAMPLES_COMMON_LEARNING_OPTIONS_HPP
#define KINTRAJ_EXAMPLES_COMMON_LEARNING_OPTIONS_HPP

/// \file
/// kintraj_gesture's options (eval, train, predict, extract): the settings struct `options`,
/// the options of the kinematic words and the classifier (`add_learning_options`), applied
/// after parsing in the order the pipeline needs (`finish_learning_options`), and the
/// classifier they describe (`classifier`).  Every value is checked by a validator before any
/// work, so a bad value fails at once (exit 2) whatever the data size (README.md, "Options").

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <kintraj/kintraj.hpp>
#include <kintraj/pipeline/feature_spec.hpp>
#include <kintraj/pipeline/video_descriptors.hpp>

#include "cli.hpp"
#include "sequence_options.hpp"
#include "tracking_options.hpp"

namespace kintraj::cli::gesture {

/// The non-empty pieces of `s` between the separators `sep` ("a,,b" -> {"a", "b"}).
inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, sep);)
    if (!x.empty()) out.push_back(x);
  return out;
}

/// The finite number `v` (`cli::finite_number`, the whole text); else `invalid_argument`
/// naming `flag`.
inline double number(const std::string& flag, const std::string& v) {
  if (const auto x = cli::finite_number(v)) return *x;
  throw invalid_argument(flag + ": '" + v + "' is not a finite number");
}

/// A decimal integer option in [lo, hi], as `cli::integer` takes them ("2.5", "1e1" and "0x10"
/// are refused, not rounded); else `invalid_argument` naming `flag`.
inline long long integer(const std::string& flag, const std::string& v, long long lo, long long hi) {
  const auto x = cli::decimal_integer(v);
  if (!x) (void)number(flag, v);  // not a number at all: said so
  if (!x || *x < lo || *x > hi)
    throw invalid_argument(flag + ": '" + v + "' is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return *x;
}

/// Every setting of a kintraj_gesture run but the demo's, parsed and applied.
struct options {
  std::string command, dataset, protocol = "loso", report, cache, model, tracks, sequence, preset = "dense";
  std::string extracted;  ///< eval/train: an extraction folder (extract --out) instead of --dataset
  std::string out;        ///< extract: the extraction folder
  pipeline::shard_spec shard{};
  int jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));  ///< videos at a time
  std::string gestures, kernel = "chi2", encoding = "soft", c_grid;  // encoding: the dense preset's
  std::string mirror = "off";  ///< mirror copies of the training videos (learn::mirror_copies)
  int codebook = 250;
  int components = 16;  ///< --encoding fisher: Gaussians per channel
  unsigned seed = 1;
  bool strict = false;  ///< eval, train: videos without descriptors, or failed, are an error
  /// How tracks become descriptors (the `dense` feature preset by default; docs/learning.md).
  pipeline::video_descriptor_params desc{};
  /// RGB-D sequences (sequence manifests, predict --sequence): scene flow + dense tracker,
  /// with the library's one tracker default (pipeline/video_tracker.hpp).
  pipeline::video_tracking_params tracking{};
  cli::sequence_texts seq;  ///< --camera, --sensor, --sensor-fps: sequence folders without camera.yaml
};

/// The descriptors' mirror parity (pipeline::feature_spec::mirror_parity) for --mirror; throws
/// `invalid_argument` naming the option when the features have none.
inline std::vector<Eigen::VectorXd> mirror_parity(const options& o) {
  const auto p = o.desc.mirror_parity();
  if (!p)
    throw invalid_argument("--mirror " + o.mirror + ": the descriptors (--features " + o.desc.features + ", --channels " + o.desc.channels +
                           ") have no mirror image; it needs camera-frame features (kin, tshape) on one channel");
  return *p;
}

/// The bag-of-words classifier `o` describes (codebook, kernel, encoding, C grid, channel weights).
inline learn::classifier_params classifier(const options& o) {
  learn::classifier_params p;
  p.codebook.k = o.codebook;
  p.codebook.seed = o.seed;
  p.kernel = learn::kernel_from_string(o.kernel);
  p.encoding = bow::assignment_from_string(o.encoding);
  p.mixture.k = o.components;
  p.channel_weights = o.desc.channel_weights();  // a pyramid's cells weigh as one channel
  p.mirror = learn::mirror_copies_from_string(o.mirror);
  if (p.mirror != learn::mirror_copies::off) p.mirror_parity = mirror_parity(o);
  if (!o.c_grid.empty()) {
    p.c_grid.clear();
    for (const auto& c : split(o.c_grid, ',')) p.c_grid.push_back(number("--C", c));
  }
  return p;
}

/// True for a note of learn::bow_classifier's mirror select (its choice, or why it could not run).
inline bool is_mirror_note(const std::string& n) {
  return n.rfind("mirror copies ", 0) == 0 || n.find(": mirror copies ") != std::string::npos;
}

/// The folds' choices of --mirror select, one line each; of the other notes (e.g. a codebook
/// clamped to the descriptors there were) the first, and how many more there are: usually one
/// per fold and channel, all alike.
inline void print_notes(const std::vector<std::string>& notes) {
  std::vector<std::string> warnings;
  for (const auto& n : notes)
    if (is_mirror_note(n)) std::fprintf(stderr, "kintraj_gesture: %s\n", n.c_str());
    else warnings.push_back(n);
  if (!warnings.empty())
    std::fprintf(stderr, "kintraj_gesture: warning: %s%s\n", warnings.front().c_str(),
                 warnings.size() > 1 ? (" (and " + std::to_string(warnings.size() - 1) + " more such notes)").c_str() : "");
}

/// The option texts applied after parsing (their order matters: the feature preset first).
struct option_texts {
  cli::tracking_texts tracking;  ///< --flow-preset, --static-camera, ... (tracking_options.hpp)
  std::string strict = "off", normalise = "off";
  std::string window = "0:5";  ///< --window-frames L[:STRIDE]
  std::string feature_preset = "dense";
  std::string shard = "0/1";  ///< extract's --shard I/N (pipeline::shard_spec::parse)
};

/// --window-frames L[:STRIDE]: per-window descriptors of L frames every STRIDE frames (0: whole
/// trajectories).
inline void parse_window(const std::string& v, int& window, int& stride) {
  const auto p = split(v, ':');
  if (p.empty() || p.size() > 2) throw invalid_argument("expected L or L:STRIDE (frames), got '" + v + "'");
  window = static_cast<int>(integer("L", p[0], 0, 1000000));
  if (p.size() > 1) stride = static_cast<int>(integer("STRIDE", p[1], 1, 1000000));
}

/// The validator of --window-frames (parse_window).
inline CLI::Validator window_validator() {
  return cli::parsed_by(
      [](const std::string& v) {
        int w = 0, s = 5;
        parse_window(v, w, s);
      },
      "L[:STRIDE]");
}

/// --features a,b: each of kin, tshape, bkin, pos, disp, shape (pipeline::parse_features).
inline void check_features(const std::string& v) { (void)pipeline::parse_features(v); }

/// The validator of --kernel (learn::kernel_from_string).
inline CLI::Validator kernel_validator() {
  return cli::parsed_by(learn::kernel_from_string, cli::names_of({learn::kernel_type::chi2, learn::kernel_type::rbf,
                                                                   learn::kernel_type::linear},
                                                                  [](learn::kernel_type k) { return learn::to_string(k); }));
}

/// The validator of --protocol (learn::protocol::parse).
inline CLI::Validator protocol_validator() {
  return cli::parsed_by(learn::protocol::parse, "{loso,kfold:K,subjects:a+b,train:K}");
}

/// --mirror off|on|select (learn::classifier_params::mirror).
inline void add_mirror_option(CLI::App& c, options& o) {
  c.add_option("--mirror", o.mirror,
               "Mirror copies of the training videos, for left-handed people: off, on, or select (on where a "
               "leave-one-subject-out inside the training videos scores higher); camera-frame features on one channel only")
      ->check(cli::one_of({"off", "on", "select"}));
}

/// The options of the kinematic words and the classifier (eval, train, predict); extract
/// (`with_classifier` false) has those of the descriptors alone.
inline void add_learning_options(CLI::App& c, options& o, option_texts& t, bool with_classifier = true) {
  if (with_classifier) c.add_option("--cache", o.cache, "Descriptor cache folder (reused across runs)");
  c.add_option("--feature-preset", t.feature_preset,
               "dense: kin + tshape on depth-smoothed whole tracks, k = 250; paper: the paper's 8 scalars alone; "
               "skeleton: 30-frame windows, joint groups, body frame")
      ->check(cli::one_of({"dense", "paper", "skeleton"}));
  cli::add_tracking_options(c, o.tracking, t.tracking);
  cli::add_sequence_options(c, o.seq, /*with_fps=*/false);  // --fps: below, with the descriptors'
  c.add_option("--normalise", t.normalise, "kin features: per-video scale and tempo first")->check(cli::on_off_values());
  c.add_option("--channels", o.desc.channels, "all, or track-id groups 0-3/4-7/...")
      ->check(cli::parsed_by(
          [](const std::string& v) {
            try {
              (void)pipeline::channel_map(v);
            } catch (const invalid_argument& e) {
              const std::string m = e.what(), prefix = "channels: ";
              throw invalid_argument(m.rfind(prefix, 0) == 0 ? m.substr(prefix.size()) : m);
            }
          },
          ""));
  c.add_option("--features", o.desc.features, "Per-window features, comma-separated: kin, tshape, bkin, pos, disp, shape")
      ->check(cli::parsed_by(check_features, ""));
  c.add_option("--depth-sigma", o.desc.depth_sigma_frames, "Depth smoothing along the tracks before the features, frames (0: off)")
      ->check(cli::non_negative());
  c.add_option("--pyramid", o.desc.pyramid, "Temporal pyramid levels (channels per joint group: 2^LEVELS - 1)")
      ->check(cli::integer(1, 4));
  c.add_option("--fps", o.desc.kin.fps,
               "Frame rate of the data, frames per second: overrides every sequence folder's own (as in kintraj_track and "
               "kintraj_online), and the descriptors are computed at it (predict: at the model's, which the data must match); "
               "without it, a folder stating another rate than 30 is refused")
      ->check(cli::positive());
  c.add_option("--window-frames", t.window, "Descriptor windows: L frames every STRIDE frames (0: whole tracks)")
      ->check(window_validator());
  c.add_option("--jobs", o.jobs, "Videos processed at a time (each on one thread)")->check(cli::integer(1, 4096));
  if (!with_classifier) return;
  c.add_option("--kernel", o.kernel, "SVM kernel")->check(kernel_validator());
  c.add_option("--encoding", o.encoding,
               "Word assignment, or fisher: Fisher vectors of a Gaussian mixture, linear kernel (default: the feature preset's: soft "
               "for dense, hard for paper and skeleton)")
      ->check(cli::one_of({"hard", "soft", "fisher"}));
  c.add_option("--components", o.components, "Gaussians per channel of --encoding fisher")->check(cli::integer(1, 100000));
  c.add_option("--C", o.c_grid, "SVM C values to cross-validate, comma-separated (default: the library's grid)")
      ->check(cli::parsed_by(
          [](const std::string& v) {
            for (const auto& x : split(v, ','))
              if (!(number("C", x) > 0)) throw invalid_argument("C must be > 0, got '" + x + "'");
          },
          "C1,C2,..."));
  c.add_option("--codebook", o.codebook, "Codebook size k (words)")->check(cli::integer(1, 1000000));
  add_mirror_option(c, o);
  c.add_option("--seed", o.seed, "Seed of k-means and of the folds")->check(cli::integer(0, 4294967295LL));
  c.add_option("--step", o.desc.kin.step_m, "Resampling step along the trajectory, metres")->check(cli::positive());
  c.add_option("--sigma", o.desc.kin.smoothing_sigma_frames, "Smoothing, frames")->check(cli::non_negative());
}

/// Applies the option texts of the parsed subcommand `c` in the order the pipeline needs;
/// `invalid_argument` from contradicting options becomes a usage error.
inline void finish_learning_options(const CLI::App& c, options& o, const option_texts& t) {
  const auto given = [&](const char* name) {
    const CLI::Option* opt = c.get_option_no_throw(name);  // extract has no classifier options
    return opt && opt->count() > 0;
  };
  try {
    // The library's presets (pipeline::video_descriptor_params::preset); explicit flags win.
    const auto preset = pipeline::video_descriptor_params::preset(t.feature_preset);
    if (!given("--window-frames")) {
      o.desc.window = preset.window;
      o.desc.stride = preset.stride;
    }
    if (!given("--channels")) o.desc.channels = preset.channels;
    if (!given("--codebook")) o.codebook = pipeline::video_descriptor_params::default_codebook(t.feature_preset);
    if (!given("--encoding"))
      o.encoding = bow::to_string(pipeline::video_descriptor_params::default_encoding(t.feature_preset));
    if (!given("--features")) o.desc.features = preset.features;
    if (!given("--depth-sigma")) o.desc.depth_sigma_frames = preset.depth_sigma_frames;
    o.preset = t.feature_preset;
    // --fps means what it means in every program, the data's frame rate: the folders are read
    // at it whatever they state (docs/formats.md, "Frame rate").
    if (given("--fps")) o.seq.fps = o.desc.kin.fps;
    if (given("--window-frames")) parse_window(t.window, o.desc.window, o.desc.stride);
    // predict checks the tracker options merged with the model's tracking section (predict()).
    if (c.get_name() != "predict") cli::apply_tracking_options(t.tracking, o.tracking);
    o.strict = cli::on_off(t.strict);
    o.desc.normalise = cli::on_off(t.normalise);
    if (o.mirror != "off") (void)mirror_parity(o);  // the features must have a mirror image
  } catch (const invalid_argument& e) {
    throw cli::usage_error(e.what());
  }
}

}  // namespace kintraj::cli::gesture

#endif  // KINTRAJ_EXAMPLES_COMMON_LEARNING_OPTIONS_HPP
