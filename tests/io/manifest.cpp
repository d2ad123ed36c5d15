#include "kintraj/io/manifest.hpp"

#include <fstream>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

using kintraj::testing_support::write_text;
namespace {
}  // namespace

TEST_CASE("manifests round trip and resolve sources against their folder", "[io]") {
  temp_dir tmp;
  std::filesystem::create_directories(tmp / "videos" / "a");
  std::filesystem::create_directories(tmp / "videos" / "b");
  kintraj::io::manifest m;
  m.kind = kintraj::io::manifest_kind::sequences;
  m.entries = {{"videos/a", "p1", "ring"}, {"videos/b", "p2", "push"}};
  kintraj::io::write_manifest(tmp / "manifest.csv", m);
  const auto r = kintraj::io::read_manifest(tmp / "manifest.csv");
  CHECK(r.kind == kintraj::io::manifest_kind::sequences);
  REQUIRE(r.entries.size() == 2);
  CHECK(r.entries[1].gesture == "push");
  CHECK(std::filesystem::equivalent(r.resolve(r.entries[0]), tmp / "videos" / "a"));
  CHECK(r.subjects() == std::vector<std::string>{"p1", "p2"});
  CHECK(r.gestures() == std::vector<std::string>{"push", "ring"});
}

TEST_CASE("track manifests need existing files", "[io]") {
  temp_dir tmp;
  write_text(tmp / "t1.csv", "track_id,frame,x,y,z,u,v\n");
  write_text(tmp / "manifest.csv", "tracks,subject,gesture\nt1.csv,s1,G1\n");
  CHECK(kintraj::io::read_manifest(tmp / "manifest.csv").kind == kintraj::io::manifest_kind::tracks);
  write_text(tmp / "manifest.csv", "tracks,subject,gesture\nt1.csv,s1,G1\nt2.csv,s2,G1\n");
  CHECK_THROWS_WITH(kintraj::io::read_manifest(tmp / "manifest.csv"),
                    Catch::Contains("manifest.csv, line 3") && Catch::Contains("t2.csv") && Catch::Contains("not found"));
  CHECK_NOTHROW(kintraj::io::read_manifest(tmp / "manifest.csv", false));
}

TEST_CASE("malformed manifests fail with file and line", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "manifest.csv";
  using Catch::Contains;
  CHECK_THROWS_WITH(kintraj::io::read_manifest(tmp / "nope.csv"), Contains("nope.csv") && Contains("not found"));
  write_text(p, "sequence,subject,gesture,extra\n");
  CHECK_THROWS_WITH(kintraj::io::read_manifest(p), Contains("line 1") && Contains("header"));
  write_text(p, "sequence,subject,gesture\n");
  CHECK_THROWS_WITH(kintraj::io::read_manifest(p), Contains("no videos"));
  write_text(p, "sequence,subject,gesture\na,b\n");
  CHECK_THROWS_WITH(kintraj::io::read_manifest(p, false), Contains("line 2") && Contains("3 fields"));
  write_text(p, "sequence,subject,gesture\na,,g\n");
  CHECK_THROWS_WITH(kintraj::io::read_manifest(p, false), Contains("line 2") && Contains("empty"));
  kintraj::io::manifest m;
  m.entries = {{"a,b", "s", "g"}};
  CHECK_THROWS_AS(kintraj::io::write_manifest(p, m), kintraj::invalid_argument);
}
