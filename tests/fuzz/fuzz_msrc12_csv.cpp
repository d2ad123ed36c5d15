// Fuzzes kintraj::io::msrc12::read_skeleton_csv, then nearest_frame and cut_instance
// on what reads.  Properties: nearest_frame returns a row no further from the time
// than its neighbours; a cut sample has consecutive tracked rows inside the window.
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "kintraj/io/msrc12.hpp"

namespace {
// |a - b| without overflow.
std::uint64_t distance(std::int64_t a, std::int64_t b) {
  return a > b ? static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b)
               : static_cast<std::uint64_t>(b) - static_cast<std::uint64_t>(a);
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  namespace msrc12 = io::msrc12;
  const auto in = fuzz::put_input("P1_1_1_p01.csv", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    const msrc12::recording r = msrc12::read_skeleton_csv(in);
    fuzz::require(!r.frames.empty(), "a recording that reads has rows");
    for (std::size_t i = 1; i < r.frames.size(); ++i)
      fuzz::require(r.frames[i].time_us > r.frames[i - 1].time_us, "times increase");
    // Action points come from tagstream ticks, so their times are tick_to_us of 0..max_tick.
    const std::int64_t probes[] = {0, r.frames.front().time_us, r.frames.back().time_us,
                                   r.frames[r.frames.size() / 2].time_us / 2 + r.frames.back().time_us / 2, msrc12::tick_to_us(msrc12::max_tick)};
    for (const std::int64_t t : probes) {
      if (t < 0 || t > msrc12::tick_to_us(msrc12::max_tick)) continue;
      const std::size_t k = msrc12::nearest_frame(r, t);
      fuzz::require(k < r.frames.size(), "nearest_frame is a row");
      const std::uint64_t d = distance(r.frames[k].time_us, t);
      if (k > 0) fuzz::require(d <= distance(r.frames[k - 1].time_us, t), "nearest_frame beats the previous row");
      if (k + 1 < r.frames.size()) fuzz::require(d <= distance(r.frames[k + 1].time_us, t), "nearest_frame beats the next row");
      msrc12::cut_options o;
      o.before = static_cast<int>(size % 7);
      o.after = static_cast<int>(size % 5);
      o.min_frames = 1 + static_cast<int>(size % 3);
      const msrc12::instance_cut c = msrc12::cut_instance(r, k, o);
      if (!c.ok()) continue;
      fuzz::require(c.frame_count >= o.min_frames && c.tracks.size() == o.joints.size(), "a kept sample is long enough");
      for (int i = c.first_frame; i < c.first_frame + c.frame_count; ++i)
        fuzz::require(r.frames[static_cast<std::size_t>(i)].tracked, "a kept sample has a skeleton on every row");
      fuzz::require(distance(c.first_frame, static_cast<std::int64_t>(k)) <= static_cast<std::uint64_t>(o.before + o.after) + 1,
                    "a kept sample lies in the window");
    }
  });
}
