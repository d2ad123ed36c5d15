// The bad-input suite of the example programs (docs/reliability.md).
//
//   kintraj_bad_inputs WORK_DIR NAME=PATH...     runs every bad-input case of each program
//   kintraj_bad_inputs --atomic WORK_DIR PATH    kintraj_flow's atomic-output test
//
// Every bad input is generated here, in WORK_DIR (nothing big is committed).  Rule checked
// for each case: the program exits with a non-zero status (a signal is a failure), within
// 30 s (a timeout is a failure), and its stderr is ONE line (programs with several bad files
// may print one line per file and a summary; `max_lines`; the informational lines of a run,
// progress, warnings and the camera/units line, are not counted) that names the offending file or
// option and the problem (`expect`, a regular expression), with no sanitizer report, no
// "terminate called" and no stack trace.  Cases may also require that no output appeared.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/trajectory_io.hpp"
#include "kintraj/testing/synthetic_gestures.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------- running a program

struct run_result {
  bool timed_out = false;
  bool signalled = false;
  int status = 0;  // exit status, or the signal number when signalled
  std::string out, err;
  double seconds = 0;
  double handler_seconds = -1;  // when SIGINT's handler was first seen installed (-1: never)
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Starts `argv` with stdout/stderr to files; `kill_after` > 0 sends `signal` after that
/// many seconds, otherwise a SIGKILL after `timeout_s` counts as a hang.
/// True when process `pid` has a handler installed for `sig` (the SigCgt mask of
/// /proc/PID/status, Linux).
bool catches(pid_t pid, int sig) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (sig - 1)) & 1ULL;
    }
  return false;
}

