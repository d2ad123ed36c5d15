// Fuzzes kintraj::io::msrc12::convert_dataset on one recording: the input is the
// csv, the separator "\n--tagstream--\n", then the tagstream.  Property: when the
// conversion writes, every sample and the manifest read back.
#include "fuzz_support.hpp"
#include "kintraj/io/manifest.hpp"
#include "kintraj/io/msrc12.hpp"
#include "kintraj/io/trajectory_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  namespace fs = std::filesystem;
  namespace msrc12 = io::msrc12;
  const auto parts = fuzz::split_input(data, size, "\n--tagstream--\n");
  const fs::path in = fuzz::scratch() / "data", out = fuzz::scratch() / "out";
  std::error_code ec;
  fs::remove_all(out, ec);
  fs::create_directories(in);
  fuzz::put(in / "P1_1_5_p01.csv", parts.first);
  fuzz::put(in / "P1_1_5_p01.tagstream", parts.second);
  return fuzz::expect_only_kintraj_errors([&] {
    msrc12::convert_options o;
    o.cut.before = 3;
    o.cut.after = 3;
    o.cut.min_frames = 2;
    const msrc12::convert_report rep = msrc12::convert_dataset(in, out, o);
    if (!rep.written) {
      fuzz::require(!rep.errors.empty(), "nothing written only because of an error");
      return;
    }
    const io::manifest m = fuzz::must("read written manifest", [&] { return io::read_manifest(out / "manifest.csv"); });
    fuzz::require(m.entries.size() == rep.samples, "one manifest entry per sample");
    for (const auto& e : m.entries) {
      const auto tracks = fuzz::must("read written sample", [&] { return io::read_trajectories(m.resolve(e)); });
      fuzz::require(tracks.size() == o.cut.joints.size(), "one track per joint");
    }
  });
}
