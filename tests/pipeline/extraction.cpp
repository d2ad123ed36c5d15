#include "kintraj/pipeline/extraction.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include <catch2/catch.hpp>

#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/testing/synthetic_gestures.hpp"
#include "test_support.hpp"

using namespace kintraj;
using kintraj::testing_support::slurp;
using kintraj::testing_support::temp_dir;
using kintraj::testing_support::write_text;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

// A dataset of `n` small "video" files: the file's first number picks the synthetic gesture
// and seed; a file holding "bad" cannot be processed.
io::manifest make_dataset(const fs::path& root, int n) {
  fs::create_directories(root / "videos");
  io::manifest m;
  m.kind = io::manifest_kind::tracks;
  m.root = root;
  for (int i = 0; i < n; ++i) {
    const std::string name = "videos/v" + std::to_string(i) + ".txt";
    write_text(root / name, std::to_string(i) + "\n");
    m.entries.push_back({name, "s" + std::to_string(i % 3), "g" + std::to_string(i % 2)});
  }
  return m;
}

pipeline::trajectory_provider fake_provider() {
  return {"fake",
          [](const fs::path& p) {
            const std::string text = slurp(p);
            if (text.rfind("bad", 0) == 0) throw file_error(p, "cannot decode frame 3, truncated");
            const int i = std::stoi(text);
            return testing::synthetic_gesture_video(i % 2, 1000u + static_cast<unsigned>(i));
          },
          {}};
}

// Two channels: tracks with even and odd ids (so the channel column is exercised).
learn::video_features describe(const std::vector<trajectory>& tracks) {
  const auto f = kinematics::make_paper_descriptor();
  std::vector<trajectory> even, odd;
  for (const auto& t : tracks) (t.id % 2 ? odd : even).push_back(t);
  return {{kinematics::descriptor_matrix(f, even), kinematics::descriptor_matrix(f, odd)}};
}

std::map<std::string, std::string> folder_bytes(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out[e.path().filename().string()] = slurp(e.path());
  return out;
}

const std::string settings = "features=kin|fps=30|codebook_input=paper8";

}  // namespace

TEST_CASE("shards are I/N with I < N and partition the manifest", "[pipeline]") {
  const auto s = pipeline::shard_spec::parse("2/3");
  CHECK(s.index == 2);
  CHECK(s.count == 3);
  for (const char* bad : {"3/3", "1", "a/b", "-1/2", "1/0", "1/2/3", ""})
    CHECK_THROWS_WITH(pipeline::shard_spec::parse(bad), Contains("shard"));
  for (std::size_t n = 1; n <= 5; ++n)
    for (std::size_t i = 0; i < 17; ++i) {
      int owners = 0;
      for (std::size_t k = 0; k < n; ++k) owners += pipeline::shard_spec{k, n}.owns(i);
      CHECK(owners == 1);
    }
}

TEST_CASE("extraction writes one .npy and one row per video and an index once all are done", "[pipeline]") {
  temp_dir tmp;
  const auto m = make_dataset(tmp.path(), 6);
  pipeline::extraction_folder out(tmp / "x", settings);
  const auto s0 = pipeline::extract(m, fake_provider(), describe, out, pipeline::shard_spec::parse("0/2"));
  CHECK(s0.owned == 3);
  CHECK(s0.computed == 3);
  CHECK_FALSE(s0.index_written);  // shard 1 has not run
  CHECK_THROWS_WITH(pipeline::read_extracted(tmp / "x"), Contains("no index.csv") && Contains("3 of 6 videos are not extracted"));
  const auto s1 = pipeline::extract(m, fake_provider(), describe, out, pipeline::shard_spec::parse("1/2"), 2);
  CHECK(s1.computed == 3);
  CHECK(s1.index_written);
  const auto d = pipeline::read_extracted(tmp / "x", settings);
  REQUIRE(d.videos.size() == 6);
  CHECK(d.failed.empty());
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(d.sources[i] == m.entries[i].source.string());
    CHECK(d.subjects[i] == m.entries[i].subject);
    CHECK(d.gestures[i] == m.entries[i].gesture);
    // The descriptors read back are the ones the describer made, channel by channel.
    const auto truth = describe(fake_provider().tracks(m.resolve(m.entries[i])));
    REQUIRE(d.videos[i].channels.size() == 2);
    for (std::size_t c = 0; c < 2; ++c) CHECK(d.videos[i].channels[c] == truth.channels[c]);
  }
  const std::string index = slurp(tmp / "x" / "index.csv");
  CHECK(index.rfind(std::string(pipeline::index_header) + "\n", 0) == 0);
  CHECK(index.find("videos/v3.txt,s0,g1,") != std::string::npos);
}

