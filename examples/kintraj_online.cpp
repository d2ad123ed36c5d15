// kintraj_online: online gesture recognition on a recorded RGB-D sequence, no camera needed.
//   kintraj_online --model model.yml --sequence DIR [--out decisions.csv] [--every N]
//                  [--window-s S] [--min-parts N] [--min-score X] [--min-part-spread METRES]
//                  [--track-stride PX] [--smooth R] [--flow-preset fast|realtime|balanced|accurate]
//                  [--track-length L] [--min-spread M] [--static-test noise|spread] [--static-camera on|off]
//                  [--live]
// The tracker is the one the model's videos were tracked with (its `tracking` section, written
// by kintraj_gesture train); a tracker option given on the command line overrides it, and the
// line "tracking: from model M; --opt given: V" says so.  A model without that section tracks
// with the library's one default (pipeline/video_tracker.hpp), as kintraj_track does.  The
// options given are checked merged with the model's (--region-noise on alone suits a model
// tracked with the static camera).  A folder without camera.yaml: --sensor, --sensor-fps.
// (--help lists every option with its default.)
// Plays the sequence frame by frame through the online recogniser (the same code as
// kintraj_capture --model) and prints one line per decision, then the labelled segments
// (mode-filtered over 2R + 1 decisions, --smooth R, default 2) and the time per frame.
// --live plays the folder as a live source at its frame rate would deliver it: frame i arrives
// at i / fps on a simulated clock that advances by each frame's processing time (reading the
// files is not counted, as a device delivers decoded frames), and a frame that arrives while
// the one before it is still being processed is dropped (a device that hands frames only to an
// idle consumer, without a buffer: latency is then the processing time alone); it reports the frames dropped and the decision latency (the arrival of a
// window's last frame to its decision).  docs/capture.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>

#include "cli.hpp"
#include "sequence_options.hpp"
#include "tracking_options.hpp"

using namespace kintraj;

namespace {

struct options {
  std::string model, sequence, out;
  pipeline::online_params online{};  ///< online.tracking: the library's one tracker default
  kintraj::cli::tracking_texts tracking;
  int smooth = 2;
  bool live = false;
  kintraj::cli::sequence_texts seq;  ///< --camera, --sensor, --sensor-fps, --fps
};

/// The median and the largest of `v` (both 0 when it is empty): the per-frame times and latencies.
struct median_max {
  double median = 0, max = 0;
};
median_max median_and_max(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.back()};
}

