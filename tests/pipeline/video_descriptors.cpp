#include "kintraj/pipeline/video_descriptors.hpp"

#include <catch2/catch.hpp>

#include "kintraj/io/trajectory_io.hpp"
#include "kintraj/testing/synthetic_gestures.hpp"
#include "test_support.hpp"

using namespace kintraj;
using kintraj::testing_support::temp_dir;
using Catch::Contains;

TEST_CASE("video_descriptor_params key is the one existing extraction folders hold", "[pipeline]") {
  // settings.txt of every folder made so far: a change here makes them all "other settings".
  CHECK(pipeline::video_descriptor_params{}.key() ==
        "paper8|fps=30|sigma=1.5|step=0.01|vmin=0.05|hmin=0.0002|log=1|win=0:5|ch=all|feat=kin,tshape|pyr=1|zsigma=3");
  CHECK(pipeline::video_descriptor_params::preset("paper").key() ==
        "paper8|fps=30|sigma=1.5|step=0.01|vmin=0.05|hmin=0.0002|log=1|win=0:5|ch=all");
  const auto s = pipeline::video_descriptor_params::preset("skeleton");
  CHECK(s.window == 30);
  CHECK(s.channels == "0-3/4-7/8-11/12-19");
  CHECK(pipeline::video_descriptor_params::default_codebook("skeleton") == 100);
  CHECK(pipeline::video_descriptor_params::default_encoding("dense") == kintraj::bow::assignment::soft);
  CHECK(pipeline::video_descriptor_params::default_encoding("paper") == kintraj::bow::assignment::hard);
  CHECK(pipeline::video_descriptor_params::default_encoding("skeleton") == kintraj::bow::assignment::hard);
  CHECK_THROWS_WITH(pipeline::video_descriptor_params::preset("dance"), Contains("feature preset 'dance'"));
  pipeline::video_descriptor_params bad;
  bad.features = "kin,speed";
  CHECK_THROWS_WITH(bad.validate(), Contains("--features: unknown feature 'speed'"));
  bad = {};
  bad.channels = "0-x";
  CHECK_THROWS_WITH(bad.validate(), Contains("--channels: 'x'"));
}

TEST_CASE("channel_map groups track ids and refuses a malformed spec", "[pipeline]") {
  const pipeline::channel_map all("all");
  CHECK(all.count() == 1);
  CHECK(all.of(42) == 0);
  const pipeline::channel_map m("0-3/4,6/8");
  CHECK(m.count() == 3);
  CHECK(m.of(2) == 0);
  CHECK(m.of(6) == 1);
  CHECK(m.of(5) == -1);
  CHECK(m.of(8) == 2);
  CHECK_THROWS_WITH(pipeline::channel_map("0-x"), Contains("channels: 'x'"));
  CHECK_THROWS_WITH(pipeline::channel_map("/"), Contains("no groups"));
}

TEST_CASE("extract_video of a tracks file is describe_video of its trajectories", "[pipeline]") {
  const temp_dir dir;
  const auto tracks = testing::synthetic_gesture_video(1, 7100);
  io::write_trajectories(dir / "v.csv", tracks);
  pipeline::video_descriptor_params p;
  std::size_t n = 0;
  const auto v = pipeline::extract_video(dir / "v.csv", p, {}, &n);
  CHECK(n == tracks.size());
  const auto w = pipeline::describe_video(io::read_trajectories(dir / "v.csv"), p);
  REQUIRE(v.channels.size() == 1);
  REQUIRE(v.channels[0].rows() > 0);
  CHECK(v.channels[0].cols() == 23);
  CHECK(v.channels[0] == w.channels[0]);
  // A settings line per provider: the tracker's settings only for sequences.
  const auto tracks_provider = pipeline::video_provider(dir / "v.csv", {}, 30);
  CHECK(pipeline::extraction_settings(p, tracks_provider, {}) == "kintraj_extraction=1|provider=tracks-csv|" + p.key());
  CHECK_THROWS_AS(pipeline::extract_video(dir / "none", p), file_error);
  CHECK_THROWS_WITH(pipeline::extract_video(dir / "none", p), Contains("video not found"));
}
