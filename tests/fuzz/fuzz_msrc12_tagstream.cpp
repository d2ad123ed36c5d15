// Fuzzes kintraj::io::msrc12::read_tagstream.  Properties: every action point has a
// gesture 1-12, a tick in range, and time_us = tick_to_us(tick).
#include "fuzz_support.hpp"
#include "kintraj/io/msrc12.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  namespace msrc12 = io::msrc12;
  const auto in = fuzz::put_input("P1_1_1_p01.tagstream", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    for (const auto& a : msrc12::read_tagstream(in)) {
      fuzz::require(a.gesture >= 1 && a.gesture <= msrc12::gesture_count, "gesture 1-12");
      fuzz::require(a.tick >= 0 && a.tick <= msrc12::max_tick, "tick in range");
      fuzz::require(a.time_us == msrc12::tick_to_us(a.tick), "time from tick");
      fuzz::require(a.line >= 2, "action points follow the header");
    }
  });
}
