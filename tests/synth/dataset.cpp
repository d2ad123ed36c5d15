#include <kintraj/synth/dataset.hpp>

#include <cstdlib>
#include <filesystem>

#include <kintraj/io/camera_io.hpp>
#include <kintraj/io/flow_io.hpp>
#include <kintraj/io/frame_io.hpp>
#include <kintraj/io/manifest.hpp>
#include <kintraj/io/trajectory_io.hpp>

#include <catch2/catch.hpp>

#include <set>

using namespace kintraj;
using namespace kintraj::synth;

TEST_CASE("the default dataset is the paper's 5 x 5 x 5 design", "[synth]") {
  const auto specs = make_dataset(dataset_options{});
  CHECK(specs.size() == 125);
  std::set<std::string> names, subjects;
  std::set<int> kinds;
  for (const auto& s : specs) {
    names.insert(s.name);
    subjects.insert(s.subject);
    kinds.insert(static_cast<int>(s.motion.kind));
    CHECK(s.width == 320);
    CHECK(s.noisy);
  }
  CHECK(names.size() == 125);
  CHECK(subjects.size() == 5);
  CHECK(kinds.size() == 5);
  CHECK(specs.front().name == "s01_ring_r1");
}

TEST_CASE("a smaller dataset keeps the same videos", "[synth]") {
  dataset_options all;
  all.seed = 9;
  dataset_options some = all;
  some.subjects = 2;
  some.gestures = {gesture::push};
  some.repetitions = 2;
  const auto big = make_dataset(all), small = make_dataset(some);
  REQUIRE(small.size() == 4);
  for (const auto& s : small) {
    bool found = false;
    for (const auto& b : big)
      if (b.name == s.name) {
        found = true;
        CHECK(b.motion.speed == s.motion.speed);
        CHECK(b.noise_seed == s.noise_seed);
        CHECK(b.stage.distance_m == s.stage.distance_m);
      }
    CHECK(found);
  }
  dataset_options other = all;
  other.seed = 10;
  CHECK(make_dataset(other).front().motion.speed != big.front().motion.speed);
}

TEST_CASE("bad dataset options are rejected", "[synth]") {
  dataset_options o;
  o.subjects = 0;
  CHECK_THROWS_AS(make_dataset(o), invalid_argument);
  o = {};
  o.gestures = {gesture::ring, gesture::ring};
  CHECK_THROWS_AS(make_dataset(o), invalid_argument);
  o = {};
  o.width = 300;
  CHECK_THROWS_AS(make_dataset(o), invalid_argument);
  o = {};
  o.difficulty = 9;
  CHECK_THROWS_AS(make_dataset(o), invalid_argument);
}

// Run by tests/programs/kintraj_synth.cmake after kintraj_synth has written a
// dataset to $KINTRAJ_SYNTH_OUTPUT (hidden: it needs that folder).
TEST_CASE("kintraj_synth output reads back", "[.][synth][program]") {
  const char* env = std::getenv("KINTRAJ_SYNTH_OUTPUT");
  REQUIRE(env != nullptr);
  const std::filesystem::path dir = env;
  const io::manifest m = io::read_manifest(dir / "manifest.csv");
  REQUIRE(m.entries.size() == 2);
  CHECK(m.subjects() == std::vector<std::string>{"s01"});
  CHECK(m.gestures() == std::vector<std::string>{"push", "ring"});
  const pinhole_camera<double> cam = io::read_camera(dir / "camera.yaml");
  CHECK(cam == kinect_v1_camera<double>().scaled(0.1));
  for (const auto& e : m.entries) {
    const auto seq = m.resolve(e);
    int frames = 0, flows = 0;
    for (const auto& f : std::filesystem::directory_iterator(seq / "rgb")) frames += f.path().extension() == ".png";
    for (const auto& f : std::filesystem::directory_iterator(seq / "flow")) flows += f.path().extension() == ".pfm";
    CHECK(frames > 30);
    CHECK(flows == frames - 1);
    const rgbd_frame f = io::read_rgbd_frame(seq / "rgb/000000.png", seq / "depth/000000.png", cam);
    CHECK(f.width() == 64);
    CHECK(f.valid_depth_count() > 64 * 48 / 2);
    CHECK(io::read_pfm(seq / "flow/000000.pfm").width() == 64);
    const auto hands = io::read_trajectories(seq / "hands.csv");
    REQUIRE(hands.size() == 2);
    CHECK(hands[0].size() == static_cast<std::size_t>(frames));
  }
}