/// `tracking` says where o.online.tracking came from (one line, printed before the setup).
int run(const options& o, const pipeline::online_model& model, const std::string& tracking) {
  if (!o.out.empty()) io::check_output_path(o.out, io::standard_output::allowed);
  // With "--out -" standard output carries the CSV: the decision lines go to stderr.
  std::FILE* human = io::is_standard_output(o.out) ? stderr : stdout;
  pipeline::online_recognizer<> r(model, o.online);
  io::rgbd_sequence seq(o.sequence, o.seq.options());
  seq.require_frames(2, "online recognition");
  pipeline::check_sequence_fps(seq, model.descriptors.kin.fps);  // windows and speeds are per second
  std::vector<std::filesystem::path> inputs = {o.model};
  for (std::size_t i = 0; i < seq.size(); ++i) {
    inputs.push_back(seq.files(i).colour);
    inputs.push_back(seq.files(i).depth);
  }
  io::refuse_output_equal_to_inputs({o.out}, inputs);
  std::fprintf(stderr, "kintraj_online: tracking: %s\n", tracking.c_str());
  std::fprintf(stderr, "kintraj_online: %s: %s; tracking: %s\n", o.sequence.c_str(), seq.setup().c_str(),
               r.params().tracking.describe().c_str());
  const auto& names = r.class_names();
  std::vector<pipeline::online_decision> decisions;
  std::vector<double> ms, latency_ms;
  // --live: the simulated clock (ms): frame i arrives at i * period; busy until the push of
  // the last frame taken ends.
  const double period_ms = 1000.0 / model.descriptors.kin.fps;
  double busy_until_ms = 0;
  std::size_t arrived = 0, dropped = 0;
  using clock = std::chrono::steady_clock;
  // Progress as every program shows it (detail/progress.hpp): a bar on a terminal, plain
  // periodic lines in a log or under a scheduler (KINTRAJ_PROGRESS=off|bar|lines).
  auto progress = kintraj::detail::progress_bar::on_stderr(seq.size(), "frames", "online");
  while (true) {
    std::optional<rgbd_frame> f = seq.next();
    if (!f) break;
    const double arrival_ms = static_cast<double>(arrived++) * period_ms;
    if (o.live && arrival_ms < busy_until_ms) {
      ++dropped;
      progress.update(arrived);
      continue;
    }
    const auto t0 = clock::now();
    const auto d = r.push(std::move(*f));
    ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
    busy_until_ms = arrival_ms + ms.back();
    progress.update(arrived);
    if (!d) continue;
    latency_ms.push_back(ms.back());
    decisions.push_back(*d);
    std::fprintf(human, "frame %6d  t %8.3f s  %-12s %8.4f  (%zu parts, %s)\n", d->frame, d->time_s, d->name(names).c_str(), d->score,
                d->parts, pipeline::to_string(d->kind));
  }
  progress.finish();
  std::fprintf(human, "segments:\n");
  for (const auto& s : pipeline::decision_segments(pipeline::smooth_decisions(decisions, o.smooth), o.online.every_frames))
    std::fprintf(human, "  frames %6d - %6d  %s\n", s.first_frame, s.last_frame, names[static_cast<std::size_t>(s.label)].c_str());
  const median_max per_frame = median_and_max(ms);
  std::fprintf(human, "decisions: %zu over %zu frames; time per frame: median %.1f ms, max %.1f ms\n", decisions.size(), ms.size(),
              per_frame.median, per_frame.max);
  if (o.live) {
    const median_max latency = median_and_max(latency_ms);
    std::fprintf(human, "live at %.6g fps: %zu of %zu frames dropped; decision latency median %.1f ms, max %.1f ms\n",
                 model.descriptors.kin.fps, dropped, arrived, latency.median, latency.max);
  }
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
  namespace cli = kintraj::cli;
  kintraj::io::remove_temporaries_on_signals();
  CLI::App app{"Online gesture recognition on a recorded RGB-D sequence (the recogniser of kintraj_capture --model).\n"
               "The tracker options (--flow-preset ... --region-noise) default to the model's tracking section; the\n"
               "defaults shown serve a model without one.",
               "kintraj_online"};
  cli::setup(app, "kintraj_online --model model.yml --sequence recording/ --out decisions.csv --every 10 --window-s 2");
  options o;
  app.add_option("--model", o.model, "Online model (kintraj_gesture train)")->required()->check(cli::existing_file("model file"));
  app.add_option("--sequence", o.sequence, "RGB-D sequence folder (docs/formats.md)")
      ->required()
      ->check(cli::existing_folder("sequence folder"));
  cli::add_sequence_options(app, o.seq);
  app.add_option("--out", o.out, "Decisions as CSV ('-': standard output)");
  app.add_option("--every", o.online.every_frames, "A decision after every N-th frame")->check(cli::integer(1, 1000000));
  app.add_option("--window-s", o.online.window_s, "Sliding window, seconds")->check(cli::positive());
  app.add_option("--min-parts", o.online.min_parts, "Fewer counting track parts in the window: no gesture")
      ->check(cli::integer(1, 1000000));
  app.add_option("--min-score", o.online.min_score, "Decisions scoring lower are 'no gesture'")
      ->check(cli::in_range(-HUGE_VAL, HUGE_VAL));
  app.add_option("--min-part-spread", o.online.min_spread_m, "A track part counts when its lateral spread is at least this, metres")
      ->check(cli::non_negative());
  cli::add_tracking_options(app, o.online.tracking, o.tracking);
  app.add_option("--smooth", o.smooth, "Segments: mode filter over 2R + 1 decisions")->check(cli::integer(0, 1000));
  app.add_flag("--live", o.live,
               "Play the folder as a live source at the model's frame rate would deliver it (a frame arriving while the one before "
               "is processed is dropped); report dropped frames and decision latency");
  return cli::run(app, argc, argv,
                  {{"--preset", "--flow-preset"}, {"--stride", "--track-stride"}, {"--spread", "--min-part-spread"},
                   {"--window", "--window-s"}},
                  [&] {
                    // The tracker of the model's `tracking` section (how its training videos
                    // were tracked), the tracker options given here overriding it; a model
                    // without one: the library default with the options given.
                    const pipeline::online_model model = pipeline::load_online_model(o.model);
                    std::vector<std::string> given;
                    o.online.tracking = cli::tracking_over(app, o.tracking, o.online.tracking,
                                                           model.tracking.value_or(pipeline::online_params{}.tracking), given);
                    const std::string tracking = cli::tracking_origin(o.model, model.tracking.has_value(), "the library default", given);
                    try {
                      o.online.validate();
                    } catch (const invalid_argument& e) {
                      throw cli::usage_error(e.what());
                    }
                    return run(o, model, tracking);
                  });
}
