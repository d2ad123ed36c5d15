// kintraj_capture: RGB-D capture from an OpenNI2 device (Kinect v1, Xtion) or an .oni file.
//   kintraj_capture [--oni FILE] [--record DIR] [--model model.yml] [--show] [--frames N]
//                   [--timeout-ms MS] [--every N] [--window-s S] [--min-parts N] [--min-score X]
// (--help lists every option with its default.)
// --record writes the folder layout (rgb/, depth/, camera.yaml from the device);
// --model runs online gesture recognition and prints "frame time label score";
// --show opens a window with the tracks and the label (needs a display).
// No device: prints "no OpenNI2 device found" and exits with code 2.  docs/capture.md.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include <kintraj/io/openni2.hpp>
#include <kintraj/kintraj.hpp>

#include "cli.hpp"
#include "tracking_options.hpp"

using namespace kintraj;

static_assert(kintraj::FrameSource<io::openni2_source>);

namespace {

volatile std::sig_atomic_t stop_requested = 0;
void on_signal(int) { stop_requested = 1; }

struct options {
  std::string oni, record, model;
  bool show = false;
  long long frames = -1;
  int timeout_ms = 2000;
  pipeline::online_params online{};
};

/// `s` with runs of whitespace (OpenNI2's messages hold newlines and tabs) as one space, trimmed.
std::string one_line(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool space = c == '\n' || c == '\t' || c == '\r' || c == ' ';
    if (space) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

bool have_display() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

int run(const options& o) {
  std::optional<io::openni2_source> source;
  try {
    source.emplace(o.oni, o.timeout_ms);
  } catch (const io::device_not_found& e) {
    std::string why = one_line(e.what());
    if (o.oni.empty() && why.find("no OpenNI2 device found") == std::string::npos) why = "no OpenNI2 device found (" + why + ")";
    std::fprintf(stderr, "kintraj_capture: %s\n", why.c_str());
    return 2;
  }
  const pinhole_camera<double> camera = source->camera();
  std::printf("capturing from %s: fx %.1f fy %.1f cx %.1f cy %.1f%s\n", o.oni.empty() ? "the first OpenNI2 device" : o.oni.c_str(),
              camera.fx, camera.fy, camera.cx, camera.cy, source->has_colour() ? "" : " (no colour stream)");
  std::optional<pipeline::online_recognizer<>> recogniser;
  if (!o.model.empty()) {
    // Tracked as the model's training videos were (its tracking section, as kintraj_online),
    // else with the library default.
    pipeline::online_model model = pipeline::load_online_model(o.model);
    pipeline::online_params p = o.online;
    if (model.tracking) p.tracking = *model.tracking;
    const std::string from = cli::tracking_origin(o.model, model.tracking.has_value(), "the library default");
    std::fprintf(stderr, "kintraj_capture: tracking: %s: %s\n", from.c_str(), p.tracking.describe().c_str());
    recogniser.emplace(std::move(model), p);
  }
  bool show = o.show;
  if (show && !have_display()) {
    std::fprintf(stderr, "kintraj_capture: --show: no display (DISPLAY is not set); continuing without a window\n");
    show = false;
  }
  std::optional<io::sequence_writer> writer;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string label = "-";
  long long n = 0;
  while (!stop_requested && (o.frames < 0 || n < o.frames)) {
    std::optional<rgbd_frame> f = source->next();
    if (!f) break;
    ++n;
    if (!o.record.empty()) {
      if (!writer) writer.emplace(o.record, f->camera, 30.0);  // OpenNI2 streams at 30 fps (io/openni2.hpp)
      writer->append(*f);
    }
    cv::Mat bgr;
    if (show) bgr = kintraj::colour_to_mat_bgr(*f);
    if (recogniser) {
      if (const auto d = recogniser->push(std::move(*f))) {
        label = d->name(recogniser->class_names());
        std::printf("frame %6d  t %8.3f s  %-12s %8.4f  (%zu parts, %s)\n", d->frame, d->time_s, label.c_str(), d->score, d->parts,
                    pipeline::to_string(d->kind));
        std::fflush(stdout);
      }
    }
    if (show) {
      if (recogniser) {
        const auto tracks = recogniser->window_tracks();
        kintraj::opencv::draw_tracks(bgr, tracks, kintraj::opencv::depth_range(tracks));
      }
      cv::putText(bgr, label, {10, 30}, cv::FONT_HERSHEY_SIMPLEX, 1.0, {0, 255, 255}, 2);
      cv::imshow("kintraj_capture", bgr);
      if (const int key = cv::waitKey(1); key == 27 || key == 'q') break;
    }
  }
  if (writer) std::printf("recorded %zu frames to %s\n", writer->size(), o.record.c_str());
  std::printf("%lld frames\n", n);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = kintraj::cli;
  kintraj::io::remove_temporaries_on_signals();
  CLI::App app{"RGB-D capture from an OpenNI2 device (Kinect v1, Xtion) or an .oni file; optional online recognition.",
               "kintraj_capture"};
  cli::setup(app, "kintraj_capture --record recording/ --frames 300\n"
                  "kintraj_capture --model model.yml --show --every 10 --window-s 2");
  options o;
  app.add_option("--oni", o.oni, "Play an .oni recording instead of a device")->check(cli::existing_file());
  app.add_option("--record", o.record, "Write the frames as a sequence folder (rgb/, depth/, camera.yaml)");
  app.add_option("--model", o.model, "Online model (kintraj_gesture train): recognise gestures")->check(cli::existing_file("model file"));
  app.add_flag("--show", o.show, "Show the tracks and the label in a window (needs a display)");
  app.add_option("--frames", o.frames, "Stop after N frames (-1: until interrupted)")->check(cli::integer(-1, 1LL << 53));
  app.add_option("--timeout-ms", o.timeout_ms, "Wait at most this long for a frame, milliseconds")->check(cli::integer(1, 60000));
  app.add_option("--every", o.online.every_frames, "A decision after every N-th frame")->check(cli::integer(1, 1000000));
  app.add_option("--window-s", o.online.window_s, "Sliding window, seconds")->check(cli::positive());
  app.add_option("--min-parts", o.online.min_parts, "Fewer counting track parts in the window: no gesture")
      ->check(cli::integer(1, 1000000));
  app.add_option("--min-score", o.online.min_score, "Decisions scoring lower are 'no gesture'")
      ->check(cli::in_range(-HUGE_VAL, HUGE_VAL, "finite"));
  return cli::run(app, argc, argv, {{"--window", "--window-s"}}, [&] {
    try {
      o.online.validate();
    } catch (const invalid_argument& e) {
      throw cli::usage_error(e.what());
    }
    return run(o);
  });
}
