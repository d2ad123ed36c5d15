#include "kintraj/io/msrc12.hpp"

#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;
namespace msrc12 = kintraj::io::msrc12;
namespace fs = std::filesystem;
using Catch::Contains;

using kintraj::testing_support::write_text;
namespace {

// Joint j of row i at (0.01 i + j, -0.5 j, 2 + 0.001 j) metres: every value is recoverable.
Eigen::Vector3d joint_at(int i, int j) { return {0.01 * i + j, -0.5 * j, 2 + 0.001 * j}; }

// A csv of n rows 33 ms apart starting at t0; rows in `empty` have no skeleton.
std::string csv_text(int n, std::int64_t t0 = 1000000, const std::vector<int>& empty = {},
                     const std::vector<std::pair<int, std::int64_t>>& extra_delay = {}) {
  std::string s;
  std::int64_t t = t0;
  char buf[64];
  for (int i = 0; i < n; ++i) {
    for (const auto& [row, d] : extra_delay)
      if (row == i) t += d;
    s += std::to_string(t);
    const bool none = std::find(empty.begin(), empty.end(), i) != empty.end();
    for (int j = 0; j < 20; ++j) {
      const Eigen::Vector3d p = none ? Eigen::Vector3d::Zero() : joint_at(i, j);
      std::snprintf(buf, sizeof buf, " %.6f %.6f %.6f %d", p.x(), p.y(), p.z(), none ? 0 : 1);
      s += buf;
    }
    s += "\r\n";
    t += 33333;
  }
  return s;
}

msrc12::recording make_recording(int n, const std::vector<int>& empty = {},
                                 const std::vector<std::pair<int, std::int64_t>>& delays = {}) {
  temp_dir tmp;
  write_text(tmp / "r.csv", csv_text(n, 1000000, empty, delays));
  return msrc12::read_skeleton_csv(tmp / "r.csv");
}

// The tick whose converted time is exactly t_us (tick * 1000 / 49875 = t_us).
std::int64_t tick_for(std::int64_t t_us) { return t_us * 49875 / 1000; }
}  // namespace

TEST_CASE("tagstream ticks convert to microseconds by the rounded quotient", "[io]") {
  CHECK(msrc12::tick_to_us(0) == 0);
  CHECK(msrc12::tick_to_us(49875) == 1000);  // 49.875 ticks per microsecond
  // 1000 tick / 49875 = 0.02005 us per tick: the remainder decides the rounding.
  CHECK(msrc12::tick_to_us(24) == 0);   // 0.481 us
  CHECK(msrc12::tick_to_us(25) == 1);   // 0.501 us
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::int64_t> ticks(0, 200000000000LL);
  for (int k = 0; k < 1000; ++k) {
    const std::int64_t tick = ticks(rng);
    const long double exact = static_cast<long double>(tick) * 1000 / 49875;
    CHECK(std::abs(static_cast<long double>(msrc12::tick_to_us(tick)) - exact) <= 0.5L);
  }
  CHECK(msrc12::tick_to_us(msrc12::max_tick) > 0);  // no overflow at the limit
}

TEST_CASE("skeleton csv rows read back with no-skeleton rows flagged", "[io]") {
  temp_dir tmp;
  write_text(tmp / "r.csv", csv_text(5, 2000000, {1, 4}) + "\n");
  const auto r = msrc12::read_skeleton_csv(tmp / "r.csv");
  REQUIRE(r.frames.size() == 5);
  CHECK(r.tracked_count() == 3);
  CHECK_FALSE(r.frames[1].tracked);
  CHECK(r.frames[2].tracked);
  CHECK(r.frames[3].time_us == 2000000 + 3 * 33333);
  for (int j = 0; j < 20; ++j) CHECK((r.frames[3].joints[j] - joint_at(3, j)).norm() < 1e-6);
}

TEST_CASE("malformed skeleton csv fails with file and line", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "bad.csv";
  const std::string good = csv_text(2);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(tmp / "none.csv"), Contains("none.csv") && Contains("not found"));
  write_text(p, "");
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("bad.csv") && Contains("empty"));
  write_text(p, good + "3000000 1 2 3\n");
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 3") && Contains("81 fields") && Contains("got 4"));
  write_text(p, good + good.substr(0, good.find('\r')) + " 7\n");
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 3") && Contains("more than 81"));
  std::string word = good;
  word.replace(word.find(' ', 12) + 1, 8, "abcdefgh");
  write_text(p, word);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 1") && Contains("not a finite number"));
  write_text(p, "12.5e3" + good.substr(good.find(' ')));
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 1") && Contains("not an integer"));
  write_text(p, good + csv_text(1, 1000000));  // repeats the first row's time
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 3") && Contains("does not increase"));
  std::string behind = csv_text(1);
  behind.replace(behind.find(" 2.000000 "), 10, " -2.00000 ");
  write_text(p, behind);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 1") && Contains("hip_centre") && Contains("z > 0"));
}

