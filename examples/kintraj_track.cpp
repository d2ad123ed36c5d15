// kintraj_track: dense 3D+t trajectories of an RGB-D sequence, followed through its scene flow.
//
//   kintraj_track --sequence DIR [--camera camera.yaml] --out tracks.csv [--track-stride 5]
//                 [--track-length 15] [--flow-preset fast|realtime|balanced|accurate] [--flows DIR]
//                 [--min-spread M] [--static-test noise|spread] [--static-camera on|off]
//                 [--visualize tracks.png] [--video tracks.avi]      (--help lists every option)
//
// DIR is a sequence folder (rgb/ + depth/ folders, or the TUM layout; docs/formats.md).  Without
// camera.yaml: --sensor NAME gives the camera and --sensor-fps F the frame rate (a camera.yaml's
// fps wins; --fps F overrides every source).
// The tracking is kintraj::pipeline::track_video with the library's one tracker default
// (pipeline/video_tracker.hpp), the same as kintraj_gesture's on sequences and kintraj_online's,
// so these tracks given to `kintraj_gesture predict --tracks` give what `--sequence` gives.
// The video (--video) plays at the sequence's frame rate.
// --flows DIR reads precomputed scene flows instead of solving them: the i-th .pfm file in
// natural order is the flow from frame i to frame i+1.  --track-length 0 keeps tracks as long as
// they last.  The CSV has the header track_id,frame,x,y,z,u,v (docs/formats.md).
// A progress bar goes to stderr when it is a terminal; errors are one line on stderr and a
// non-zero exit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>

#include "cli.hpp"
#include "sequence_options.hpp"
#include "tracking_options.hpp"

namespace {
namespace fs = std::filesystem;
using namespace kintraj;

struct arguments {
  fs::path sequence, out, flows, visualize, video;
  pipeline::video_tracking_params tracking{};  ///< the library's one tracker default
  kintraj::cli::tracking_texts tracking_texts;
  kintraj::cli::sequence_texts seq;  ///< --camera, --sensor, --sensor-fps, --fps
};

/// The .pfm files of a folder in natural order.
std::vector<fs::path> list_flows(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw file_error(dir, "flow folder not found");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".pfm") out.push_back(e.path());
  std::sort(out.begin(), out.end(),
            [](const fs::path& x, const fs::path& y) { return io::detail::natural_less(x.filename().string(), y.filename().string()); });
  return out;
}

/// The 5th and 95th percentiles of a frame's measured depth (the colour range of the video).
std::pair<double, double> frame_depth_range(const rgbd_frame& f) {
  std::vector<float> z;
  for (int y = 0; y < f.height(); y += 2)
    for (int x = 0; x < f.width(); x += 2)
      if (std::isfinite(f.depth_m(x, y))) z.push_back(f.depth_m(x, y));
  if (z.size() < 2) return {0.5, 4.0};
  std::sort(z.begin(), z.end());
  const double lo = z[z.size() / 20], hi = z[z.size() * 19 / 20];
  return hi - lo > 0.05 ? std::pair{lo, hi} : std::pair{lo - 0.05, hi + 0.05};
}

