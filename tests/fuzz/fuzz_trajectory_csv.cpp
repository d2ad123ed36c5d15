// Fuzzes kintraj::io::read_trajectories.  Properties: what reads keeps the file's
// invariants (consecutive frames, pixels empty or one per point, z > 0), and
// reading what was written back gives the same tracks, whose file is then identical
// (the text format is a fixed point after one write).
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz_support.hpp"
#include "kintraj/io/trajectory_io.hpp"

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const auto in = fuzz::put_input("tracks.csv", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    const auto tracks = io::read_trajectories(in);
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      fuzz::require(i == 0 || tracks[i - 1].id < tracks[i].id, "tracks sorted by id, ids distinct");
      fuzz::require(!tracks[i].empty(), "no empty track");
      fuzz::require(tracks[i].pixels.empty() || tracks[i].pixels.size() == tracks[i].points.size(),
                    "pixels empty or one per point");
      for (const auto& p : tracks[i].points) fuzz::require(p.allFinite() && p.z() > 0, "finite points in front");
    }
    const auto a = fuzz::scratch() / "a.csv", b = fuzz::scratch() / "b.csv";
    io::write_trajectories(a, tracks);
    const auto again = fuzz::must("re-read tracks", [&] { return io::read_trajectories(a); });
    fuzz::require(again.size() == tracks.size(), "round trip keeps the track count");
    for (std::size_t i = 0; i < tracks.size(); ++i)
      fuzz::require(again[i].id == tracks[i].id && again[i].start_frame == tracks[i].start_frame &&
                        again[i].size() == tracks[i].size() && again[i].pixels.size() == tracks[i].pixels.size(),
                    "round trip keeps ids, frames and lengths");
    io::write_trajectories(b, again);
    fuzz::require(slurp(a) == slurp(b), "the written file is a fixed point");
  });
}