run_result run(const std::vector<std::string>& args, const fs::path& work, double timeout_s = 30,
               double kill_after = 0, int signal = SIGKILL) {
  const fs::path out_file = work / ".stdout", err_file = work / ".stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  // SIGINT and SIGTERM at their default disposition in the child, even when this driver was
  // started with them ignored (a background job), so the signal runs test the programs' handlers.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  const int spawned = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (spawned != 0) {
    std::fprintf(stderr, "cannot start %s\n", argv[0]);
    std::exit(2);
  }
  posix_spawn_file_actions_destroy(&fa);
  run_result r;
  int st = 0;
  const double limit = kill_after > 0 ? kill_after : timeout_s;
  // A SIGINT / SIGTERM is sent `kill_after` seconds after the program has installed its
  // handler, not after its start: before the handler (the dynamic loader and static
  // initialisation, which take a good part of a short run on a loaded machine) it dies by the
  // default action with nothing written yet, which is not what the signal runs test; and
  // counting from the start let a run that went faster than the reference run (the load
  // dropped) finish before every signal.
  const bool from_handler = kill_after > 0 && signal != SIGKILL;
  for (;;) {
    const pid_t w = waitpid(pid, &st, WNOHANG);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (w == pid) break;
    if (r.handler_seconds < 0 && catches(pid, SIGINT)) r.handler_seconds = r.seconds;
    const bool ready = !from_handler || (r.handler_seconds >= 0 && catches(pid, signal));
    const double elapsed = from_handler ? (ready ? r.seconds - r.handler_seconds : 0) : r.seconds;
    if ((elapsed > limit && ready) || r.seconds > timeout_s) {
      kill(pid, kill_after > 0 && r.seconds <= timeout_s ? signal : SIGKILL);
      waitpid(pid, &st, 0);
      r.timed_out = kill_after <= 0 || r.seconds > timeout_s;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  r.signalled = WIFSIGNALED(st);
  r.status = r.signalled ? WTERMSIG(st) : WEXITSTATUS(st);
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

// ---------------------------------------------------------------- generated inputs

/// A textured 8-bit BGR image and a 16-bit depth image of a slanted plane (millimetres).
cv::Mat colour_image(int w, int h, int shift = 0) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double X = x + shift;
      const auto v = [&](double a, double b, double c) {
        return cv::saturate_cast<std::uint8_t>(128 + 60 * std::sin(a * X + b * y) + 40 * std::cos(c * X * 0.7 - y * 0.3));
      };
      m.at<cv::Vec3b>(y, x) = {v(0.31, 0.17, 0.23), v(0.19, 0.29, 0.41), v(0.27, 0.11, 0.37)};
    }
  return m;
}
cv::Mat depth_image(int w, int h, std::uint16_t base = 1500) {
  cv::Mat m(h, w, CV_16UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(base + 2 * x + y);
  return m;
}

void write_png(const fs::path& p, const cv::Mat& m) {
  if (!cv::imwrite(p.string(), m)) {
    std::fprintf(stderr, "cannot write %s\n", p.c_str());
    std::exit(2);
  }
}
void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

/// Every input file of the suite, made once in `dir`.
struct inputs {
  fs::path dir;
  explicit inputs(const fs::path& d) : dir(d) {
    fs::create_directories(dir);
    write_png(at("rgb1.png"), colour_image(48, 36));
    write_png(at("rgb2.png"), colour_image(48, 36, 1));
    write_png(at("depth1.png"), depth_image(48, 36));
    write_png(at("depth2.png"), depth_image(48, 36, 1490));
    write_png(at("rgb_1x1.png"), colour_image(1, 1));
    write_png(at("depth_1x1.png"), depth_image(1, 1));
    write_png(at("rgb_2x200.png"), colour_image(2, 200));
    write_png(at("depth_2x200.png"), depth_image(2, 200));
    write_png(at("rgb_200x2.png"), colour_image(200, 2));
    write_png(at("depth_200x2.png"), depth_image(200, 2));
    write_png(at("depth_small.png"), depth_image(40, 30));
    write_png(at("rgb_small.png"), colour_image(40, 30));
    write_png(at("depth_8bit.png"), cv::Mat(36, 48, CV_8UC1, cv::Scalar(100)));
    write_png(at("rgb_16bit.png"), cv::Mat(36, 48, CV_16UC3, cv::Scalar(1000, 2000, 3000)));
    write_png(at("depth_missing.png"), cv::Mat(36, 48, CV_16UC1, cv::Scalar(0)));
    write_png(at("depth_rgb.png"), colour_image(48, 36));
    write_text(at("empty.png"), "");
    write_text(at("text.png"), "this is not an image\n");
    const std::string good = slurp(at("depth1.png"));
    write_text(at("depth_truncated.png"), good.substr(0, good.size() / 2));
    write_text(at("rgb_truncated.png"), slurp(at("rgb1.png")).substr(0, 60));
    write_text(at("camera.yaml"), "%YAML:1.0\nfx: 40.\nfy: 40.\ncx: 23.5\ncy: 17.5\ndepth_scale: 1000.\n");
    write_text(at("camera_nan.yaml"), "%YAML:1.0\nfx: .nan\nfy: 40.\ncx: 23.5\ncy: 17.5\ndepth_scale: 1000.\n");
    write_text(at("camera_inf_scale.yaml"), "%YAML:1.0\nfx: 40.\nfy: 40.\ncx: 23.5\ncy: 17.5\ndepth_scale: .inf\n");
    write_text(at("camera_missing_key.yaml"), "%YAML:1.0\nfx: 40.\nfy: 40.\ncx: 23.5\n");
    write_text(at("camera_garbage.yaml"), "fx: [1, 2\n{{{{\n");
    write_text(at("not_a_folder"), "a file where a folder is expected\n");
  }
  std::string at(const std::string& name) const { return (dir / name).string(); }
};

// ---------------------------------------------------------------- cases

struct bad_case {
  std::string name;
  std::vector<std::string> args;  ///< after the program path
  std::string expect;             ///< regex the diagnostic line must match
  std::vector<std::string> must_not_exist;
  int max_lines = 1;
  std::function<void()> prepare;  ///< builds case-specific inputs (e.g. a dataset folder)
  /// Input the program must get through: exit 0 with a warning line matching `expect`
  /// (e.g. a frame without depth: no flow for that step, not the end of the run).
  bool tolerated = false;

  bad_case(std::string n, std::vector<std::string> a, std::string e, std::vector<std::string> absent = {}, int lines = 1,
           std::function<void()> p = {})
      : name(std::move(n)), args(std::move(a)), expect(std::move(e)), must_not_exist(std::move(absent)), max_lines(lines),
        prepare(std::move(p)) {}
};

/// `c` as a case the program must get through with a warning.
bad_case tolerated(bad_case c) {
  c.tolerated = true;
  return c;
}

std::vector<bad_case> kintraj_flow_cases(const inputs& in, const fs::path& out) {
  const std::string o = (out / "flow.pfm").string();
  auto pair = [&](const std::string& r1, const std::string& d1, const std::string& r2, const std::string& d2) {
    return std::vector<std::string>{"--rgb1", in.at(r1), "--depth1", in.at(d1), "--rgb2", in.at(r2), "--depth2",
                                    in.at(d2), "--camera", in.at("camera.yaml"), "--flow-preset", "realtime", "--out", o};
  };
  auto with = [](std::vector<std::string> a, std::initializer_list<std::string> more) {
    a.insert(a.end(), more);
    return a;
  };
  const auto good = pair("rgb1.png", "depth1.png", "rgb2.png", "depth2.png");
  std::vector<bad_case> c = {
      {"missing colour file", pair("nope.png", "depth1.png", "rgb2.png", "depth2.png"), "nope\\.png: file not found", {o}},
      {"missing depth file", pair("rgb1.png", "depth1.png", "rgb2.png", "nope_d.png"), "nope_d\\.png: file not found", {o}},
      {"empty depth file", pair("rgb1.png", "empty.png", "rgb2.png", "depth2.png"), "empty\\.png: file is empty", {o}},
      {"truncated depth PNG", pair("rgb1.png", "depth_truncated.png", "rgb2.png", "depth2.png"),
       "depth_truncated\\.png: truncated PNG", {o}},
      {"truncated colour PNG", pair("rgb_truncated.png", "depth1.png", "rgb2.png", "depth2.png"),
       "rgb_truncated\\.png: truncated PNG", {o}},
      {"text file as colour", pair("text.png", "depth1.png", "rgb2.png", "depth2.png"), "text\\.png: not an image kintraj reads", {o}},
      {"8-bit depth", pair("rgb1.png", "depth1.png", "rgb2.png", "depth_8bit.png"), "depth_8bit\\.png: depth must be 16-bit", {o}},
      {"colour image as depth", pair("rgb1.png", "depth_rgb.png", "rgb2.png", "depth2.png"),
       "depth_rgb\\.png: depth must be 16-bit", {o}},
      {"16-bit colour", pair("rgb_16bit.png", "depth1.png", "rgb2.png", "depth2.png"), "rgb_16bit\\.png: colour must be 8-bit", {o}},
      {"depth size differs from colour", pair("rgb1.png", "depth_small.png", "rgb2.png", "depth2.png"),
       "depth_small\\.png: depth is 40x30 but colour", {o}},
      {"frames differ in size", pair("rgb1.png", "depth1.png", "rgb_small.png", "depth_small.png"),
       "rgb_small\\.png: .*40x30.*48x36", {o}},
      {"all depth missing", pair("rgb1.png", "depth_missing.png", "rgb2.png", "depth2.png"),
       "depth_missing\\.png: no valid depth", {o}},
      {"1x1 images", pair("rgb_1x1.png", "depth_1x1.png", "rgb_1x1.png", "depth_1x1.png"), "rgb_1x1\\.png: .*too small", {o}},
      {"2x200 images", pair("rgb_2x200.png", "depth_2x200.png", "rgb_2x200.png", "depth_2x200.png"),
       "rgb_2x200\\.png: .*too small", {o}},
      {"200x2 images", pair("rgb_200x2.png", "depth_200x2.png", "rgb_200x2.png", "depth_200x2.png"),
       "rgb_200x2\\.png: .*too small", {o}},
      {"camera.yaml missing", with(pair("rgb1.png", "depth1.png", "rgb2.png", "depth2.png"), {"--camera", in.at("none.yaml")}),
       "none\\.yaml: camera file not found", {o}},
      {"camera.yaml with NaN fx", with(good, {"--camera", in.at("camera_nan.yaml")}), "camera_nan\\.yaml: .*focal", {o}},
      {"camera.yaml with Inf depth scale", with(good, {"--camera", in.at("camera_inf_scale.yaml")}),
       "camera_inf_scale\\.yaml: .*depth_scale", {o}},
      {"camera.yaml without cy", with(good, {"--camera", in.at("camera_missing_key.yaml")}),
       "camera_missing_key\\.yaml: missing key 'cy'", {o}},
      {"camera.yaml not parseable", with(good, {"--camera", in.at("camera_garbage.yaml")}), "camera_garbage\\.yaml: ", {o}},
      {"NaN intrinsics", {"--rgb1", in.at("rgb1.png"), "--depth1", in.at("depth1.png"), "--rgb2", in.at("rgb2.png"),
                          "--depth2", in.at("depth2.png"), "--intrinsics", "nan,40,23.5,17.5", "--out", o},
       "--intrinsics: .*focal", {o}},
      {"Inf depth scale", {"--rgb1", in.at("rgb1.png"), "--depth1", in.at("depth1.png"), "--rgb2", in.at("rgb2.png"),
                           "--depth2", in.at("depth2.png"), "--intrinsics", "40,40,23.5,17.5", "--depth-scale", "inf",
                           "--out", o},
       "--depth-scale: 'inf' is not a finite number", {o}},
      {"output folder missing", with(good, {"--out", (out / "no_such_dir" / "flow.pfm").string()}),
       "no_such_dir/flow\\.pfm: ", {(out / "no_such_dir").string()}},
      {"output folder is a file", with(good, {"--out", in.at("not_a_folder") + "/flow.pfm"}), "not_a_folder/flow\\.pfm: ", {}},
      {"optical-flow folder missing", with(good, {"--optical-flow", (out / "no_dir" / "f.flo").string()}),
       "no_dir/f\\.flo: ", {o}},
      {"picture folder missing", with(good, {"--visualize", (out / "no_dir" / "f.png").string()}), "no_dir/f\\.png: ", {o}},
  };
  return c;
}

std::string msrc12_row(long long t, const std::string& value) {
  std::string s = std::to_string(t);
  for (int i = 0; i < 80; ++i) s += " " + value;
  return s + "\n";
}

std::vector<bad_case> kintraj_msrc12_cases(const inputs& in, const fs::path& out) {
  const fs::path data = in.dir / "msrc12";
  const std::string o = (out / "msrc12_out").string();
  auto dataset = [data](const std::string& csv, const std::string& tags) {
    return [=] {
      fs::remove_all(data);
      fs::create_directories(data);
      write_text(data / "P1_1_5_p01.csv", csv);
      write_text(data / "P1_1_5_p01.tagstream", tags);
    };
  };
  std::string rows;
  for (int i = 0; i < 40; ++i) rows += msrc12_row(i * 33333, "0.5");
  const std::string tags = "XQPCTick;Tag\n997500;G5 Wind it up\n";
  const std::vector<std::string> args = {"--data", data.string(), "--out", o};
  const std::string csv_name = "P1_1_5_p01\\.csv", tag_name = "P1_1_5_p01\\.tagstream";
  std::vector<bad_case> c = {
      {"data folder missing", {"--data", (in.dir / "no_data").string(), "--out", o}, "no_data: data folder not found", {o}},
      {"empty csv", args, csv_name + ": empty recording", {o}, 2, dataset("", tags)},
      {"empty tagstream", args, tag_name + ": empty file", {o}, 2, dataset(rows, "")},
      {"truncated csv row", args, csv_name + ", line 41: expected 81 fields", {o}, 2,
       dataset(rows + msrc12_row(40 * 33333, "0.5").substr(0, 100), tags)},
      {"NaN in csv", args, csv_name + ", line 3: field .* is not a finite number", {o}, 2,
       dataset(msrc12_row(0, "0.5") + msrc12_row(1, "0.5") + msrc12_row(2, "nan"), tags)},
      {"Inf in csv", args, csv_name + ", line 1: field .* is not a finite number", {o}, 2, dataset(msrc12_row(0, "inf"), tags)},
      {"tagstream header wrong", args, tag_name + ", line 1: header must be", {o}, 2, dataset(rows, "Tick,Tag\n1;G5 x\n")},
      {"tag of another gesture", args, tag_name + ", line 2: tag G2 but the file name says gesture 5", {o}, 2,
       dataset(rows, "XQPCTick;Tag\n997500;G2 Duck\n")},
      {"one-frame recording", args, "msrc12: no sample to write", {o}, 2, dataset(msrc12_row(0, "0.5"), "XQPCTick;Tag\n0;G5 x\n")},
      {"no skeleton at all", args, "msrc12: no sample to write", {o}, 2,
       dataset(msrc12_row(0, "0") + msrc12_row(33333, "0"), "XQPCTick;Tag\n0;G5 x\n")},
      {"output is a file", {"--data", data.string(), "--out", in.at("not_a_folder")}, "not_a_folder: cannot create", {}, 2,
       dataset(rows, tags)},
  };
  return c;
}

/// A folder-layout sequence of `n` frames of w x h with its camera.yaml.
void make_sequence(const fs::path& dir, int n, int w, int h) {
  fs::remove_all(dir);
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    write_png(dir / "rgb" / name, colour_image(w, h, i));
    write_png(dir / "depth" / name, depth_image(w, h, static_cast<std::uint16_t>(1500 - 5 * i)));
  }
  write_text(dir / "camera.yaml", "%YAML:1.0\nfx: " + std::to_string(0.8 * w) + "\nfy: " + std::to_string(0.8 * w) +
                                      "\ncx: " + std::to_string((w - 1) / 2.0) + "\ncy: " + std::to_string((h - 1) / 2.0) +
                                      "\ndepth_scale: 1000.\n");
}