TEST_CASE("a row with a joint at z = 0 is read as no skeleton when skipping bad rows", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "zero.csv";
  std::string text = csv_text(5);
  // Row 3 (line 3): the hip centre at z = 0, the other joints tracked.
  std::size_t at = 0;
  for (int line = 1; line < 3; ++line) at = text.find('\n', at) + 1;
  const std::size_t z = text.find(" 2.000000 ", at);
  REQUIRE(z < text.find('\n', at));
  text.replace(z, 10, " 0.000000 ");
  write_text(p, text);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 3") && Contains("hip_centre"));
  const auto r = msrc12::read_skeleton_csv(p, msrc12::bad_row::skip);
  REQUIRE(r.frames.size() == 5);
  CHECK(r.skipped_lines == std::vector<long>{3});
  CHECK_FALSE(r.frames[2].tracked);
  CHECK(r.frames[2].joints[7] == Eigen::Vector3d::Zero());
  CHECK(r.tracked_count() == 4);
  CHECK((r.frames[3].joints[7] - joint_at(3, 7)).norm() < 1e-6);
}

TEST_CASE("converting pairs names without regard to case and skips rows with a joint at z = 0", "[io]") {
  temp_dir tmp;
  const auto data = tmp / "data";
  fs::create_directories(data);
  // As published: the csv says P2_1_2A_p12, its tagstream p2_1_2A_p12.  Row 10 of the
  // recording has the hip centre at z = 0, far from the action point at row 60.
  std::string text = csv_text(120, 1000000);
  std::size_t at = 0;
  for (int line = 1; line < 11; ++line) at = text.find('\n', at) + 1;
  text.replace(text.find(" 2.000000 ", at), 10, " 0.000000 ");
  write_text(data / "P2_1_2A_p12.csv", text);
  write_text(data / "p2_1_2A_p12.tagstream", "XQPCTick;Tag\n" + std::to_string(tick_for(1000000 + 33333 * 60)) + ";G2 Duck\n");
  const auto out = tmp / "out";
  const auto rep = msrc12::convert_dataset(data, out, {});
  CHECK(rep.errors.empty());
  REQUIRE(rep.written);
  CHECK(rep.sequences == 1);
  CHECK(rep.samples == 1);
  CHECK(rep.skipped_rows == 1);
  REQUIRE(rep.warnings.size() == 1);
  CHECK_THAT(rep.warnings[0], Contains("P2_1_2A_p12.csv") && Contains("1 of 120 rows") && Contains("line 11"));
  const auto m = kintraj::io::read_manifest(out / "manifest.csv");
  REQUIRE(m.entries.size() == 1);
  CHECK(m.entries[0].source == "P2_1_2A_p12_01.csv");
  CHECK(m.entries[0].subject == "p12");
  CHECK(m.entries[0].gesture == "G2");
  // Two csv files whose names differ only by case cannot be paired: named, nothing written.
  write_text(data / "p2_1_2a_p12.csv", text);
  const auto clash = msrc12::convert_dataset(data, tmp / "out2", {});
  CHECK_FALSE(clash.written);
  REQUIRE(clash.errors.size() == 1);
  CHECK_THAT(clash.errors[0], Contains("P2_1_2A_p12.csv") && Contains("p2_1_2a_p12.csv") && Contains("but for case"));
}

TEST_CASE("tagstreams read and reject malformed lines with line numbers", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "t.tagstream";
  write_text(p, "XQPCTick;Tag\r\n49875000;G3 Push right\r\n\r\n99750000;G3 Push right\r\n");
  const auto a = msrc12::read_tagstream(p);
  REQUIRE(a.size() == 2);
  CHECK(a[0].time_us == 1000000);
  CHECK(a[1].time_us == 2000000);
  CHECK(a[1].gesture == 3);
  CHECK(a[1].tag == "G3 Push right");
  CHECK(a[1].line == 4);
  write_text(p, "XQPCTick;Tag\n");
  CHECK(msrc12::read_tagstream(p).empty());
  write_text(p, "");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("t.tagstream") && Contains("empty"));
  write_text(p, "Tick;Tag\n1;G1\n");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("line 1") && Contains("header"));
  write_text(p, "XQPCTick;Tag\n1;G1 x\n123 G1\n");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("line 3") && Contains("';'"));
  write_text(p, "XQPCTick;Tag\n-5;G1 x\n");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("line 2") && Contains("tick"));
  write_text(p, "XQPCTick;Tag\n99999999999999999999;G1 x\n");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("line 2") && Contains("tick"));
  write_text(p, "XQPCTick;Tag\n10;G13 x\n");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("line 2") && Contains("1-12"));
  write_text(p, "XQPCTick;Tag\n10;Kick\n");
  CHECK_THROWS_WITH(msrc12::read_tagstream(p), Contains("line 2") && Contains("G<n>"));
}