TEST_CASE("shards run at once give the same bytes as one process, whatever the jobs", "[pipeline]") {
  temp_dir tmp;
  const auto m = make_dataset(tmp.path(), 7);
  {
    pipeline::extraction_folder one(tmp / "one", settings);
    pipeline::extract(m, fake_provider(), describe, one, {}, 1);
  }
  std::vector<std::thread> shards;
  for (std::size_t k = 0; k < 3; ++k)
    shards.emplace_back([&, k] {
      pipeline::extraction_folder out(tmp / "three", settings);
      pipeline::extract(m, fake_provider(), describe, out, {k, 3}, 2);
    });
  for (auto& t : shards) t.join();
  // The last shards may have finished together, none seeing all rows: reading the folder
  // completes the index from the rows (and a re-run of any shard would too).
  CHECK(pipeline::read_extracted(tmp / "three", settings).videos.size() == 7);
  CHECK(folder_bytes(tmp / "one") == folder_bytes(tmp / "three"));
  CHECK(folder_bytes(tmp / "one").size() == 2 * 7 + 3);  // .npy + .row per video, settings, manifest, index
  pipeline::extraction_folder three(tmp / "three", settings);
  const auto again = pipeline::extract(m, fake_provider(), describe, three, {0, 3});
  CHECK(again.reused == again.owned);
  CHECK(again.index_written);
  CHECK(folder_bytes(tmp / "one") == folder_bytes(tmp / "three"));
}

TEST_CASE("a re-run redoes only what changed, and a bad video is recorded as failed while the rest go on", "[pipeline]") {
  temp_dir tmp;
  auto m = make_dataset(tmp.path(), 5);
  write_text(tmp / "videos" / "v2.txt", "bad\n");
  pipeline::extraction_folder out(tmp / "x", settings);
  const auto first = pipeline::extract(m, fake_provider(), describe, out, {}, 2);
  CHECK(first.computed == 4);
  CHECK(first.failed == 1);
  REQUIRE(first.failures.size() == 1);
  CHECK(first.failures[0].first == "videos/v2.txt");
  CHECK_THAT(first.failures[0].second, Contains("truncated"));
  CHECK(first.index_written);
  const auto d = pipeline::read_extracted(tmp / "x");
  CHECK(d.videos.size() == 4);
  REQUIRE(d.failed.size() == 1);
  CHECK(d.failed[0].video == "videos/v2.txt");
  CHECK(d.failed[0].error.find(',') == std::string::npos);  // the index stays one field per column

  // Nothing changed: everything ok is reused, the failed video is tried again.
  const auto second = pipeline::extract(m, fake_provider(), describe, out);
  CHECK(second.reused == 4);
  CHECK(second.failed == 1);
  // The bad video mended and another one changed on disk: those two are redone.
  write_text(tmp / "videos" / "v2.txt", "2\n");
  write_text(tmp / "videos" / "v4.txt", "14\n");
  const auto third = pipeline::extract(m, fake_provider(), describe, out);
  CHECK(third.reused == 3);
  CHECK(third.computed == 2);
  CHECK(third.failed == 0);
  CHECK(pipeline::read_extracted(tmp / "x").videos.size() == 5);
  // A row deleted (a shard killed before writing it) is redone, and the index follows.
  fs::remove(tmp / "x" / (pipeline::extraction_folder::stem("videos/v1.txt") + ".row"));
  const auto fourth = pipeline::extract(m, fake_provider(), describe, out);
  CHECK(fourth.computed == 1);
  CHECK(fourth.index_written);
}

TEST_CASE("a folder extracted with other settings is refused, naming what differs", "[pipeline]") {
  temp_dir tmp;
  pipeline::extraction_folder a(tmp / "x", settings);
  CHECK_THROWS_WITH(pipeline::extraction_folder(tmp / "x", "features=kin|fps=10|codebook_input=paper8"),
                    Contains("settings.txt") && Contains("fps: 30 there, 10 now"));
  CHECK_THROWS_WITH(pipeline::extraction_folder(tmp / "x", "features=kin|fps=30"), Contains("codebook_input: paper8 there, (none) now"));
  CHECK_NOTHROW(pipeline::extraction_folder(tmp / "x", settings));
}

