#include <kintraj/pipeline/dataset.hpp>

#include <kintraj/io/trajectory_io.hpp>
#include <kintraj/testing/synthetic_gestures.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "test_support.hpp"

using namespace kintraj;

namespace {

/// A tracks manifest in `dir`: subjects s1, s2 (and s3 with one circle only when `uneven`),
/// two videos of circle and swipe each per subject, every video a tracks CSV.
io::manifest dataset_of_tracks(const std::filesystem::path& dir, bool uneven = false) {
  io::manifest m;
  m.kind = io::manifest_kind::tracks;
  m.root = dir;
  const std::vector<std::string> names = {"circle", "swipe"};
  std::uint64_t seed = 1;
  for (const std::string s : {"s1", "s2", "s3"}) {
    if (s == "s3" && !uneven) break;
    for (int g = 0; g < 2; ++g)
      for (int r = 0; r < 2; ++r) {
        if (s == "s3" && (g == 1 || r == 1)) continue;
        const std::string file = s + "_" + names[static_cast<std::size_t>(g)] + std::to_string(r) + ".csv";
        io::write_trajectories(dir / file, testing::synthetic_gesture_video(g, seed++, 6, 2));
        m.entries.push_back({file, s, names[static_cast<std::size_t>(g)]});
      }
  }
  return m;
}

}  // namespace

TEST_CASE("select_gestures keeps the chosen gestures in manifest order and says which are unevenly spread", "[pipeline]") {
  testing_support::temp_dir tmp;
  const auto m = dataset_of_tracks(tmp.path(), true);
  const auto all = pipeline::select_gestures(m, {}, "m.csv");
  CHECK(all.entries.size() == m.entries.size());
  CHECK(all.classes == std::vector<std::string>{"circle", "swipe"});
  CHECK(all.label(0) == 0);
  CHECK(all.label(2) == 1);
  // s3 has one circle (s1 and s2 two) and no swipe.
  REQUIRE(all.imbalanced.size() == 2);
  CHECK(all.imbalanced[0].gesture == "circle");
  CHECK(all.imbalanced[0].fewest == "s3");
  CHECK(all.imbalanced[0].fewest_videos == 1);
  CHECK(all.imbalanced[0].most_videos == 2);
  CHECK(all.imbalanced[1].fewest_videos == 0);
  CHECK(pipeline::select_gestures(dataset_of_tracks(tmp.path()), {}, "m.csv").imbalanced.empty());
  CHECK_THROWS_WITH(pipeline::select_gestures(m, {"circle", "wave"}, "m.csv"), Catch::Contains("m.csv") && Catch::Contains("'wave'"));
  CHECK_THROWS_WITH(pipeline::select_gestures(m, {"circle"}, "m.csv"), Catch::Contains("at least two gestures"));
}

TEST_CASE("check_evaluable refuses a class of one video and a protocol the subjects cannot serve", "[pipeline]") {
  testing_support::temp_dir tmp;
  auto m = dataset_of_tracks(tmp.path());
  const auto s = pipeline::select_gestures(m, {}, "m.csv");
  CHECK_NOTHROW(pipeline::check_evaluable(s, "loso", 1, "m.csv"));
  CHECK_THROWS_WITH(pipeline::check_evaluable(s, "subjects:s9", 1, "m.csv"), Catch::Contains("m.csv"));
  m.entries.resize(3);  // s1: two circles, one swipe
  CHECK_THROWS_WITH(pipeline::check_evaluable(pipeline::select_gestures(m, {}, "m.csv"), "loso", 1, "m.csv"),
                    Catch::Contains("'swipe' has only one video"));
}

