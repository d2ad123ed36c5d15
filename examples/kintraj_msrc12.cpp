// kintraj_msrc12: converts MSRC-12 skeleton recordings into labelled trajectory samples.
//   kintraj_msrc12 --data DIR --out DIR [--cut-frames BEFORE,AFTER] [--joints all|upper]
//                  [--min-frames N] [--skip-bad] [--quiet]        (--help lists every option)
// Reads every <stem>.csv + <stem>.tagstream pair in --data, cuts one sample per
// annotated instance (BEFORE frames before its action point to AFTER frames after;
// default 30,30, about 1 s each side at 30 Hz), writes one trajectory CSV per sample
// (one track per joint, track_id = joint index) and manifest.csv into --out.
// Bad files are reported one per line on stderr; then nothing is written and the exit
// status is 1, unless --skip-bad converts the good files anyway (exit status 2; a usage
// error is also exit status 2, with nothing converted).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <kintraj/kintraj.hpp>

#include "cli.hpp"

namespace {

/// --cut-frames BEFORE,AFTER: two non-negative integers, frames.
std::pair<int, int> parse_cut(const std::string& w) {
  const auto comma = w.find(',');
  if (comma == std::string::npos) throw kintraj::invalid_argument("expected BEFORE,AFTER (frames), got '" + w + "'");
  auto to_int = [](const std::string& s, const char* what) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || s.empty() || v < 0)
      throw kintraj::invalid_argument(std::string(what) + ": '" + s + "' is not a non-negative integer");
    return v;
  };
  return {to_int(w.substr(0, comma), "BEFORE"), to_int(w.substr(comma + 1), "AFTER")};
}

}  // namespace

int main(int argc, char** argv) {
  kintraj::io::remove_temporaries_on_signals();
  namespace msrc12 = kintraj::io::msrc12;
  namespace cli = kintraj::cli;
  CLI::App app{"Converts MSRC-12 skeleton recordings into labelled trajectory samples and a manifest.", "kintraj_msrc12"};
  cli::setup(app, "kintraj_msrc12 --data MSRC12/data --out msrc12-samples --cut-frames 30,30 --joints upper");
  std::string data_text, out_text, cut = "30,30", joints = "all";
  msrc12::convert_options opt;
  bool quiet = false;
  app.add_option("--data", data_text, "Folder of <stem>.csv + <stem>.tagstream pairs")
      ->required()
      ->check(cli::existing_folder("data folder"));
  app.add_option("--out", out_text, "Output folder: one trajectory CSV per sample and manifest.csv")->required();
  app.add_option("--cut-frames", cut, "Frames kept BEFORE,AFTER each action point")
      ->check(cli::parsed_by(parse_cut, "BEFORE,AFTER"));
  app.add_option("--joints", joints, "Joints kept")->check(cli::one_of({"all", "upper"}));
  app.add_option("--min-frames", opt.cut.min_frames, "Samples with fewer frames are dropped")->check(cli::integer(0, 1000000));
  app.add_flag("--skip-bad", opt.skip_bad, "Convert the good files even when some are bad (exit status 2)");
  app.add_flag("--quiet", quiet, "Do not list the dropped samples");
  return cli::run(app, argc, argv, {{"--window", "--cut-frames"}}, [&] {
    const std::filesystem::path data = data_text, out = out_text;
    std::tie(opt.cut.before, opt.cut.after) = parse_cut(cut);
    if (joints == "upper") opt.cut.joints.assign(msrc12::upper_body_joints.begin(), msrc12::upper_body_joints.end());
    const auto t0 = std::chrono::steady_clock::now();
    const auto rep = msrc12::convert_dataset(data, out, opt);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& e : rep.errors) std::fprintf(stderr, "kintraj_msrc12: %s\n", e.c_str());
    for (const auto& w : rep.warnings) std::fprintf(stderr, "kintraj_msrc12: warning: %s\n", w.c_str());
    if (!quiet)
      for (const auto& d : rep.dropped) std::fprintf(stderr, "kintraj_msrc12: warning: %s\n", d.c_str());
    if (!rep.written) {
      std::fprintf(stderr, "kintraj_msrc12: %zu bad file(s); nothing written (--skip-bad converts the others)\n",
                   rep.errors.size());
      return 1;
    }
    auto lengths = rep.sample_frames;
    std::sort(lengths.begin(), lengths.end());
    std::printf("%zu sequences, %zu subjects, %zu gestures, %zu action points: %zu samples written to %s, %zu dropped\n",
                rep.sequences, rep.subjects.size(), rep.gestures.size(), rep.action_points, rep.samples,
                out.c_str(), rep.dropped.size());
    if (!lengths.empty())
      std::printf("frames per sample: min %d, median %d, max %d; %.2f s\n", lengths.front(), lengths[lengths.size() / 2],
                  lengths.back(), seconds);
    return rep.errors.empty() ? 0 : 2;
  });
}
