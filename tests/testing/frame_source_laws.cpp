#include "kintraj/testing/frame_source_laws.hpp"

#include <catch2/catch.hpp>

#include "kintraj/io/vector_frame_source.hpp"

using Catch::Contains;

namespace {
kintraj::rgbd_frame frame(int w, double t) {
  kintraj::rgbd_frame f;
  f.intensity = kintraj::image<float>(w, 2, 0.25f);
  f.depth_m = kintraj::image<float>(w, 2, 1.5f);
  f.timestamp_s = t;
  return f;
}
kintraj::testing::frame_source_law_report check(std::vector<kintraj::rgbd_frame> fs) {
  kintraj::io::vector_frame_source s(std::move(fs));
  return kintraj::testing::check_frame_source_laws(s);
}
// A source that lies about its size and comes back to life after nullopt.
struct liar {
  int calls = 0;
  std::size_t size() const { return 5; }
  std::optional<kintraj::rgbd_frame> next() {
    ++calls;
    if (calls == 3) return std::nullopt;
    return frame(3, calls);
  }
};
}  // namespace

TEST_CASE("the frame-source law checker accepts a lawful source", "[testing]") {
  const auto r = check({frame(3, 0), frame(3, 0.1), frame(3, 0.1)});
  INFO(r.message());
  CHECK(r.ok());
  CHECK(r.frames == 3);
  CHECK(check({frame(3, std::nan("")), frame(3, std::nan(""))}).ok());
}

TEST_CASE("the frame-source law checker reports each broken law", "[testing]") {
  CHECK_THAT(check({frame(3, 0), frame(4, 1)}).message(), Contains("frame 1") && Contains("size 4x2"));
  CHECK_THAT(check({frame(3, 1), frame(3, 0.5)}).message(), Contains("precedes"));
  CHECK_THAT(check({frame(3, 1), frame(3, std::nan(""))}).message(), Contains("all NaN or all known"));
  auto other = frame(3, 2);
  other.camera.fx = 1;
  CHECK_THAT(check({frame(3, 1), other}).message(), Contains("camera"));
  auto bad = frame(3, 3);
  bad.depth_m(0, 0) = 0.f;  // 0 is not a depth; missing is NaN
  CHECK_THAT(check({bad}).message(), Contains("invalid frame"));
  liar l;
  const auto r = kintraj::testing::check_frame_source_laws(l);
  CHECK_THAT(r.message(), Contains("after returning nullopt") && Contains("announced 5"));
}

TEST_CASE("the law checker stops unbounded sources at max_frames", "[testing]") {
  struct endless {
    double t = 0;
    std::optional<kintraj::rgbd_frame> next() { return frame(2, t += 1); }
  } e;
  const auto r = kintraj::testing::check_frame_source_laws(e, 50);
  CHECK(r.ok());
  CHECK_FALSE(r.exhausted);
  CHECK(r.frames == 50);
}
