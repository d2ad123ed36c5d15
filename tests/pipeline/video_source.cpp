#include "kintraj/pipeline/video_source.hpp"

#include <fstream>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using namespace kintraj::pipeline;

TEST_CASE("the tracks provider reads trajectories and keys them by content", "[pipeline]") {
  kintraj::testing_support::temp_dir tmp;
  kintraj::trajectory t;
  t.id = 3;
  t.points = {{0, 0, 1}, {0.1, 0, 1}, {0.2, 0, 1}};
  kintraj::io::write_trajectories(tmp / "a.csv", {t});
  const auto p = tracks_file_provider();
  const auto k1 = p.content_key(tmp / "a.csv");
  CHECK(p.tracks(tmp / "a.csv").at(0).points == t.points);
  std::filesystem::copy_file(tmp / "a.csv", tmp / "b.csv");
  CHECK(p.content_key(tmp / "b.csv") == k1);  // same bytes, same key, whatever the name
  t.points[1].x() = 0.11;
  kintraj::io::write_trajectories(tmp / "a.csv", {t});
  CHECK(p.content_key(tmp / "a.csv") != k1);
}

TEST_CASE("sequence manifests need a wired provider", "[pipeline]") {
  kintraj::io::manifest m;
  m.kind = kintraj::io::manifest_kind::sequences;
  CHECK_THROWS_WITH(provider_for(m), Catch::Contains("not yet supported"));
  trajectory_provider custom{"flow+tracker", [](const std::filesystem::path&) { return std::vector<kintraj::trajectory>{}; },
                             [](const std::filesystem::path& p) { return p.string(); }};
  CHECK(provider_for(m, &custom).name == "flow+tracker");
  m.kind = kintraj::io::manifest_kind::tracks;
  CHECK(provider_for(m).name == "tracks-csv");
}
