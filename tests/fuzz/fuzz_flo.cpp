// Fuzzes kintraj::io::read_flo.  Property: a file that reads writes back and reads
// again with the same unknowns (NaN) and bit-identical known values.
#include <cmath>
#include <cstring>

#include "fuzz_support.hpp"
#include "kintraj/io/flow_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const auto in = fuzz::put_input("input.flo", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    const optical_flow_field f = io::read_flo(in);
    const auto out = fuzz::scratch() / "again.flo";
    io::write_flo(out, f);
    const optical_flow_field g = fuzz::must("re-read .flo", [&] { return io::read_flo(out); });
    fuzz::require(g.u.same_size(f.u) && g.v.same_size(f.v), ".flo round trip keeps the size");
    for (int y = 0; y < f.u.height(); ++y)
      for (int x = 0; x < f.u.width(); ++x) {
        if (std::isnan(f.u(x, y))) {
          fuzz::require(std::isnan(g.u(x, y)) && std::isnan(g.v(x, y)), ".flo round trip keeps unknowns");
          continue;
        }
        const float a[2] = {f.u(x, y), f.v(x, y)}, b[2] = {g.u(x, y), g.v(x, y)};
        fuzz::require(std::memcmp(a, b, sizeof a) == 0, ".flo round trip keeps known values");
      }
  });
}