int run(const arguments& a) {
  io::rgbd_sequence sequence(a.sequence, a.seq.options());
  const std::size_t n = sequence.size();
  sequence.require_frames(2, "tracking");
  io::check_output_path(a.out, io::standard_output::allowed);
  for (const fs::path& p : {a.visualize, a.video})
    if (!p.empty()) io::check_output_path(p);
  std::vector<fs::path> inputs = {a.seq.camera};
  for (std::size_t i = 0; i < n; ++i) {
    inputs.push_back(sequence.files(i).colour);
    inputs.push_back(sequence.files(i).depth);
  }

  std::vector<fs::path> flow_files;
  if (!a.flows.empty()) {
    flow_files = list_flows(a.flows);
    inputs.insert(inputs.end(), flow_files.begin(), flow_files.end());
    if (flow_files.size() + 1 < n)
      throw file_error(a.flows, std::to_string(n) + " frames need " + std::to_string(n - 1) + " .pfm flows, found " +
                                    std::to_string(flow_files.size()));
  }
  io::refuse_output_equal_to_inputs({a.out, a.visualize, a.video}, inputs);
  // Every check passed: say what the work runs with (camera, depth units, frame rate).
  std::fprintf(stderr, "kintraj_track: %s: %s\n", a.sequence.string().c_str(), sequence.setup().c_str());

  const pipeline::video_tracking_params& tp = a.tracking;
  // Tracks shorter than the accepted length are dropped, so a short sequence gives none:
  // say so instead of reporting "0 trajectories" as if the scene were still.
  if (const int steps = tp.pruning.min_steps(); n < static_cast<std::size_t>(steps) + 1)
    std::fprintf(stderr, "kintraj_track: warning: %s has %zu frames, but accepted tracks are %d steps long (the track length) "
                 "and need %d frames: no track can be accepted\n", a.sequence.string().c_str(), n, steps, steps + 1);

  std::vector<trajectory> tracks;
  track::tracker_statistics st;
  cv::VideoWriter video;
  std::pair<double, double> video_range{1, 2};
  opencv::track_drawing_options drawing;
  cv::Mat last_colour;
  int frame_w = 0, frame_h = 0;  // frame 0's size as read, seen before the first flow is read
  // The flow from frame i - 1 to frame i, read from the i-th .pfm file.
  const pipeline::flow_reader read_flow = [&](std::size_t i) {
    const scene_flow_field flow = io::read_pfm(flow_files[i - 1]);
    for (const image<float>* c : {&flow.vx, &flow.vy, &flow.vz})
      for (int y = 0; y < c->height(); ++y)
        for (int x = 0; x < c->width(); ++x)
          if (std::isinf((*c)(x, y)))
            throw file_error(flow_files[i - 1], "holds an infinite value at pixel (" + std::to_string(x) + ", " +
                                                    std::to_string(y) + "); NaN marks a missing estimate");
    if (flow.width() != frame_w || flow.height() != frame_h)
      throw file_error(flow_files[i - 1], "flow is " + std::to_string(flow.width()) + "x" + std::to_string(flow.height()) +
                                              " but the frames are " + std::to_string(frame_w) + "x" + std::to_string(frame_h));
    return flow;
  };
  auto process = [&](const fs::path& video_tmp) {
    detail::progress_bar progress = detail::progress_bar::on_stderr(n);
    // Per frame: checks, the video and the figure's frame (the tracking is pipeline::track_video's).
    const pipeline::video_observer observe = [&](const pipeline::video_step& s) {
      const rgbd_frame& frame = s.frame;
      if (s.index == 0 && (frame.width() < flow::min_frame_side || frame.height() < flow::min_frame_side)) {
        const std::string shrunk = frame.width() == s.input_size.width
                                       ? std::string()
                                       : " (" + std::to_string(frame.width()) + "x" + std::to_string(frame.height()) + " at --max-width)";
        throw file_error(sequence.files(0).colour, "is " + std::to_string(s.input_size.width) + "x" + std::to_string(s.input_size.height) +
                                                       shrunk + ", too small: tracking needs at least " +
                                                       std::to_string(flow::min_frame_side) + " pixels each way");
      }
      if (s.index == 0) {
        frame_w = s.input_size.width;
        frame_h = s.input_size.height;
      }
      if (frame.valid_depth_count() == 0)
        std::fprintf(stderr, "kintraj_track: warning: %s: no valid depth (every pixel is 0): no flow from this frame, tracks stop here\n",
                     sequence.files(s.index).depth.string().c_str());
      if (!video_tmp.empty()) {
        cv::Mat img = colour_to_mat_bgr(frame);
        if (s.index == 0) {
          video_range = frame_depth_range(frame);
          video.open(video_tmp.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), sequence.fps(), img.size());
          if (!video.isOpened()) throw file_error(a.video, "cannot open the video for writing (MJPG)");
        }
        opencv::draw_tracks(img, s.live, video_range, drawing);
        video.write(img);
      }
      if (s.index + 1 == n) last_colour = colour_to_mat_bgr(frame);
      st = s.statistics;
      progress.update(s.index + 1);
    };
    tracks = flow_files.empty() ? pipeline::track_video(sequence, tp, observe) : pipeline::track_video(sequence, read_flow, tp, observe);
    progress.finish();
    if (video.isOpened()) video.release();

    if (!a.visualize.empty()) {
      // The tracks present in the last L frames (all of them for unbounded tracks), over the last frame.
      const int last = static_cast<int>(n) - 1;
      const int window = tp.pruning.length > 0 ? tp.pruning.length : last;
      std::vector<trajectory> recent;
      for (const auto& t : tracks)
        if (t.end_frame() - 1 >= last - window) recent.push_back(t);
      // Drawn over the last frame as tracked (shrunk with --max-width): the pixels mapped to it.
      for (auto& t : recent) pipeline::map_pixels(t, {frame_w, frame_h}, {last_colour.cols, last_colour.rows});
      const cv::Mat figure = opencv::track_figure(last_colour, recent, drawing);
      io::write_image_file(a.visualize, figure);
    }
    io::write_trajectories(a.out, tracks);
  };
  if (a.video.empty()) process({});
  else io::write_atomically(a.video, process);

  // With "--out -" standard output carries the CSV: the summary goes to stderr.
  std::fprintf(io::is_standard_output(a.out) ? stderr : stdout, "%zu frames, %zu tracks started, %zu trajectories written to %s\n",
               n, st.seeded, tracks.size(), a.out.c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  namespace cli = kintraj::cli;
  kintraj::io::remove_temporaries_on_signals();
  CLI::App app{"Dense 3D+t trajectories of an RGB-D sequence, followed through its scene flow.", "kintraj_track"};
  cli::setup(app, "kintraj_track --sequence recording/ --out tracks.csv --track-stride 5 --track-length 15 --visualize tracks.png");
  arguments a;
  std::string sequence, out, flows, visualize, video;
  app.add_option("--sequence", sequence, "RGB-D sequence folder: rgb/ + depth/, or the TUM layout (docs/formats.md)")
      ->required()
      ->check(cli::existing_folder("sequence folder"));
  cli::add_sequence_options(app, a.seq);
  app.add_option("--out", out, "Trajectories as CSV, track_id,frame,x,y,z,u,v ('-': standard output)")->required();
  cli::add_tracking_options(app, a.tracking, a.tracking_texts);
  app.add_option("--flows", flows, "Read precomputed scene flows (.pfm, natural order) instead of solving them")
      ->check(cli::existing_folder("flow folder"));
  app.add_option("--visualize", visualize, "A picture of the last frame's tracks (PNG)");
  app.add_option("--video", video, "A video of the tracks (MJPG .avi)");
  return cli::run(app, argc, argv, {{"--preset", "--flow-preset"}, {"--stride", "--track-stride"}, {"--length", "--track-length"}},
                  [&] {
                    a.sequence = sequence;
                    a.out = out;
                    a.flows = flows;
                    a.visualize = visualize;
                    a.video = video;
                    cli::apply_tracking_options(a.tracking_texts, a.tracking);
                    return run(a);
                  });
}
