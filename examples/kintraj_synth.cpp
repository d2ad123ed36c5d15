// kintraj_synth: renders the synthetic RGB-D gesture dataset (docs/synth.md) in the
// manifest layout of docs/formats.md.
//   kintraj_synth --out DIR [--subjects 5] [--reps 5] [--gestures ring,triangle,flexion,rotation,push]
//                 [--size 320x240] [--fps 30] [--seed N] [--difficulty 1] [--ground-truth]
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include <kintraj/detail/progress.hpp>
#include <kintraj/kintraj.hpp>

namespace {

namespace fs = std::filesystem;
using kintraj::invalid_argument;

constexpr const char* usage =
    "usage: kintraj_synth --out DIR [--subjects 5] [--reps 5] [--gestures ring,triangle,flexion,rotation,push] "
    "[--size 320x240] [--fps 30] [--seed N] [--difficulty 1] [--ground-truth]";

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

options parse(int argc, char** argv) {
  options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") throw invalid_argument(usage);
    if (a == "--ground-truth") {
      o.ground_truth = true;
      continue;
    }
    if (i + 1 >= argc) throw invalid_argument(std::string(a) + ": missing value (" + usage + ")");
    const std::string_view v = argv[++i];
    if (a == "--out") o.out = std::string(v);
    else if (a == "--subjects") o.data.subjects = parse_number<int>(a, v);
    else if (a == "--reps") o.data.repetitions = parse_number<int>(a, v);
    else if (a == "--seed") o.data.seed = parse_number<std::uint64_t>(a, v);
    else if (a == "--difficulty") o.data.difficulty = parse_number<double>(a, v);
    else if (a == "--fps") o.data.fps = parse_number<double>(a, v);
    else if (a == "--size") {
      const auto x = v.find('x');
      if (x == std::string_view::npos) throw invalid_argument("--size: expected WxH, got '" + std::string(v) + "'");
      o.data.width = parse_number<int>(a, v.substr(0, x));
      o.data.height = parse_number<int>(a, v.substr(x + 1));
    } else if (a == "--gestures") {
      o.data.gestures.clear();
      std::size_t start = 0;
      while (start <= v.size()) {
        const std::size_t comma = std::min(v.find(',', start), v.size());
        const std::string_view name = v.substr(start, comma - start);
        const auto g = kintraj::synth::parse_gesture(name);
        if (!g)
          throw invalid_argument("--gestures: unknown gesture '" + std::string(name) +
                                 "' (known: ring, triangle, flexion, rotation, push)");
        o.data.gestures.push_back(*g);
        start = comma + 1;
      }
    } else
      throw invalid_argument("unknown argument '" + std::string(a) + "' (" + usage + ")");
  }
  if (o.out.empty()) throw invalid_argument(std::string("--out DIR is required (") + usage + ")");
  o.data.validate();
  return o;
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

}  // namespace

int main(int argc, char** argv) {
  kintraj::io::remove_temporaries_on_signals();
  try {
    const options o = parse(argc, argv);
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kintraj_synth: %s\n", e.what());
    return 1;
  }
}