TEST_CASE("file names give subject, gesture and instruction", "[io]") {
  const auto a = msrc12::parse_file_name("dir/P1_2_12A_p19.csv");
  CHECK(a.subject == "p19");
  CHECK(a.gesture == 12);
  CHECK(a.instruction == "1_2A");
  const auto b = msrc12::parse_file_name("P2_1_3_p04.tagstream");
  CHECK(b.gesture == 3);
  CHECK(b.instruction == "2_1");
  for (const char* bad : {"P1_2_12A.csv", "P1_2_x_p19.csv", "P1_2_13_p19.csv", "Q1_2_3_p1.csv", "P1_2_3_px.csv"})
    CHECK_THROWS_WITH(msrc12::parse_file_name(bad), Contains(bad));
}

TEST_CASE("the nearest frame breaks ties toward the earlier frame", "[io]") {
  const auto r = make_recording(4);  // rows at 1000000 + 33333 k
  CHECK(msrc12::nearest_frame(r, 0) == 0);
  CHECK(msrc12::nearest_frame(r, 1000000 + 16666) == 0);
  CHECK(msrc12::nearest_frame(r, 1000000 + 16667) == 1);
  CHECK(msrc12::nearest_frame(r, 1000000 + 33333) == 1);
  CHECK(msrc12::nearest_frame(r, 99999999) == 3);
  temp_dir tmp;
  write_text(tmp / "r.csv", "0" + csv_text(1).substr(7) + "10" + csv_text(1).substr(7));
  CHECK(msrc12::nearest_frame(msrc12::read_skeleton_csv(tmp / "r.csv"), 5) == 0);
}

TEST_CASE("cutting a window keeps the joint values and clips at the edges", "[io]") {
  const auto r = make_recording(100);
  msrc12::cut_options o;  // 30 before, 30 after
  const auto mid = msrc12::cut_instance(r, 50, o);
  REQUIRE(mid.ok());
  CHECK(mid.first_frame == 20);
  CHECK(mid.frame_count == 61);
  REQUIRE(mid.tracks.size() == 20);
  for (int j = 0; j < 20; ++j) {
    CHECK(mid.tracks[j].id == j);
    CHECK(mid.tracks[j].start_frame == 20);
    REQUIRE(mid.tracks[j].size() == 61);
    CHECK(mid.tracks[j].pixels.empty());
    for (int i = 0; i < 61; ++i) CHECK((mid.tracks[j].points[i] - joint_at(20 + i, j)).norm() < 1e-6);
  }
  const auto start = msrc12::cut_instance(r, 3, o);
  CHECK(start.first_frame == 0);
  CHECK(start.frame_count == 34);
  const auto end = msrc12::cut_instance(r, 95, o);
  CHECK(end.first_frame == 65);
  CHECK(end.frame_count == 35);
  o.joints.assign(msrc12::upper_body_joints.begin(), msrc12::upper_body_joints.end());
  const auto upper = msrc12::cut_instance(r, 50, o);
  REQUIRE(upper.tracks.size() == 12);
  CHECK(upper.tracks.back().id == 11);
  o.before = -1;
  CHECK_THROWS_AS(msrc12::cut_instance(r, 50, o), kintraj::invalid_argument);
}

