// kintraj_synth: renders the synthetic RGB-D gesture dataset (docs/synth.md) in the
// manifest layout of docs/formats.md.
//   kintraj_synth --out DIR [--subjects 5] [--reps 5] [--gestures ring,triangle,flexion,rotation,push]
//                 [--size 320x240] [--fps 30] [--seed N] [--difficulty 1] [--ground-truth]
// (--help lists every option with its default.)
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <unistd.h>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>

#include "cli.hpp"

namespace {

namespace fs = std::filesystem;
using kintraj::invalid_argument;

template <class T>
T parse_number(std::string_view flag, std::string_view text) {
  T v{};
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size() || text.empty())
    throw invalid_argument(std::string(flag) + ": '" + std::string(text) + "' is not a valid number");
  return v;
}

struct options {
  fs::path out;
  kintraj::synth::dataset_options data;
  bool ground_truth = false;
};

/// --gestures a,b: the library's gesture names.
std::vector<kintraj::synth::gesture> parse_gestures(std::string_view v) {
  std::vector<kintraj::synth::gesture> out;
  std::size_t start = 0;
  while (start <= v.size()) {
    const std::size_t comma = std::min(v.find(',', start), v.size());
    const std::string_view name = v.substr(start, comma - start);
    const auto g = kintraj::synth::parse_gesture(name);
    if (!g) throw invalid_argument("unknown gesture '" + std::string(name) + "' (known: ring, triangle, flexion, rotation, push)");
    out.push_back(*g);
    start = comma + 1;
  }
  return out;
}

/// --size WxH, pixels.
std::pair<int, int> parse_size(std::string_view v) {
  const auto x = v.find('x');
  if (x == std::string_view::npos) throw invalid_argument("expected WxH, got '" + std::string(v) + "'");
  return {parse_number<int>("W", v.substr(0, x)), parse_number<int>("H", v.substr(x + 1))};
}

std::string frame_name(int i, const char* ext) {
  char b[32];
  std::snprintf(b, sizeof b, "%06d.%s", i, ext);
  return b;
}

void make_dir(const fs::path& d) {
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec || !fs::is_directory(d)) throw kintraj::file_error(d, "cannot create folder" + (ec ? ": " + ec.message() : ""));
}

void write_sequence(const fs::path& dir, const kintraj::synth::video& v, bool ground_truth) {
  make_dir(dir / "rgb");
  make_dir(dir / "depth");
  if (ground_truth) make_dir(dir / "flow");
  kintraj::synth::render_buffers clean;
  for (int i = 0; i < v.size(); ++i) {
    const kintraj::rgbd_frame f = v.frame(i, clean);
    const fs::path rgb = dir / "rgb" / frame_name(i, "png"), depth = dir / "depth" / frame_name(i, "png");
    kintraj::io::write_rgbd_frame(rgb, depth, f);
    if (ground_truth && i + 1 < v.size()) kintraj::io::write_pfm(dir / "flow" / frame_name(i, "pfm"), v.scene_flow(i, clean, f));
  }
  if (ground_truth) kintraj::io::write_trajectories(dir / "hands.csv", v.hand_paths());
}

int run(const options& o) {
  if (fs::exists(o.out) && !fs::is_directory(o.out)) throw kintraj::file_error(o.out, "exists and is not a folder");
  make_dir(o.out);
  const std::vector<kintraj::synth::sequence_spec> specs = kintraj::synth::make_dataset(o.data);
  kintraj::io::write_camera(o.out / "camera.yaml", specs.front().camera(), specs.front().fps);

  auto bar = kintraj::detail::progress_bar::on_stderr(specs.size(), "videos", "kintraj_synth");
  std::atomic<int> done{0};
  std::atomic<bool> failed{false};
  std::string failure;
  const int n = static_cast<int>(specs.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int s = 0; s < n; ++s) {
    if (failed) continue;
    try {
      write_sequence(o.out / specs[static_cast<std::size_t>(s)].name, kintraj::synth::video(specs[static_cast<std::size_t>(s)]),
                     o.ground_truth);
    } catch (const std::exception& e) {
#pragma omp critical(kintraj_synth_failure)
      if (!failed.exchange(true)) failure = e.what();
    }
    const int k = ++done;
#pragma omp critical(kintraj_synth_progress)
    bar.update(static_cast<std::size_t>(k));
  }
  bar.finish();
  if (failed) throw kintraj::error(failure);

  kintraj::io::manifest m;
  m.root = o.out;
  for (const auto& q : specs) m.entries.push_back({q.name, q.subject, std::string(kintraj::synth::to_string(q.motion.kind))});
  kintraj::io::write_manifest(o.out / "manifest.csv", m);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = kintraj::cli;
  kintraj::io::remove_temporaries_on_signals();
  CLI::App app{"Renders the synthetic RGB-D gesture dataset (docs/synth.md) as a sequence manifest (docs/formats.md).",
               "kintraj_synth"};
  cli::setup(app, "kintraj_synth --out synthetic/ --subjects 4 --reps 3 --gestures ring,push --size 160x120");
  options o;
  std::string out, size, gestures;
  app.add_option("--out", out, "Dataset folder to write (created)")->required();
  app.add_option("--subjects", o.data.subjects, "Subjects (1..99)")->check(cli::integer(-1000000, 1000000));
  app.add_option("--reps", o.data.repetitions, "Repetitions of each gesture per subject (1..999)")->check(cli::integer(-1000000, 1000000));
  app.add_option("--gestures", gestures, "Gestures, comma-separated")
      ->default_str("ring,triangle,flexion,rotation,push")
      ->check(cli::parsed_by(parse_gestures, "ring,triangle,flexion,rotation,push"));
  app.add_option("--size", size, "Frame size WxH, pixels (4:3)")
      ->default_str(std::to_string(o.data.width) + "x" + std::to_string(o.data.height))
      ->check(cli::parsed_by(parse_size, "WxH"));
  app.add_option("--fps", o.data.fps, "Frame rate, frames per second")->check(cli::positive());
  app.add_option("--seed", o.data.seed, "Seed of the whole dataset")->check(cli::integer(0, 1LL << 53));
  app.add_option("--difficulty", o.data.difficulty, "Person-to-person variation and sensor noise (0..4)")
      ->check(cli::in_range(-HUGE_VAL, HUGE_VAL, "finite"));
  app.add_flag("--ground-truth", o.ground_truth, "Also write the exact scene flow (flow/*.pfm) and hand paths (hands.csv)");
  return cli::run(app, argc, argv, {}, [&] {
    o.out = out;
    if (!gestures.empty()) o.data.gestures = parse_gestures(gestures);
    if (!size.empty()) std::tie(o.data.width, o.data.height) = parse_size(size);
    try {
      o.data.validate();
    } catch (const invalid_argument& e) {
      throw cli::usage_error(e.what());
    }
    return run(o);
  });
}
