#include <kintraj/synth/dataset.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <kintraj/io/camera_io.hpp>
#include <kintraj/io/flow_io.hpp>
#include <kintraj/io/frame_io.hpp>
#include <kintraj/io/manifest.hpp>
#include <kintraj/io/trajectory_io.hpp>

#include <catch2/catch.hpp>

#include <set>
#include <vector>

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

namespace {
/// The first `n` videos of `o` as rendered bytes (depth and colour of frames 0 and mid).
std::vector<std::vector<unsigned char>> rendered(const std::vector<sequence_spec>& specs, std::size_t n) {
  std::vector<std::vector<unsigned char>> out;
  for (std::size_t i = 0; i < n; ++i) {
    const video v(specs[i]);
    for (const int f : {0, v.size() / 2}) {
      const auto fr = v.frame(f);
      const auto* d = reinterpret_cast<const unsigned char*>(fr.depth_m.data());
      const auto* c = reinterpret_cast<const unsigned char*>(fr.colour.data());
      out.emplace_back(d, d + fr.depth_m.size() * sizeof(*fr.depth_m.data()));
      out.emplace_back(c, c + fr.colour.size() * sizeof(*fr.colour.data()));
    }
  }
  return out;
}
}  // namespace

TEST_CASE("noise and variation scales default to the difficulty and act separately", "[synth]") {
  for (const double difficulty : {0.0, 1.0, 2.0}) {
    dataset_options base;
    base.width = 80;
    base.height = 60;
    base.subjects = 2;
    base.repetitions = 1;
    base.gestures = {gesture::ring, gesture::push};
    base.difficulty = difficulty;
    CHECK(base.noise() == difficulty);
    CHECK(base.variation() == difficulty);
    dataset_options both = base;  // both scales set to the difficulty: the same videos, bit for bit
    both.noise_scale = difficulty;
    both.variation_scale = difficulty;
    const auto a = make_dataset(base), b = make_dataset(both);
    REQUIRE(a.size() == 4);
    CHECK(rendered(a, 2) == rendered(b, 2));
    // and the same as drawing with the difficulty directly (how make_dataset drew before the split)
    const auto person = sample_subject(base.ranges, difficulty, base.seed, 0);
    const auto q = sample_repetition(base.ranges, difficulty, person, gesture::ring, 0, base.seed);
    CHECK(a[0].motion.speed == q.motion.speed);
    CHECK(a[0].stage.distance_m == q.stage.distance_m);
    CHECK(a[0].sensor.depth_noise_scale == sensor_at(base.sensor, difficulty).depth_noise_scale);
    CHECK(a[0].noisy == (difficulty > 0));
  }
  dataset_options d1;
  d1.subjects = 2;
  d1.repetitions = 2;
  dataset_options noise_only = d1, variation_only = d1, d2 = d1;
  noise_only.noise_scale = 2;
  variation_only.variation_scale = 2;
  d2.difficulty = 2;
  const auto s1 = make_dataset(d1), sn = make_dataset(noise_only), sv = make_dataset(variation_only), s2 = make_dataset(d2);
  REQUIRE(s1.size() == sn.size());
  for (std::size_t i = 0; i < s1.size(); ++i) {
    // --noise 2: the people and repetitions of difficulty 1, the sensor of difficulty 2
    CHECK(sn[i].motion.speed == s1[i].motion.speed);
    CHECK(sn[i].stage.distance_m == s1[i].stage.distance_m);
    CHECK(sn[i].body.stature_m == s1[i].body.stature_m);
    CHECK(sn[i].sensor.depth_noise_scale == s2[i].sensor.depth_noise_scale);
    CHECK(sn[i].sensor.colour_sigma == s2[i].sensor.colour_sigma);
    // --variation 2: the people and repetitions of difficulty 2, the sensor of difficulty 1
    CHECK(sv[i].motion.speed == s2[i].motion.speed);
    CHECK(sv[i].stage.distance_m == s2[i].stage.distance_m);
    CHECK(sv[i].body.stature_m == s2[i].body.stature_m);
    CHECK(sv[i].sensor.depth_noise_scale == s1[i].sensor.depth_noise_scale);
    CHECK(sv[i].sensor.colour_sigma == s1[i].sensor.colour_sigma);
  }
  CHECK(sn.front().sensor.depth_noise_scale == 2 * s1.front().sensor.depth_noise_scale);
  CHECK(sv.front().motion.speed != s1.front().motion.speed);  // the split is not vacuous
  dataset_options quiet = d1;  // noise 0 renders noise-free whatever the variation
  quiet.noise_scale = 0;
  CHECK_FALSE(make_dataset(quiet).front().noisy);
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
  o = {};
  o.noise_scale = -0.5;
  CHECK_THROWS_WITH(make_dataset(o), Catch::Contains("noise scale"));
  o = {};
  o.variation_scale = 4.5;
  CHECK_THROWS_WITH(make_dataset(o), Catch::Contains("variation scale"));
  o = {};
  o.variation_scale = std::nan("");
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
