// Fuzzes kintraj::io::read_pfm.  Property: a file that reads writes back and reads
// again bit for bit (NaN payloads included).
#include <cstring>

#include "fuzz_support.hpp"
#include "kintraj/io/flow_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const auto in = fuzz::put_input("input.pfm", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    const scene_flow_field f = io::read_pfm(in);
    const auto out = fuzz::scratch() / "again.pfm";
    io::write_pfm(out, f);
    const scene_flow_field g = fuzz::must("re-read PFM", [&] { return io::read_pfm(out); });
    fuzz::require(g.width() == f.width() && g.height() == f.height(), "PFM round trip keeps the size");
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) {
        const float a[3] = {f.vx(x, y), f.vy(x, y), f.vz(x, y)}, b[3] = {g.vx(x, y), g.vy(x, y), g.vz(x, y)};
        fuzz::require(std::memcmp(a, b, sizeof a) == 0, "PFM round trip keeps every bit");
      }
  });
}