/// A 3-channel PFM of w x h holding `value` everywhere (NaN, Inf, ...).
void write_constant_pfm(const fs::path& p, int w, int h, float value) {
  std::ofstream out(p, std::ios::binary);
  out << "PF\n" << w << " " << h << "\n-1\n";
  const std::vector<float> px(static_cast<std::size_t>(w) * h * 3, value);
  out.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size() * 4));
}

std::vector<bad_case> kintraj_track_cases(const inputs& in, const fs::path& out) {
  const fs::path seq = in.dir / "track_seq", flows = in.dir / "track_flows";
  const std::string o = (out / "tracks.csv").string();
  auto track = [&](const fs::path& s, std::vector<std::string> more = {}) {
    std::vector<std::string> a{"--sequence", s.string(), "--out", o, "--flow-preset", "realtime"};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  auto sequence = [=](int n, int w, int h, std::function<void()> then = {}) {
    return [=] {
      make_sequence(seq, n, w, h);
      if (then) then();
    };
  };
  auto flows_of = [=](int n, int w, int h, float value) {
    return [=] {
      fs::remove_all(flows);
      fs::create_directories(flows);
      for (int i = 0; i < n; ++i) write_constant_pfm(flows / (std::to_string(i) + ".pfm"), w, h, value);
    };
  };
  auto both = [](std::function<void()> a, std::function<void()> b) {
    return [=] {
      a();
      b();
    };
  };
  const std::string d1 = (seq / "depth" / "000001.png").string();
  return {
      {"sequence folder missing", track(in.dir / "no_seq"), "no_seq: sequence folder not found", {o}},
      {"folder is no sequence", track(in.dir), "inputs: not an RGB-D sequence", {o}},
      {"one-frame sequence", track(seq), "track_seq: has 1 frame but tracking needs at least 2", {o}, 1, sequence(1, 48, 36)},
      {"truncated depth PNG", track(seq), "000001\\.png: truncated PNG", {o}, 1,
       sequence(3, 48, 36, [=] { write_text(d1, slurp(d1).substr(0, 50)); })},
      {"empty depth PNG", track(seq), "000001\\.png: file is empty", {o}, 1, sequence(3, 48, 36, [=] { write_text(d1, ""); })},
      {"8-bit depth", track(seq), "000001\\.png: depth must be 16-bit", {o}, 1,
       sequence(3, 48, 36, [=] { write_png(d1, cv::Mat(36, 48, CV_8UC1, cv::Scalar(9))); })},
      tolerated({"all depth missing in a frame", track(seq), "000001\\.png: no valid depth", {}, 1,
                 sequence(3, 48, 36, [=] { write_png(d1, cv::Mat(36, 48, CV_16UC1, cv::Scalar(0))); })}),
      {"frames differ in size", track(seq), "000001\\.png: image is 40x30 but .* is 48x36", {o}, 1,
       sequence(3, 48, 36, [=] {
         write_png(seq / "rgb" / "000001.png", colour_image(40, 30));
         write_png(d1, depth_image(40, 30));
       })},
      {"colour without depth", track(seq), "000003\\.png: colour image has no depth image", {o}, 1,
       sequence(3, 48, 36, [=] { write_png(seq / "rgb" / "000003.png", colour_image(48, 36)); })},
      {"1x1 frames", track(seq), "000000\\.png: .*too small", {o}, 1, sequence(3, 1, 1)},
      {"2x200 frames", track(seq), "000000\\.png: .*too small", {o}, 1, sequence(3, 2, 200)},
      {"camera.yaml with NaN fx", track(seq, {"--camera", in.at("camera_nan.yaml")}), "camera_nan\\.yaml: .*focal", {o}, 1,
       sequence(3, 48, 36)},
      {"flows with Inf", track(seq, {"--flows", flows.string()}), "0\\.pfm: .*infinite", {o}, 1,
       both(sequence(3, 48, 36), flows_of(2, 48, 36, INFINITY))},
      {"flows of another size", track(seq, {"--flows", flows.string()}), "0\\.pfm: flow is 40x30 but the frames are 48x36",
       {o}, 1, both(sequence(3, 48, 36), flows_of(2, 40, 30, 0.f))},
      {"too few flows", track(seq, {"--flows", flows.string()}), "track_flows: 3 frames need 2 \\.pfm flows, found 1", {o}, 1,
       both(sequence(3, 48, 36), flows_of(1, 48, 36, 0.f))},
      {"truncated flow", track(seq, {"--flows", flows.string()}), "1\\.pfm: truncated PFM", {o}, 1,
       both(sequence(3, 48, 36), [=] {
         fs::remove_all(flows);
         fs::create_directories(flows);
         write_constant_pfm(flows / "0.pfm", 48, 36, 0.f);
         write_text(flows / "1.pfm", "PF\n48 36\n-1\n0123");
       })},
      {"output folder missing", {"--sequence", seq.string(), "--out", (out / "no_dir" / "t.csv").string()},
       "no_dir/t\\.csv: ", {(out / "no_dir").string()}, 1, sequence(3, 48, 36)},
      {"stride not a number", track(seq, {"--track-stride", "nan"}), "--track-stride", {o}, 1, sequence(3, 48, 36)},
  };
}

std::vector<bad_case> kintraj_gesture_cases(const inputs& in, const fs::path& out) {
  const fs::path data = in.dir / "gestures";
  const std::string manifest = (data / "manifest.csv").string(), model = (out / "model.yml").string();
  // 2 subjects x 2 gestures x 2 videos of synthetic hand tracks (kintraj/testing).
  auto dataset = [=](std::function<void()> then = {}) {
    return [=] {
      fs::remove_all(data);
      fs::create_directories(data);
      kintraj::io::manifest m;
      m.kind = kintraj::io::manifest_kind::tracks;
      const auto names = kintraj::testing::synthetic_gesture_names();
      for (int p = 0; p < 2; ++p)
        for (int g = 0; g < 2; ++g)
          for (int r = 0; r < 2; ++r) {
            const std::string f = "p" + std::to_string(p) + "_" + names[static_cast<std::size_t>(g)] + std::to_string(r) + ".csv";
            kintraj::io::write_trajectories(data / f, kintraj::testing::synthetic_gesture_video(g, 100u * p + 10u * g + r, 4));
            m.entries.push_back({f, "p" + std::to_string(p), names[static_cast<std::size_t>(g)]});
          }
      kintraj::io::write_manifest(data / "manifest.csv", m);
      if (then) then();
    };
  };
  const std::string first = (data / "p0_circle0.csv").string();
  const std::vector<std::string> eval = {"eval", "--dataset", manifest, "--codebook", "4", "--protocol", "loso"};
  // A bad video is left out with a warning and the run goes on (issue 18); with --strict on it
  // is an error: its line names the file, and the run ends with exit 1 and a count (2 lines).
  auto with = [](std::vector<std::string> a, std::initializer_list<std::string> more) {
    a.insert(a.end(), more);
    return a;
  };
  return {
      {"manifest missing", {"eval", "--dataset", (data / "none.csv").string()}, "none\\.csv: file not found", {}, 1, dataset()},
      {"manifest empty", eval, "manifest\\.csv: empty manifest", {}, 1, dataset([=] { write_text(manifest, ""); })},
      {"manifest with unknown columns", eval, "manifest\\.csv, line 1: header must be", {}, 1,
       dataset([=] { write_text(manifest, "tracks,subject,gesture,hand\np0_circle0.csv,p0,circle,left\n"); })},
      {"manifest naming a missing file", eval, "manifest\\.csv, line 2: tracks file .*gone\\.csv' not found", {}, 1,
       dataset([=] { write_text(manifest, "tracks,subject,gesture\ngone.csv,p0,circle\n"); })},
      {"manifest with one gesture", eval, "manifest\\.csv: needs at least two gestures", {}, 1,
       dataset([=] { write_text(manifest, "tracks,subject,gesture\np0_circle0.csv,p0,circle\np1_circle0.csv,p1,circle\n"); })},
      {"tracks file truncated", with(eval, {"--strict", "on"}), "p0_circle0\\.csv, line [0-9]+: expected 7 fields", {}, 2,
       dataset([=] {
         const std::string t = slurp(first);
         write_text(first, t.substr(0, t.size() / 2 + 3));
       })},
      {"tracks file empty", with(eval, {"--strict", "on"}), "p0_circle0\\.csv: empty file", {}, 2, dataset([=] { write_text(first, ""); })},
      {"tracks with NaN", with(eval, {"--strict", "on"}), "p0_circle0\\.csv, line 2: column 'x': 'nan' is not a finite number", {}, 2,
       dataset([=] { write_text(first, "track_id,frame,x,y,z,u,v\n0,0,nan,0,1,,\n"); })},
      {"tracks with Inf", with(eval, {"--strict", "on"}), "p0_circle0\\.csv, line 2: column 'z': 'inf' is not a finite number", {}, 2,
       dataset([=] { write_text(first, "track_id,frame,x,y,z,u,v\n0,0,0,0,inf,,\n"); })},
      {"codebook too large", with(eval, {"--codebook", "1e10"}), "--codebook", {}, 1, dataset()},
      {"seed negative", with(eval, {"--seed", "-1"}), "--seed", {}, 1, dataset()},
      {"window not finite", with(eval, {"--window-frames", "inf"}), "--window-frames", {}, 1, dataset()},
      {"window in exponent form", with(eval, {"--window-frames", "1e1"}), "--window-frames: L: '1e1' is not an integer", {}, 1, dataset()},
      {"fps NaN", with(eval, {"--fps", "nan"}), "--fps", {}, 1, dataset()},
      {"step Inf", with(eval, {"--step", "inf"}), "--step", {}, 1, dataset()},
      {"model missing", {"predict", "--model", (out / "none.yml").string(), "--tracks", first}, "none\\.yml: ", {}, 1, dataset()},
      {"model garbage", {"predict", "--model", in.at("camera_garbage.yaml"), "--tracks", first}, "camera_garbage\\.yaml: ", {},
       1, dataset()},
      {"model without classifier", {"predict", "--model", in.at("camera.yaml"), "--tracks", first}, "camera\\.yaml: ", {}, 1,
       dataset()},
      {"report folder is a file", with(eval, {"--report", in.at("not_a_folder")}), "not_a_folder", {}, 1, dataset()},
  };
}

std::vector<bad_case> kintraj_synth_cases(const inputs& in, const fs::path& out) {
  const std::string o = (out / "synth").string();
  auto synth = [&](std::initializer_list<std::string> more) {
    std::vector<std::string> a{"--out", o, "--subjects", "1", "--reps", "1", "--gestures", "ring", "--size", "32x24"};
    a.insert(a.end(), more);
    return a;
  };
  return {
      {"1x1 images", synth({"--size", "1x1"}), "--size|size must be", {o}},
      {"2x200 images", synth({"--size", "2x200"}), "--size|size must be", {o}},
      {"zero size", synth({"--size", "0x0"}), "--size|size must be", {o}},
      {"absurd size", synth({"--size", "400000x300000"}), "--size|size must be", {o}},
      {"overflowing size", synth({"--size", "2000000000x1500000000"}), "--size|size must be", {o}},
      {"negative size", synth({"--size", "-32x-24"}), "--size|size must be", {o}},
      {"fps NaN", synth({"--fps", "nan"}), "fps", {o}},
      {"fps Inf", synth({"--fps", "inf"}), "fps", {o}},
      {"fps zero", synth({"--fps", "0"}), "fps", {o}},
      {"difficulty NaN", synth({"--difficulty", "nan"}), "difficulty", {o}},
      {"no subjects", synth({"--subjects", "0"}), "subjects", {o}},
      {"unknown gesture", synth({"--gestures", "ring,wave"}), "--gestures: unknown gesture 'wave'", {o}},
      {"output is a file", {"--out", in.at("not_a_folder"), "--size", "32x24"}, "not_a_folder: exists and is not a folder", {}},
  };
}

bool looks_like_a_crash(const std::string& err) {
  static const std::regex bad("AddressSanitizer|LeakSanitizer|runtime error:|terminate called|Segmentation|Aborted|"
                              "core dumped|#[0-9]+ 0x[0-9a-f]+");
  return std::regex_search(err, bad);
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < s.size()) {
    std::size_t e = s.find('\n', start);
    if (e == std::string::npos) e = s.size();
    if (e > start) out.push_back(s.substr(start, e - start));
    start = e + 1;
  }
  return out;
}

