#include "kintraj/core/frame_source.hpp"

#include <catch2/catch.hpp>

#include "kintraj/io/sequence.hpp"
#include "kintraj/io/vector_frame_source.hpp"

namespace {
// An unbounded source without size(): models FrameSource but not the refinement.
struct counting_source {
  int n = 0;
  std::optional<kintraj::rgbd_frame> next() {
    kintraj::rgbd_frame f;
    f.timestamp_s = n++;
    return f;
  }
};
struct not_a_source {
  kintraj::rgbd_frame next();  // wrong return type
};
}  // namespace

static_assert(kintraj::FrameSource<counting_source>);
static_assert(!kintraj::SizedFrameSource<counting_source>);
static_assert(!kintraj::FrameSource<not_a_source>);
static_assert(kintraj::SizedFrameSource<kintraj::io::vector_frame_source>);
static_assert(kintraj::SizedFrameSource<kintraj::io::rgbd_sequence>);

TEST_CASE("known_size detects the sized refinement", "[core]") {
  counting_source c;
  CHECK_FALSE(kintraj::known_size(c));
  kintraj::io::vector_frame_source v(std::vector<kintraj::rgbd_frame>(3));
  REQUIRE(kintraj::known_size(v));
  CHECK(*kintraj::known_size(v) == 3);
}