TEST_CASE("describe_entries gives describe_tracks of every video, the same from the cache, for any jobs", "[pipeline]") {
  testing_support::temp_dir tmp;
  const auto m = dataset_of_tracks(tmp.path());
  const auto s = pipeline::select_gestures(m, {}, "m.csv");
  pipeline::feature_spec spec;
  spec.features = "kin,tshape";
  const auto provider = pipeline::tracks_file_provider();
  std::size_t calls = 0;
  const auto direct = pipeline::describe_entries(m, s.entries, provider, spec, nullptr, 1, [&](std::size_t done, std::size_t n) {
    ++calls;
    CHECK(n == s.entries.size());
    CHECK(done == calls);
  });
  CHECK(calls == s.entries.size());
  REQUIRE(direct.size() == s.entries.size());
  for (std::size_t i = 0; i < direct.size(); ++i) {
    REQUIRE(direct[i].features);
    const auto expect = pipeline::describe_tracks(io::read_trajectories(m.resolve(s.entries[i])), spec);
    REQUIRE(direct[i].features->channels.size() == 1);
    CHECK(direct[i].features->channels[0] == expect.channels[0]);
    CHECK(direct[i].name == m.resolve(s.entries[i]).string());
    CHECK_FALSE(direct[i].cache_hit);
  }
  const pipeline::descriptor_cache cache(tmp / "cache");
  const auto first = pipeline::describe_entries(m, s.entries, provider, spec, &cache, 2);
  const auto again = pipeline::describe_entries(m, s.entries, provider, spec, &cache, 3);
  for (std::size_t i = 0; i < direct.size(); ++i) {
    CHECK_FALSE(first[i].cache_hit);
    CHECK(again[i].cache_hit);
    CHECK(first[i].features->channels[0] == direct[i].features->channels[0]);
    CHECK(again[i].features->channels[0] == direct[i].features->channels[0]);
  }
  // Another spec is another key: no hits.
  spec.window = 20;
  for (const auto& v : pipeline::describe_entries(m, s.entries, provider, spec, &cache, 1)) CHECK_FALSE(v.cache_hit);
}

TEST_CASE("a video that cannot be read is a failed outcome; collect leaves it out unless a class is left too small", "[pipeline]") {
  testing_support::temp_dir tmp;
  const auto m = dataset_of_tracks(tmp.path());
  const auto s = pipeline::select_gestures(m, {}, "m.csv");
  std::ofstream(m.resolve(s.entries[1])) << "not,a\ntracks,file\n";
  const auto got = pipeline::describe_entries(m, s.entries, pipeline::tracks_file_provider(), {}, nullptr, 2);
  CHECK_FALSE(got[1].features);
  CHECK_FALSE(got[1].error.empty());
  std::vector<std::string> told;
  const auto d = pipeline::collect(s, got, 2, "m.csv", [&](const std::string& name, const std::string&) { told.push_back(name); });
  CHECK(d.videos.size() == s.entries.size() - 1);
  REQUIRE(d.failed.size() == 1);
  CHECK(d.failed[0].first == m.resolve(s.entries[1]).string());
  CHECK(d.failed[0].second.find('\n') == std::string::npos);
  CHECK(told == std::vector<std::string>{d.failed[0].first});
  CHECK(d.labels == std::vector<int>{0, 1, 1, 0, 0, 1, 1});
  CHECK(d.subjects.front() == "s1");
  CHECK(d.names.size() == d.videos.size());
  // All four circles failing leaves none to train.
  auto bad = got;
  for (std::size_t i = 0; i < bad.size(); ++i)
    if (s.label(i) == 0) bad[i].features.reset();
  CHECK_THROWS_WITH(pipeline::collect(s, bad, 1, "m.csv"), Catch::Contains("m.csv") && Catch::Contains("'circle' has 0 left"));
}

TEST_CASE("match_extracted takes each entry's descriptors from an extraction by its source", "[pipeline]") {
  io::manifest m;
  m.entries = {{"a.csv", "s1", "x"}, {"b.csv", "s1", "y"}, {"c.csv", "s2", "x"}};
  pipeline::extracted_dataset x;
  x.sources = {"c.csv", "a.csv"};
  x.videos = {{{Eigen::MatrixXd::Constant(2, 3, 3.0)}}, {{Eigen::MatrixXd::Constant(1, 3, 1.0)}}};
  pipeline::index_row failed;
  failed.video = "b.csv";
  failed.error = "unreadable";
  x.failed = {failed};
  const auto got = pipeline::match_extracted(x, m.entries);
  REQUIRE(got.size() == 3);
  REQUIRE(got[0].features);
  CHECK(got[0].features->channels[0](0, 0) == 1.0);
  CHECK(got[1].error == "extraction failed: unreadable");
  CHECK(got[2].features->channels[0].rows() == 2);
  m.entries.push_back({"d.csv", "s2", "y"});
  CHECK(pipeline::match_extracted(x, m.entries)[3].error == "not in the extraction's index");
}

TEST_CASE("without_descriptors names the videos with no row in any channel", "[pipeline]") {
  const std::vector<learn::video_features> v = {{{Eigen::MatrixXd(0, 8), Eigen::MatrixXd(1, 8)}},
                                                {{Eigen::MatrixXd(0, 8), Eigen::MatrixXd(0, 8)}},
                                                {}};
  CHECK(pipeline::without_descriptors(v, {"a", "b", "c"}) == std::vector<std::string>{"b", "c"});
}
