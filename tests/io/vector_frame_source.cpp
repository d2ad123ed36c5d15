#include "kintraj/io/vector_frame_source.hpp"

#include <catch2/catch.hpp>

#include "kintraj/testing/frame_source_laws.hpp"

namespace {
kintraj::rgbd_frame flat_frame(double t, float z) {
  kintraj::rgbd_frame f;
  f.intensity = kintraj::image<float>(4, 3, 0.5f);
  f.depth_m = kintraj::image<float>(4, 3, z);
  f.timestamp_s = t;
  return f;
}
}  // namespace

TEST_CASE("a vector of frames yields them in order and satisfies the laws", "[io]") {
  std::vector<kintraj::rgbd_frame> frames{flat_frame(0, 1), flat_frame(0.5, 2), flat_frame(0.5, 3)};
  kintraj::io::vector_frame_source s(frames);
  CHECK(s.size() == 3);
  for (float z : {1.f, 2.f, 3.f}) {
    const auto f = s.next();
    REQUIRE(f);
    CHECK(f->depth_m(1, 1) == z);
  }
  CHECK_FALSE(s.next());
  CHECK_FALSE(s.next());
  s.rewind();
  const auto r = kintraj::testing::check_frame_source_laws(s);
  INFO(r.message());
  CHECK(r.ok());
  CHECK(r.exhausted);
  CHECK(r.frames == 3);
}