TEST_CASE("rows without skeleton and long time steps split the window", "[io]") {
  msrc12::cut_options o;
  o.before = 10;
  o.after = 10;
  o.min_frames = 5;
  SECTION("the run holding the action point is kept") {
    const auto r = make_recording(60, {25, 33});
    const auto c = msrc12::cut_instance(r, 30, o);  // window 20-40, runs 20-24, 26-32, 34-40
    REQUIRE(c.ok());
    CHECK(c.first_frame == 26);
    CHECK(c.frame_count == 7);
    CHECK(c.tracks[0].size() == 7);
  }
  SECTION("an action point without skeleton takes the nearest run") {
    const auto r = make_recording(60, {29, 30, 31});
    const auto c = msrc12::cut_instance(r, 30, o);  // runs 20-28 and 32-40, both 2 away: the earlier
    REQUIRE(c.ok());
    CHECK(c.first_frame == 20);
    CHECK(c.frame_count == 9);
    const auto later = msrc12::cut_instance(make_recording(60, {28, 29, 30, 31}), 30, o);
    CHECK(later.first_frame == 32);  // 32-40 is 2 away, 20-27 is 3 away
  }
  SECTION("a time gap breaks the run") {
    const auto r = make_recording(60, {}, {{27, 500000}});  // half a second lost before row 27
    const auto c = msrc12::cut_instance(r, 30, o);
    REQUIRE(c.ok());
    CHECK(c.first_frame == 27);
    CHECK(c.frame_count == 14);
  }
  SECTION("too short or empty runs drop the sample") {
    o.min_frames = 6;
    const auto r = make_recording(60, {27, 33});
    const auto c = msrc12::cut_instance(r, 30, o);  // the run 28-32 holds the action point: 5 frames
    CHECK_FALSE(c.ok());
    CHECK_THAT(c.dropped, Contains("only 5 consecutive") && Contains("fewer than 6"));
    std::vector<int> all(60);
    for (int i = 0; i < 60; ++i) all[i] = i;
    const auto none = msrc12::cut_instance(make_recording(60, all), 30, o);
    CHECK_THAT(none.dropped, Contains("no skeleton"));
    CHECK(none.tracks.empty());
  }
}

TEST_CASE("converting a small dataset writes samples and the manifest", "[io]") {
  temp_dir tmp;
  const auto data = tmp / "data";
  fs::create_directories(data);
  // Two people; instance 2 of p01 falls on rows without skeleton and is dropped.
  std::vector<int> hole;
  for (int i = 40; i < 120; ++i) hole.push_back(i);
  write_text(data / "P1_1_4_p01.csv", csv_text(120, 1000000, hole));
  write_text(data / "P1_1_4_p01.tagstream", "XQPCTick;Tag\n" + std::to_string(tick_for(1000000 + 33333 * 30)) +
                                                ";G4 Goggles\n" + std::to_string(tick_for(1000000 + 33333 * 80)) +
                                                ";G4 Goggles\n");
  write_text(data / "P2_1_11A_p02.csv", csv_text(50, 5000000));
  write_text(data / "P2_1_11A_p02.tagstream", "XQPCTick;Tag\n" + std::to_string(tick_for(5000000 + 33333 * 45)) +
                                                  ";G11 Beat both\n");
  const auto out = tmp / "out";
  msrc12::convert_options o;
  const auto rep = msrc12::convert_dataset(data, out, o);
  CHECK(rep.errors.empty());
  REQUIRE(rep.written);
  CHECK(rep.sequences == 2);
  CHECK(rep.action_points == 3);
  CHECK(rep.samples == 2);
  REQUIRE(rep.dropped.size() == 1);
  CHECK_THAT(rep.dropped[0], Contains("P1_1_4_p01.tagstream, line 3") && Contains("no skeleton"));
  const auto m = kintraj::io::read_manifest(out / "manifest.csv");
  CHECK(m.kind == kintraj::io::manifest_kind::tracks);
  REQUIRE(m.entries.size() == 2);
  CHECK(m.entries[0].source == "P1_1_4_p01_01.csv");
  CHECK(m.entries[0].subject == "p01");
  CHECK(m.entries[0].gesture == "G4");
  CHECK(m.entries[1].source == "P2_1_11A_p02_01.csv");
  CHECK(m.entries[1].gesture == "G11");
  const auto t = kintraj::io::read_trajectories(m.resolve(m.entries[1]));
  REQUIRE(t.size() == 20);
  CHECK(t[0].start_frame == 15);  // action point at row 45, clipped at the last row 49
  CHECK(t[0].size() == 35);
  CHECK((t[7].points[0] - joint_at(15, 7)).norm() < 1e-6);
}

