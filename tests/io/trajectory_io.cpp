#include "kintraj/io/trajectory_io.hpp"

#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

using kintraj::testing_support::write_text;
namespace {
std::vector<kintraj::trajectory> random_tracks(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-1, 1), z(0.5, 4);
  std::uniform_int_distribution<int> len(1, 20), start(0, 50);
  std::vector<kintraj::trajectory> ts;
  for (int k = 0; k < 12; ++k) {
    kintraj::trajectory t;
    t.id = k * 3 + 1;
    t.start_frame = start(rng);
    const int n = len(rng);
    for (int i = 0; i < n; ++i) {
      t.points.emplace_back(xy(rng), xy(rng), z(rng));
      if (k % 3) t.pixels.emplace_back(float(xy(rng) * 300 + 320), float(xy(rng) * 200 + 240));
    }
    ts.push_back(t);
  }
  return ts;
}
}  // namespace

TEST_CASE("trajectory CSV round trips to sub-micrometre precision", "[io]") {
  temp_dir tmp;
  const auto ts = random_tracks(5);
  kintraj::io::write_trajectories(tmp / "t.csv", ts);
  const auto back = kintraj::io::read_trajectories(tmp / "t.csv");
  REQUIRE(back.size() == ts.size());
  for (std::size_t k = 0; k < ts.size(); ++k) {
    CHECK(back[k].id == ts[k].id);
    CHECK(back[k].start_frame == ts[k].start_frame);
    REQUIRE(back[k].size() == ts[k].size());
    REQUIRE(back[k].pixels.size() == ts[k].pixels.size());
    for (std::size_t i = 0; i < ts[k].size(); ++i) {
      CHECK((back[k].points[i] - ts[k].points[i]).norm() < 1e-8);
      if (!ts[k].pixels.empty()) CHECK((back[k].pixels[i] - ts[k].pixels[i]).norm() < 1e-3f);
    }
  }
}

TEST_CASE("trajectory CSV rows may come in any order", "[io]") {
  temp_dir tmp;
  write_text(tmp / "t.csv", "track_id,frame,x,y,z,u,v\n7,3,0,0,1,,\r\n2,0,1,1,2,5,6\n7,2,0,0,1.5,,\n");
  const auto ts = kintraj::io::read_trajectories(tmp / "t.csv");
  REQUIRE(ts.size() == 2);
  CHECK(ts[0].id == 2);
  CHECK(ts[1].start_frame == 2);
  CHECK(ts[1].points[0].z() == 1.5);
  CHECK(ts[1].pixels.empty());
  CHECK(ts[0].pixels[0].y() == 6.f);
}

TEST_CASE("malformed trajectory CSV fails with file and line", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "bad.csv";
  using Catch::Contains;
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(tmp / "none.csv"), Contains("none.csv") && Contains("not found"));
  write_text(p, "");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("bad.csv") && Contains("empty"));
  write_text(p, "id,frame,x,y,z\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("line 1") && Contains("header"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,0,0,1,,\n1,1,0,0\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("line 3") && Contains("7 fields"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,abc,0,1,,\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("line 2") && Contains("'x'"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,0,0,nan,,\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("line 2") && Contains("'z'"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,0,0,-1,,\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("depth"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,0,0,1,,\n1,2,0,0,1,,\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("line 3") && Contains("gap"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,0,0,1,,\n1,0,0,0,1,,\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("repeated"));
  write_text(p, "track_id,frame,x,y,z,u,v\n1,0,0,0,1,3,4\n1,1,0,0,1,,\n");
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Contains("some rows only"));
}

TEST_CASE("pixel coordinates beyond the float range are rejected, so what reads writes back readable", "[io]") {
  // Found by fuzz_trajectory_csv: v = -3e39 became -inf as a float and was written as "-inf".
  temp_dir tmp;
  const auto p = tmp / "t.csv";
  std::ofstream(p) << "track_id,frame,x,y,z,u,v\n1,0,0,0,1,3e38,-3e39\n";
  CHECK_THROWS_WITH(kintraj::io::read_trajectories(p), Catch::Contains("t.csv, line 2") && Catch::Contains("float range"));
  std::ofstream(p, std::ios::trunc) << "track_id,frame,x,y,z,u,v\n1,0,0,0,1,3e38,-3e38\n";
  const auto t = kintraj::io::read_trajectories(p);
  kintraj::io::write_trajectories(tmp / "again.csv", t);
  CHECK(kintraj::io::read_trajectories(tmp / "again.csv").front().pixels.front().y() == t.front().pixels.front().y());
}
