#ifndef KINTRAJ_EXAMPLES_COMMON_GESTURE_COMMANDS_HPP
#define KINTRAJ_EXAMPLES_COMMON_GESTURE_COMMANDS_HPP

/// \file
/// kintraj_gesture's subcommands on the command line: `add_eval_command`, `add_train_command`,
/// `add_predict_command`, `add_extract_command` and `add_demo_command` each add one to the
/// program's `CLI::App` with its own options, bound to the settings the program runs with, and
/// return it so the program can tell which one was parsed; the options they share are
/// learning_options.hpp's (`add_learning_options`, added to eval, train and predict after all
/// three exist, as kintraj_gesture has always done) and gesture_demo.hpp's.  The order they are
/// added in is the order of `--help`.  (CLI11 lists an option's `Excludes:` in the order of the
/// options' addresses, so a different order of allocations can reorder that list.)

#include <string>

#include <CLI/CLI.hpp>

#include <kintraj/pipeline/extraction.hpp>

#include "cli.hpp"
#include "gesture_demo.hpp"
#include "learning_options.hpp"

namespace kintraj::cli::gesture {

/// --dataset manifest.csv or (excluding it) --extracted DIR: the input of eval and train.
inline void add_dataset_or_extracted(CLI::App& c, options& o) {
  auto* dataset = c.add_option("--dataset", o.dataset, "Dataset manifest (docs/formats.md)")->check(cli::existing_file());
  c.add_option("--extracted", o.extracted, "Extraction folder (kintraj_gesture extract) instead of --dataset: no frames read")
      ->check(cli::existing_folder("extraction folder"))
      ->excludes(dataset);
}

/// eval: --dataset or --extracted, --protocol, --report, --gestures, --strict (the learning
/// options: `add_learning_options`, once eval, train and predict are all added).
inline CLI::App* add_eval_command(CLI::App& app, options& o, option_texts& t) {
  CLI::App* c = app.add_subcommand("eval", "Cross-validate on a dataset manifest and print (and write) the report");
  cli::set_example(*c, "kintraj_gesture eval --dataset manifest.csv --protocol train:3 --report report/ --cache cache/");
  add_dataset_or_extracted(*c, o);
  c->add_option("--protocol", o.protocol,
                "loso (leave one subject out), kfold:K, subjects:a+b (test on those), train:K (every K-subject training set)")
      ->check(protocol_validator());
  c->add_option("--report", o.report, "Report folder (report.json, confusion.png, per_fold.csv)");
  c->add_option("--gestures", o.gestures, "Only these gestures of the manifest, comma-separated");
  c->add_option("--strict", t.strict, "Videos without descriptors are an error, not a warning")->check(cli::on_off_values());
  return c;
}

/// train: --dataset or --extracted, --model (required), --gestures, --strict (the learning
/// options: as eval's).
inline CLI::App* add_train_command(CLI::App& app, options& o, option_texts& t) {
  CLI::App* c = app.add_subcommand("train", "Train on a dataset manifest and write the model");
  cli::set_example(*c, "kintraj_gesture train --dataset manifest.csv --model model.yml");
  add_dataset_or_extracted(*c, o);
  c->add_option("--model", o.model, "Model to write (YAML)")->required();
  c->add_option("--gestures", o.gestures, "Only these gestures of the manifest, comma-separated");
  c->add_option("--strict", t.strict, "Videos without descriptors, or failed, are an error (no model written), not a warning")
      ->check(cli::on_off_values());
  return c;
}

/// predict: --model (required), one of --tracks, --sequence and --extracted (the learning
/// options: as eval's).
inline CLI::App* add_predict_command(CLI::App& app, options& o) {
  CLI::App* c = app.add_subcommand("predict", "Classify one video (tracks CSV or RGB-D sequence) with a model");
  cli::set_example(*c, "kintraj_gesture predict --model model.yml --sequence recording/");
  c->add_option("--model", o.model, "Model (kintraj_gesture train)")->required()->check(cli::existing_file("model file"));
  auto* tracks = c->add_option("--tracks", o.tracks, "Trajectories CSV (kintraj_track)")->check(cli::existing_file());
  auto* sequence = c->add_option("--sequence", o.sequence, "RGB-D sequence folder")
                       ->check(cli::existing_folder("sequence folder"))
                       ->excludes(tracks);
  c->add_option("--extracted", o.extracted, "Every video of an extraction folder (kintraj_gesture extract): video,gesture,predicted")
      ->check(cli::existing_folder("extraction folder"))
      ->excludes(tracks)
      ->excludes(sequence);
  return c;
}

/// extract: --dataset and --out (required), --shard I/N into `t.shard` (checked by
/// `pipeline::shard_spec::parse`), then the descriptor options (no classifier's).
inline CLI::App* add_extract_command(CLI::App& app, options& o, option_texts& t) {
  CLI::App* c = app.add_subcommand("extract", "Compute every video's trajectories and descriptors into a folder (one shard of it)");
  cli::set_example(*c, "kintraj_gesture extract --dataset manifest.csv --out features/ --shard 0/4 --jobs 2");
  c->add_option("--dataset", o.dataset, "Dataset manifest (docs/formats.md)")->required()->check(cli::existing_file());
  c->add_option("--out", o.out, "Extraction folder (created; shared by all shards)")->required();
  c->add_option("--shard", t.shard, "This process's part I/N of the manifest (entries i with i % N == I)")
      ->check(cli::parsed_by([](const std::string& v) { (void)pipeline::shard_spec::parse(v); }, "I/N"));
  add_learning_options(*c, o, t, /*with_classifier=*/false);
  return c;
}

/// demo: the options of gesture_demo.hpp (`add_demo_options`), its learning run as eval's.
inline CLI::App* add_demo_command(CLI::App& app, demo_options& d, demo_texts& t) {
  d.learning.command = "eval";
  CLI::App* c = app.add_subcommand("demo", "Render the synthetic RGB-D gesture dataset and run the whole pipeline on it");
  cli::set_example(*c, "kintraj_gesture demo --report kintraj-demo --subjects 4 --protocol train:3");
  add_demo_options(*c, d, t);
  return c;
}

}  // namespace kintraj::cli::gesture

#endif  // KINTRAJ_EXAMPLES_COMMON_GESTURE_COMMANDS_HPP