int run_cases(const std::string& program, const std::string& path, const std::vector<bad_case>& cases,
              const fs::path& work) {
  int failures = 0;
  for (const auto& c : cases) {
    if (c.prepare) c.prepare();
    for (const auto& p : c.must_not_exist) fs::remove_all(p);
    std::vector<std::string> args{path};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const run_result r = run(args, work);
    std::vector<std::string> problems;
    if (c.tolerated) {
      if (r.timed_out || r.signalled || r.status != 0) problems.push_back("exit status " + std::to_string(r.status) + ", expected 0");
      bool warned = false;
      for (const auto& l : lines_of(r.err)) warned = warned || (l.find(": warning: ") != std::string::npos && std::regex_search(l, std::regex(c.expect)));
      if (!warned) problems.push_back("no warning on stderr matches '" + c.expect + "'");
      std::printf("%s %s: %s (tolerated: exit %d, %.2f s)\n", problems.empty() ? "ok  " : "FAIL", program.c_str(), c.name.c_str(),
                  r.status, r.seconds);
      for (const auto& p : problems) std::printf("     problem: %s\n     stderr: %s\n", p.c_str(), r.err.c_str());
      failures += !problems.empty();
      continue;
    }
    if (r.timed_out) problems.push_back("no exit within 30 s (hang)");
    else if (r.signalled) problems.push_back("killed by signal " + std::to_string(r.status) + " (" + strsignal(r.status) + ")");
    else if (r.status == 0) problems.push_back("exit status 0");
    // The rule counts the error's lines: what a program says while it works (the line naming
    // the camera, units and frame rate in use, warnings, progress lines in a log) is not an error.
    static const std::regex informational("^(.*: warning: .*|[^ ]+: .*: [0-9]+ frames of [0-9]+x[0-9]+; camera .*|"
                                          "([^:]+: )?[0-9]+(/[0-9]+)? [a-z]+, elapsed .*)$");
    std::vector<std::string> ls;
    for (const auto& l : lines_of(r.err))
      if (!std::regex_match(l, informational)) ls.push_back(l);
    if (ls.empty()) problems.push_back("nothing on stderr");
    if (static_cast<int>(ls.size()) > c.max_lines)
      problems.push_back(std::to_string(ls.size()) + " lines on stderr (at most " + std::to_string(c.max_lines) + ")");
    if (looks_like_a_crash(r.err)) problems.push_back("a crash report on stderr");
    const std::regex want(c.expect);
    bool named = false;
    for (const auto& l : ls) named = named || std::regex_search(l, want);
    if (!named) problems.push_back("no stderr line matches '" + c.expect + "'");
    for (const auto& p : c.must_not_exist)
      if (fs::exists(p)) problems.push_back("left " + p + " behind");
    std::printf("%s %s: %s (exit %s%d, %.2f s)\n", problems.empty() ? "ok  " : "FAIL", program.c_str(), c.name.c_str(),
                r.signalled ? "signal " : "", r.status, r.seconds);
    if (!ls.empty()) std::printf("     stderr: %s\n", ls.front().c_str());
    for (const auto& p : problems) std::printf("     problem: %s\n", p.c_str());
    if (!problems.empty()) {
      ++failures;
      for (std::size_t i = 1; i < ls.size() && i < 20; ++i) std::printf("     stderr: %s\n", ls[i].c_str());
    }
  }
  return failures;
}