TEST_CASE("converting reports unpaired and bad files and then writes nothing", "[io]") {
  temp_dir tmp;
  const auto data = tmp / "data";
  fs::create_directories(data);
  write_text(data / "P1_1_1_p01.csv", csv_text(80));
  write_text(data / "P1_1_1_p01.tagstream", "XQPCTick;Tag\n" + std::to_string(tick_for(1000000 + 33333 * 40)) + ";G1 Lift\n");
  write_text(data / "P1_1_2_p01.csv", csv_text(80));
  write_text(data / "P1_1_3_p01.tagstream", "XQPCTick;Tag\n1;G3 x\n");
  write_text(data / "P1_1_5_p01.csv", csv_text(80));
  write_text(data / "P1_1_5_p01.tagstream", "XQPCTick;Tag\n" + std::to_string(tick_for(1000000)) + ";G6 Shoot\n");
  write_text(data / "P1_1_6_p01.csv", csv_text(80));
  write_text(data / "P1_1_6_p01.tagstream", "XQPCTick;Tag\n" + std::to_string(tick_for(9000000)) + ";G6 Shoot\n");
  msrc12::convert_options o;
  const auto rep = msrc12::convert_dataset(data, tmp / "out", o);
  CHECK_FALSE(rep.written);
  CHECK_FALSE(fs::exists(tmp / "out"));
  REQUIRE(rep.errors.size() == 4);
  std::string all;
  for (const auto& e : rep.errors) all += e + "\n";
  CHECK_THAT(all, Contains("P1_1_2_p01.csv: no matching P1_1_2_p01.tagstream"));
  CHECK_THAT(all, Contains("P1_1_3_p01.tagstream: no matching P1_1_3_p01.csv"));
  CHECK_THAT(all, Contains("P1_1_5_p01.tagstream, line 2") && Contains("file name says gesture 5"));
  CHECK_THAT(all, Contains("P1_1_6_p01.tagstream, line 2") && Contains("outside the recording"));
  o.skip_bad = true;
  const auto partial = msrc12::convert_dataset(data, tmp / "out", o);
  CHECK(partial.written);
  CHECK(partial.samples == 1);
  CHECK(kintraj::io::read_manifest(tmp / "out" / "manifest.csv").entries.size() == 1);
  CHECK_THROWS_WITH(msrc12::convert_dataset(tmp / "nowhere", tmp / "o2", o), Contains("nowhere") && Contains("not found"));
  CHECK_THROWS_WITH(msrc12::convert_dataset(tmp / "out" / "..", tmp / "o2", o), Contains("no MSRC-12"));
}

TEST_CASE("the shared MSRC-12 subset converts completely", "[io]") {
  auto dir = kintraj::testing_support::data_path("msrc12-subset/data");
  if (!dir) return;
  temp_dir tmp;
  msrc12::convert_options o;
  const auto rep = msrc12::convert_dataset(*dir, tmp / "out", o);
  INFO(rep.errors.size() << " errors");
  CHECK(rep.errors.empty());
  REQUIRE(rep.written);
  CHECK(rep.sequences == 72);
  CHECK(rep.action_points == 769);
  CHECK(rep.subjects.size() == 9);
  CHECK(rep.gestures.size() == 12);
  CHECK(rep.samples + rep.dropped.size() == rep.action_points);
  // Instances are dropped only where the window holds no usable skeleton.
  for (const auto& d : rep.dropped) CHECK_THAT(d, Contains("no skeleton") || Contains("consecutive"));
  CHECK(rep.dropped.size() < 20);
  const auto m = kintraj::io::read_manifest(tmp / "out" / "manifest.csv");
  CHECK(m.entries.size() == rep.samples);
  CHECK(m.subjects().size() == 9);
  CHECK(m.gestures().size() == 12);
  // One sample read back: 20 joints, equal lengths, a person 1-4 m from the sensor.
  const auto t = kintraj::io::read_trajectories(m.resolve(m.entries[m.entries.size() / 2]));
  REQUIRE(t.size() == 20);
  for (const auto& tr : t) {
    CHECK(tr.size() == t[0].size());
    CHECK(tr.start_frame == t[0].start_frame);
    for (const auto& p : tr.points) CHECK((p.z() > 1.0 && p.z() < 4.0));
  }
}

TEST_CASE("skeleton csv times outside 0 to max_time_us are rejected", "[io]") {
  // Found by fuzz_msrc12_convert: a time near INT64_MIN overflowed the window check of
  // convert_dataset (front time - slack).
  temp_dir tmp;
  const auto p = tmp / "P1_1_5_p01.csv";
  const std::string row = csv_text(1);
  const std::string joints = row.substr(row.find(' '));
  write_text(p, "-1" + joints);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 1") && Contains("outside 0-"));
  write_text(p, "-9223372036854775807" + joints + "0" + joints);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 1") && Contains("outside 0-"));
  write_text(p, std::to_string(msrc12::max_time_us + 1) + joints);
  CHECK_THROWS_WITH(msrc12::read_skeleton_csv(p), Contains("line 1") && Contains("outside 0-"));
  write_text(p, "0" + joints + std::to_string(msrc12::max_time_us) + joints);
  const auto r = msrc12::read_skeleton_csv(p);
  REQUIRE(r.frames.size() == 2);
  CHECK(msrc12::nearest_frame(r, msrc12::max_time_us) == 1);
  CHECK(msrc12::nearest_frame(r, 0) == 0);
}