TEST_CASE("video stamps change with a frame's size or time and skip temporaries", "[pipeline]") {
  temp_dir tmp;
  fs::create_directories(tmp / "seq" / "rgb");
  write_text(tmp / "seq" / "rgb" / "0.png", "abc");
  write_text(tmp / "seq" / "camera.yaml", "xy");
  const auto a = pipeline::stamp_of(tmp / "seq");
  CHECK(a.bytes == 5);
  // Unix time in nanoseconds: within a day of now.
  const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  CHECK(std::abs(static_cast<double>(now_ns - a.mtime_ns)) < 86400e9);
  write_text(tmp / "seq" / "rgb" / ".0.png.kintraj-tmp-0123456789abcdef", "junk junk");
  CHECK(pipeline::stamp_of(tmp / "seq") == a);
  write_text(tmp / "seq" / "rgb" / "0.png", "abcd");
  CHECK(pipeline::stamp_of(tmp / "seq").bytes == 6);
  CHECK_THROWS_WITH(pipeline::stamp_of(tmp / "none"), Contains("none") && Contains("not found"));
}

TEST_CASE("descriptor arrays keep channels through the channel column", "[pipeline]") {
  learn::video_features v{{Eigen::MatrixXd::Random(3, 8), Eigen::MatrixXd(0, 8), Eigen::MatrixXd::Random(2, 8)}};
  const auto a = pipeline::features_to_array(v);
  CHECK(a.rows() == 5);
  CHECK(a.cols() == 9);
  const auto back = pipeline::features_from_array(a, 3);
  REQUIRE(back.channels.size() == 3);
  CHECK(back.channels[0] == v.channels[0]);
  CHECK(back.channels[1].rows() == 0);
  CHECK(back.channels[2] == v.channels[2]);
  CHECK_THROWS_AS(pipeline::features_from_array(a, 2), kintraj::invalid_argument);
}

TEST_CASE("predict_extracted predicts each video as the classifier does and counts those naming their gesture", "[pipeline]") {
  temp_dir tmp;
  const auto m = make_dataset(tmp.path(), 8);
  pipeline::extraction_folder out(tmp / "x", settings);
  REQUIRE(pipeline::extract(m, fake_provider(), describe, out).index_written);
  auto d = pipeline::read_extracted(tmp / "x", settings);
  REQUIRE(d.videos.size() == 8);
  learn::classifier_params cp;
  cp.codebook.k = 6;
  cp.c_grid = {1};
  std::vector<const learn::video_features*> v;
  std::vector<int> y;
  for (std::size_t i = 0; i < d.videos.size(); ++i) {
    v.push_back(&d.videos[i]);
    y.push_back(d.gestures[i] == "g1" ? 1 : 0);
  }
  learn::bow_classifier c(cp);
  c.fit(v, y, {"g0", "g1"});
  d.gestures[3] = "g7";  // a gesture the classifier does not know: never predicted right
  const auto p = pipeline::predict_extracted(c, d);
  REQUIRE(p.predicted.size() == d.videos.size());
  std::size_t right = 0;
  for (std::size_t i = 0; i < d.videos.size(); ++i) {
    CHECK(p.predicted[i] == c.class_names()[static_cast<std::size_t>(c.predict(d.videos[i]).label)]);
    right += p.predicted[i] == d.gestures[i];
  }
  CHECK(p.right == right);
  CHECK(p.right > 0);  // trained on these videos: most are right, so the count counts something
  CHECK(p.right < d.videos.size());
  d.videos.clear();
  d.gestures.clear();
  const auto none = pipeline::predict_extracted(c, d);
  CHECK(none.predicted.empty());
  CHECK(none.right == 0);
}

TEST_CASE("for_each_video visits every item once on its workers and passes the first error on", "[pipeline]") {
  for (const int jobs : {1, 2, 5}) {
    std::vector<std::atomic<int>> seen(23);
    pipeline::for_each_video(seen.size(), jobs, [&](std::size_t i) { ++seen[i]; });
    for (const auto& s : seen) CHECK(s == 1);
  }
  std::atomic<int> calls{0};
  // Items after the bad one take 5 ms, so the other worker cannot drain all 50 while the first
  // throws (the first throw of a process can take a millisecond: unwind tables are loaded).
  CHECK_THROWS_WITH(pipeline::for_each_video(50, 2, [&](std::size_t i) {
                      ++calls;
                      if (i == 3) throw kintraj::file_error("v3", "bad frame");
                      if (i > 3) std::this_thread::sleep_for(std::chrono::milliseconds(5));
                    }),
                    Contains("v3") && Contains("bad frame"));
  CHECK(calls < 50);  // the workers stopped taking new items
  CHECK_THROWS_AS(pipeline::for_each_video(3, 0, [](std::size_t) {}), kintraj::invalid_argument);
}