// ---------------------------------------------------------------- atomic output

/// True when `p` is absent or a complete file of its type.
bool absent_or_complete(const fs::path& p, std::string& why) {
  if (!fs::exists(p)) return true;
  try {
    if (p.extension() == ".pfm") kintraj::io::read_pfm(p);
    else if (p.extension() == ".flo") kintraj::io::read_flo(p);
    else if (cv::imread(p.string(), cv::IMREAD_UNCHANGED).empty()) throw kintraj::file_error(p, "cannot decode");
  } catch (const kintraj::error& e) {
    why = e.what();
    return false;
  }
  return true;
}

int atomic_test(const fs::path& work, const std::string& prog) {
  const inputs in(work / "atomic-inputs");
  const int w = 480, h = 360;
  write_png(in.at("big_rgb1.png"), colour_image(w, h));
  write_png(in.at("big_rgb2.png"), colour_image(w, h, 2));
  write_png(in.at("big_depth1.png"), depth_image(w, h));
  write_png(in.at("big_depth2.png"), depth_image(w, h, 1495));
  write_text(in.at("big_camera.yaml"), "%YAML:1.0\nfx: 400.\nfy: 400.\ncx: 239.5\ncy: 179.5\ndepth_scale: 1000.\n");
  const fs::path out = work / "atomic-out";
  fs::create_directories(out);
  const std::vector<fs::path> outputs = {out / "flow.pfm", out / "flow.flo", out / "flow.png"};
  const std::vector<std::string> args = {prog, "--rgb1", in.at("big_rgb1.png"), "--depth1", in.at("big_depth1.png"),
                                         "--rgb2", in.at("big_rgb2.png"), "--depth2", in.at("big_depth2.png"),
                                         "--camera", in.at("big_camera.yaml"), "--flow-preset", "realtime",
                                         "--out", outputs[0].string(), "--optical-flow", outputs[1].string(),
                                         "--visualize", outputs[2].string()};
  int failures = 0;
  // A full run first: the outputs must exist and parse; its time spaces the kills.
  for (const auto& p : outputs) fs::remove(p);
  const run_result full = run(args, work, 300);
  if (full.signalled || full.timed_out || full.status != 0) {
    std::printf("FAIL full run: exit %d\n%s\n", full.status, full.err.c_str());
    return 1;
  }
  for (const auto& p : outputs) {
    std::string why;
    if (!fs::exists(p) || !absent_or_complete(p, why)) {
      std::printf("FAIL full run: %s missing or broken %s\n", p.c_str(), why.c_str());
      ++failures;
    }
  }
  std::printf("full run: %.2f s (handlers installed at %.2f s)\n", full.seconds, full.handler_seconds);
  // SIGKILL at 24 moments over the run, denser near its end where the files are written;
  // the previous run's complete outputs are removed first so a kill mid-write would show.
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> U(0, 1);
  int killed = 0, completed = 0;
  for (int k = 0; k < 24; ++k) {
    for (const auto& p : outputs) fs::remove(p);
    const double f = k < 8 ? U(rng) : 0.85 + 0.2 * U(rng);
    const run_result r = run(args, work, 300, std::max(0.01, f * full.seconds));
    (r.signalled ? killed : completed) += 1;
    for (const auto& p : outputs) {
      std::string why;
      if (!absent_or_complete(p, why)) {
        std::printf("FAIL kill at %.3f s: %s is under its final name but broken: %s\n", r.seconds, p.c_str(), why.c_str());
        ++failures;
      }
    }
    if (!r.signalled && r.status == 0)
      for (const auto& p : outputs)
        if (!fs::exists(p)) {
          std::printf("FAIL run that completed left no %s\n", p.c_str());
          ++failures;
        }
  }
  // Temporaries of SIGKILLed runs stay (nothing can remove them), under names no reader takes
  // for a result (io::is_temporary_name); count them for the record, then clean up.
  int temporaries = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name.front() != '.') continue;
    ++temporaries;
    if (!kintraj::io::is_temporary_name(name)) {
      std::printf("FAIL leftover %s is not named as a kintraj temporary\n", name.c_str());
      ++failures;
    }
    fs::remove_all(e.path());
  }
  // SIGINT and SIGTERM: the run exits 130 / 143 (or 0 if it had finished) and leaves no temporary.
  int interrupted = 0;
  for (int k = 0; k < 8; ++k) {
    const int sig = k % 2 ? SIGTERM : SIGINT;
    for (const auto& p : outputs) fs::remove(p);
    // Moments over the part of the run after the handler is installed (as long as the full
    // run's), counted from this run's handler: half in the first 70 %, half near the end
    // (where the outputs are written and renamed).
    const double f = k < 4 ? 0.7 * U(rng) : 0.85 + 0.2 * U(rng);
    const double from = std::max(0.0, full.handler_seconds);
    const run_result r = run(args, work, 300, std::max(0.01, f * (full.seconds - from)), sig);
    if (r.signalled || (r.status != 0 && r.status != 128 + sig)) {
      std::printf("FAIL %s at %.3f s: %s %d, expected exit %d or 0\n", strsignal(sig), r.seconds,
                  r.signalled ? "killed by signal" : "exit", r.status, 128 + sig);
      ++failures;
    }
    interrupted += r.status == 128 + sig;
    for (const auto& e : fs::directory_iterator(out))
      if (kintraj::io::is_temporary_name(e.path().filename().string())) {
        std::printf("FAIL %s at %.3f s left the temporary %s\n", strsignal(sig), r.seconds, e.path().c_str());
        ++failures;
        fs::remove_all(e.path());
      }
    for (const auto& p : outputs) {
      std::string why;
      if (!absent_or_complete(p, why)) {
        std::printf("FAIL %s at %.3f s: %s is broken: %s\n", strsignal(sig), r.seconds, p.c_str(), why.c_str());
        ++failures;
      }
    }
  }
  if (interrupted == 0) {
    std::printf("FAIL no SIGINT/SIGTERM run exited 130/143: the handler never ran\n");
    ++failures;
  }
  std::printf("%s atomic output: %d runs killed, %d completed, %d leftover temporaries after SIGKILL, "
              "%d of 8 runs stopped by SIGINT/SIGTERM (exit 130/143, no temporary left), %d failures\n",
              failures ? "FAIL" : "ok  ", killed, completed, temporaries, interrupted, failures);
  return failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--atomic") return atomic_test(argv[2], argv[3]) == 0 ? 0 : 1;
  if (argc < 3) {
    std::fprintf(stderr, "usage: kintraj_bad_inputs WORK_DIR NAME=PATH... | --atomic WORK_DIR KINTRAJ_FLOW\n");
    return 2;
  }
  const fs::path work = argv[1];
  fs::remove_all(work);
  fs::create_directories(work / "out");
  const inputs in(work / "inputs");
  int failures = 0, cases = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected NAME=PATH, got '%s'\n", a.c_str());
      return 2;
    }
    const std::string name = a.substr(0, eq), path = a.substr(eq + 1);
    std::vector<bad_case> list;
    if (name == "kintraj_flow") list = kintraj_flow_cases(in, work / "out");
    else if (name == "kintraj_msrc12") list = kintraj_msrc12_cases(in, work / "out");
    else if (name == "kintraj_track") list = kintraj_track_cases(in, work / "out");
    else if (name == "kintraj_gesture") list = kintraj_gesture_cases(in, work / "out");
    else if (name == "kintraj_synth") list = kintraj_synth_cases(in, work / "out");
    else {
      std::fprintf(stderr, "no bad-input cases for '%s'\n", name.c_str());
      return 2;
    }
    cases += static_cast<int>(list.size());
    failures += run_cases(name, path, list, work);
  }
  std::printf("%d of %d bad-input cases failed the rule\n", failures, cases);
  return failures == 0 ? 0 : 1;
}
