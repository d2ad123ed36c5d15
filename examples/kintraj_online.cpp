// kintraj_online: online gesture recognition on a recorded RGB-D sequence, no camera needed.
//   kintraj_online --model model.yml --sequence DIR [--out decisions.csv] [--every N]
//                  [--window S] [--min-parts N] [--min-score X] [--spread METRES] [--stride PX]
//                  [--smooth R] [--preset fast|realtime|balanced|accurate]
// Plays the sequence frame by frame through the online recogniser (the same code as
// kintraj_capture --model) and prints one line per decision, then the labelled segments
// (mode-filtered over 2R + 1 decisions, --smooth R, default 2) and the time per frame.  docs/capture.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <kintraj/kintraj.hpp>

using namespace kintraj;

namespace {

struct options {
  std::string model, sequence, out;
  pipeline::online_params online{};
  int smooth = 2;
};

double number(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (...) {
  }
  throw invalid_argument(flag + ": '" + v + "' is not a number");
}

options parse(int argc, char** argv) {
  options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || i + 1 >= argc) throw invalid_argument("expected '--option value', got '" + a + "'");
    const std::string v = argv[++i];
    if (a == "--model") o.model = v;
    else if (a == "--sequence") o.sequence = v;
    else if (a == "--out") o.out = v;
    else if (a == "--every") o.online.every_frames = static_cast<int>(number(a, v));
    else if (a == "--window") o.online.window_s = number(a, v);
    else if (a == "--min-parts") o.online.min_parts = static_cast<int>(number(a, v));
    else if (a == "--min-score") o.online.min_score = number(a, v);
    else if (a == "--smooth") o.smooth = static_cast<int>(number(a, v));
    else if (a == "--spread") o.online.min_spread_m = number(a, v);
    else if (a == "--stride") o.online.tracking.sampling.stride_px = static_cast<int>(number(a, v));
    else if (a == "--preset") o.online.tracking.flow_preset = flow::preset_from_string(v);
    else throw invalid_argument("unknown option '" + a + "'");
  }
  if (o.smooth < 0) throw invalid_argument("--smooth must be >= 0");
  if (o.online.tracking.sampling.stride_px < 1) throw invalid_argument("--stride must be >= 1");
  if (o.model.empty()) throw invalid_argument("--model model.yml is required");
  if (o.sequence.empty()) throw invalid_argument("--sequence DIR is required");
  o.online.validate();
  return o;
}

int run(const options& o) {
  if (!o.out.empty()) io::check_output_path(o.out, io::standard_output::allowed);
  // With "--out -" standard output carries the CSV: the decision lines go to stderr.
  std::FILE* human = io::is_standard_output(o.out) ? stderr : stdout;
  const pipeline::online_model model = pipeline::load_online_model(o.model);
  pipeline::online_recognizer<> r(model, o.online);
  io::rgbd_sequence seq(o.sequence);
  seq.require_frames(2, "online recognition");
  std::fprintf(stderr, "kintraj_online: %s: %s\n", o.sequence.c_str(), seq.setup().c_str());
  pipeline::check_sequence_fps(seq, model.descriptors.kin.fps);  // windows and speeds are per second
  std::vector<std::filesystem::path> inputs = {o.model};
  for (std::size_t i = 0; i < seq.size(); ++i) {
    inputs.push_back(seq.files(i).colour);
    inputs.push_back(seq.files(i).depth);
  }
  io::refuse_output_equal_to_inputs({o.out}, inputs);
  const auto& names = r.class_names();
  std::vector<pipeline::online_decision> decisions;
  std::vector<double> ms;
  using clock = std::chrono::steady_clock;
  while (true) {
    std::optional<rgbd_frame> f = seq.next();
    if (!f) break;
    const auto t0 = clock::now();
    const auto d = r.push(std::move(*f));
    ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
    if (!d) continue;
    decisions.push_back(*d);
    std::fprintf(human, "frame %6d  t %8.3f s  %-12s %8.4f  (%zu parts, %s)\n", d->frame, d->time_s, d->name(names).c_str(), d->score,
                d->parts, pipeline::to_string(d->kind));
  }
  std::fprintf(human, "segments:\n");
  for (const auto& s : pipeline::decision_segments(pipeline::smooth_decisions(decisions, o.smooth), o.online.every_frames))
    std::fprintf(human, "  frames %6d - %6d  %s\n", s.first_frame, s.last_frame, names[static_cast<std::size_t>(s.label)].c_str());
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  std::fprintf(human, "decisions: %zu over %zu frames; time per frame: median %.1f ms, max %.1f ms\n", decisions.size(), ms.size(),
              sorted[sorted.size() / 2], sorted.back());
  if (!o.out.empty()) {
    std::ostringstream out;
    out << "frame,first_frame,time_s,label,score,parts,kind\n";
    for (const auto& d : decisions)
      out << d.frame << ',' << d.first_frame << ',' << d.time_s << ',' << d.name(names) << ',' << d.score << ',' << d.parts
          << ',' << pipeline::to_string(d.kind) << '\n';
    io::write_file(o.out, out.str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  kintraj::io::remove_temporaries_on_signals();
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kintraj_online: %s\n", e.what());
    return 1;
  }
}
