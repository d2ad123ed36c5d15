// kintraj_gesture: bag-of-kinematic-words gesture recognition on a dataset manifest.
//   kintraj_gesture eval    --dataset manifest.csv | --extracted DIR  [--protocol loso|kfold:K|subjects:a+b|train:K] [--report DIR]
//   kintraj_gesture train   --dataset manifest.csv | --extracted DIR  --model model.yml
//   kintraj_gesture predict --model model.yml  --tracks tracks.csv | --sequence DIR | --extracted DIR
//   kintraj_gesture extract --dataset manifest.csv --out DIR [--shard I/N] [--jobs N]
//   kintraj_gesture demo    [--report DIR] [--subjects N] [--protocol ...]   (the synthetic dataset, end to end)
// Sequence manifests and --sequence run scene flow + the dense tracker (predict: with the model's
// tracking section, options given overriding it).  `kintraj_gesture <command> --help` lists every
// option with its default; README.md ("Options") what each means, and what --strict does with
// videos that fail; docs/learning.md the pipeline, the protocols, the per-fold table, the cache and
// the report; docs/synth.md the demo's --difficulty, --noise and --variation.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>
#include <kintraj/pipeline/evaluation.hpp>
#include <kintraj/pipeline/extraction.hpp>
#include <kintraj/pipeline/model_file.hpp>
#include <kintraj/pipeline/video_descriptors.hpp>

#include "cli.hpp"
#include "gesture_data.hpp"
#include "gesture_commands.hpp"
#include "gesture_demo.hpp"
#include "learning_options.hpp"
#include "tracking_options.hpp"

namespace fs = std::filesystem;
namespace cli = kintraj::cli;
using namespace kintraj;

namespace {

// options, load, classifier, demo, ... (examples/common/learning_options.hpp, gesture_data.hpp, gesture_demo.hpp).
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
  m.fit(v, d.labels, d.classes, d.subjects);  // the subjects: the groups of --mirror select
  for (const auto& n : m.notes())  // mirror select's choice is information, the others warnings
    std::fprintf(stderr, "kintraj_gesture: %s%s\n", is_mirror_note(n) ? "" : "warning: ", n.c_str());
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
    const auto p = pipeline::predict_extracted(m, x);
    std::printf("video,gesture,predicted\n");
    for (std::size_t i = 0; i < x.videos.size(); ++i)
      std::printf("%s,%s,%s\n", x.sources[i].c_str(), x.gestures[i].c_str(), p.predicted[i].c_str());
    for (const auto& f : x.failed) std::fprintf(stderr, "kintraj_gesture: warning: %s: not predicted (extraction failed: %s)\n", f.video.c_str(), f.error.c_str());
    std::fprintf(stderr, "kintraj_gesture: %zu of %zu videos predicted as their gesture (%.1f%%)\n", p.right, x.videos.size(),
                 x.videos.empty() ? 0.0 : 100.0 * static_cast<double>(p.right) / static_cast<double>(x.videos.size()));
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

}  // namespace

// The command line (examples/common/cli.hpp; the subcommands in gesture_commands.hpp, their
// options in learning_options.hpp and gesture_demo.hpp): every value is checked before any work.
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
  CLI::App* eval_cmd = add_eval_command(app, o, t);
  CLI::App* train_cmd = add_train_command(app, o, t);
  CLI::App* predict_cmd = add_predict_command(app, o);
  for (CLI::App* c : {eval_cmd, train_cmd, predict_cmd}) add_learning_options(*c, o, t);
  CLI::App* extract_cmd = add_extract_command(app, o, t);
  demo_options d;
  demo_texts dt;
  CLI::App* demo_cmd = add_demo_command(app, d, dt);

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
      o.shard = pipeline::shard_spec::parse(t.shard);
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
