// kintraj_msrc12: converts MSRC-12 skeleton recordings into labelled trajectory samples.
//   kintraj_msrc12 --data DIR --out DIR [--window BEFORE,AFTER] [--joints all|upper]
//                  [--min-frames N] [--skip-bad] [--quiet]
// Reads every <stem>.csv + <stem>.tagstream pair in --data, cuts one sample per
// annotated instance (BEFORE frames before its action point to AFTER frames after;
// default 30,30, about 1 s each side at 30 Hz), writes one trajectory CSV per sample
// (one track per joint, track_id = joint index) and manifest.csv into --out.
// Bad files are reported one per line on stderr; then nothing is written and the exit
// status is 1, unless --skip-bad converts the good files anyway (exit status 2).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <kintraj/kintraj.hpp>

namespace {
constexpr const char* usage =
    "usage: kintraj_msrc12 --data DIR --out DIR [--window BEFORE,AFTER] [--joints all|upper] [--min-frames N] "
    "[--skip-bad] [--quiet]";

int to_int(const std::string& s, const char* what) {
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
}
}  // namespace

int main(int argc, char** argv) {
  kintraj::io::remove_temporaries_on_signals();
  namespace msrc12 = kintraj::io::msrc12;
  try {
    std::filesystem::path data, out;
    msrc12::convert_options opt;
    bool quiet = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw kintraj::invalid_argument(a + " needs a value\n" + usage);
        return argv[++i];
      };
      if (a == "--data") data = value();
      else if (a == "--out") out = value();
      else if (a == "--window") {
        const std::string w = value();
        const auto comma = w.find(',');
        if (comma == std::string::npos) throw kintraj::invalid_argument("--window: expected BEFORE,AFTER, got '" + w + "'");
        opt.cut.before = to_int(w.substr(0, comma), "--window BEFORE");
        opt.cut.after = to_int(w.substr(comma + 1), "--window AFTER");
      } else if (a == "--joints") {
        const std::string j = value();
        if (j == "upper") opt.cut.joints.assign(msrc12::upper_body_joints.begin(), msrc12::upper_body_joints.end());
        else if (j != "all") throw kintraj::invalid_argument("--joints: expected all or upper, got '" + j + "'");
      } else if (a == "--min-frames") opt.cut.min_frames = to_int(value(), "--min-frames");
      else if (a == "--skip-bad") opt.skip_bad = true;
      else if (a == "--quiet") quiet = true;
      else if (a == "--help" || a == "-h") {
        std::printf("%s\n", usage);
        return 0;
      } else throw kintraj::invalid_argument("unknown argument '" + a + "'\n" + usage);
    }
    if (data.empty() || out.empty()) throw kintraj::invalid_argument(usage);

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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kintraj_msrc12: %s\n", e.what());
    return 1;
  }
}
