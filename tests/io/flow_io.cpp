#include "kintraj/io/flow_io.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/video/tracking.hpp>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

using kintraj::testing_support::slurp;
namespace {
constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();
bool same(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

kintraj::scene_flow_field random_field(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, 0.05f);
  kintraj::scene_flow_field f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x * 3 + y) % 5 != 0) f.set(x, y, {n(rng), n(rng), n(rng)});
  return f;
}
}  // namespace

TEST_CASE("PFM scene flow round trips bit-exactly, NaN included", "[io]") {
  temp_dir tmp;
  const auto f = random_field(13, 7, 1);
  kintraj::io::write_pfm(tmp / "f.pfm", f);
  const auto g = kintraj::io::read_pfm(tmp / "f.pfm");
  REQUIRE(g.width() == 13);
  REQUIRE(g.height() == 7);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 13; ++x) {
      CHECK(same(f.vx(x, y), g.vx(x, y)));
      CHECK(same(f.vy(x, y), g.vy(x, y)));
      CHECK(same(f.vz(x, y), g.vz(x, y)));
    }
}

TEST_CASE("our PFM agrees with OpenCV's independent PFM reader", "[io]") {
  temp_dir tmp;
  const auto f = random_field(9, 6, 2);
  kintraj::io::write_pfm(tmp / "f.pfm", f);
  const cv::Mat m = cv::imread((tmp / "f.pfm").string(), cv::IMREAD_UNCHANGED);
  REQUIRE(m.type() == CV_32FC3);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 9; ++x) {
      const cv::Vec3f v = m.at<cv::Vec3f>(y, x);  // OpenCV returns the file's channels reversed
      CHECK(same(v[2], f.vx(x, y)));
      CHECK(same(v[1], f.vy(x, y)));
      CHECK(same(v[0], f.vz(x, y)));
    }
}

TEST_CASE("the shared Teddy ground truth reads with first pixel (-0.1, 0, 0)", "[io]") {
  auto dir = kintraj::testing_support::data_path("middlebury-teddy");
  if (!dir) return;
  const auto f = kintraj::io::read_pfm(*dir / "gt_scene_flow.pfm");
  CHECK(f.width() == 450);
  CHECK(f.height() == 375);
  CHECK(f.vx(0, 0) == Approx(-0.1f));
  CHECK(f.vy(0, 0) == 0.f);
  CHECK(f.vz(0, 0) == 0.f);
  const auto of = kintraj::io::read_flo(*dir / "gt_optical_flow.flo");
  const cv::Mat ref = cv::readOpticalFlow((*dir / "gt_optical_flow.flo").string());
  REQUIRE(ref.cols == of.u.width());
  for (int y = 0; y < ref.rows; y += 17)
    for (int x = 0; x < ref.cols; x += 13) {
      const cv::Point2f r = ref.at<cv::Point2f>(y, x);
      if (std::abs(r.x) < 1e9f) CHECK(of.u(x, y) == r.x);
      if (std::abs(r.y) < 1e9f) CHECK(of.v(x, y) == r.y);
    }
}

TEST_CASE(".flo optical flow round trips and agrees with OpenCV", "[io]") {
  temp_dir tmp;
  kintraj::optical_flow_field of{kintraj::image<float>(11, 4), kintraj::image<float>(11, 4)};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 11; ++x) of.u(x, y) = 0.25f * x - y, of.v(x, y) = -1.5f * y + x;
  of.u(3, 2) = nan_f;
  kintraj::io::write_flo(tmp / "f.flo", of);
  const auto g = kintraj::io::read_flo(tmp / "f.flo");
  const cv::Mat ref = cv::readOpticalFlow((tmp / "f.flo").string());
  REQUIRE(ref.cols == 11);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 11; ++x) {
      if (x == 3 && y == 2) {
        CHECK(std::isnan(g.u(x, y)));
        CHECK(std::isnan(g.v(x, y)));
        continue;
      }
      CHECK(g.u(x, y) == of.u(x, y));
      CHECK(g.v(x, y) == of.v(x, y));
      CHECK(ref.at<cv::Point2f>(y, x).x == of.u(x, y));
    }
}

TEST_CASE("malformed flow files fail naming the file and the problem", "[io]") {
  temp_dir tmp;
  kintraj::io::write_pfm(tmp / "ok.pfm", random_field(8, 8, 3));
  const std::string bytes = slurp(tmp / "ok.pfm");
  auto write = [&](const std::string& name, const std::string& data) {
    std::ofstream(tmp / name, std::ios::binary) << data;
    return tmp / name;
  };
  CHECK_THROWS_WITH(kintraj::io::read_pfm(tmp / "missing.pfm"), Catch::Contains("missing.pfm") && Catch::Contains("not found"));
  CHECK_THROWS_WITH(kintraj::io::read_pfm(write("trunc.pfm", bytes.substr(0, bytes.size() - 5))),
                    Catch::Contains("trunc.pfm") && Catch::Contains("truncated"));
  CHECK_THROWS_WITH(kintraj::io::read_pfm(write("magic.pfm", "P6\n8 8\n255\n")), Catch::Contains("magic"));
  CHECK_THROWS_WITH(kintraj::io::read_pfm(write("grey.pfm", "Pf\n8 8\n-1\n")), Catch::Contains("single-channel"));
  CHECK_THROWS_WITH(kintraj::io::read_pfm(write("hdr.pfm", "PF\nx 8\n-1\n")), Catch::Contains("header"));
  CHECK_THROWS_WITH(kintraj::io::read_pfm(write("huge.pfm", "PF\n99999999 99999999\n-1\n")), Catch::Contains("header"));
  CHECK_THROWS_WITH(kintraj::io::read_flo(write("short.flo", "PIEH")), Catch::Contains("short.flo") && Catch::Contains("truncated"));
  CHECK_THROWS_WITH(kintraj::io::read_flo(write("bad.flo", "XXXXXXXXXXXXXXXX")), Catch::Contains("magic"));
}

TEST_CASE("a failed write leaves the previous file untouched", "[io]") {
  temp_dir tmp;
  const auto target = tmp / "keep.pfm";
  kintraj::io::write_pfm(target, random_field(4, 4, 4));
  const std::string before = slurp(target);
  CHECK_THROWS(kintraj::io::write_atomically(target, [](const std::filesystem::path& t) {
    std::ofstream(t) << "half";
    throw std::runtime_error("interrupted");
  }));
  CHECK(slurp(target) == before);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(tmp.path())) files += e.is_regular_file();
  CHECK(files == 1);  // no temporary left behind
}

TEST_CASE("a PFM header whose size overflows is rejected before any arithmetic wraps", "[io]") {
  // Found by fuzz_pfm: w * h overflowed long (undefined behaviour) for w = 1.01e17, h = 1000.
  temp_dir tmp;
  std::ofstream(tmp / "f.pfm", std::ios::binary) << "PF\n101000000010000000 1000\n-1\n0000";
  CHECK_THROWS_WITH(kintraj::io::read_pfm(tmp / "f.pfm"), Catch::Contains("f.pfm") && Catch::Contains("malformed PFM header"));
  std::ofstream(tmp / "g.pfm", std::ios::binary) << "PF\n9223372036854775807 9223372036854775807\n-1\n";
  CHECK_THROWS_AS(kintraj::io::read_pfm(tmp / "g.pfm"), kintraj::file_error);
}

TEST_CASE("PFM and .flo headers announcing more than the pixel limit are refused before reading the data", "[io]") {
  temp_dir tmp;
  std::ofstream(tmp / "big.pfm", std::ios::binary) << "PF\n100000 100000\n-1\n0000";
  CHECK_THROWS_WITH(kintraj::io::read_pfm(tmp / "big.pfm"),
                    Catch::Contains("big.pfm") && Catch::Contains("100000x100000") && Catch::Contains("more than the limit"));
  kintraj::io::write_pfm(tmp / "ok.pfm", random_field(8, 6, 3));
  CHECK_THROWS_WITH(kintraj::io::read_pfm(tmp / "ok.pfm", 47), Catch::Contains("8x6"));
  CHECK(kintraj::io::read_pfm(tmp / "ok.pfm", 48).width() == 8);
  const float magic = 202021.25f;
  const std::int32_t wh[2] = {100000, 100000};
  {
    std::ofstream out(tmp / "big.flo", std::ios::binary);
    out.write(reinterpret_cast<const char*>(&magic), 4);
    out.write(reinterpret_cast<const char*>(wh), 8);
  }
  CHECK_THROWS_WITH(kintraj::io::read_flo(tmp / "big.flo"), Catch::Contains("big.flo") && Catch::Contains("100000x100000"));
  kintraj::io::write_flo(tmp / "ok.flo", kintraj::optical_flow_field{kintraj::image<float>(5, 4, 1.f), kintraj::image<float>(5, 4, 2.f)});
  CHECK_THROWS_WITH(kintraj::io::read_flo(tmp / "ok.flo", 19), Catch::Contains("5x4"));
  CHECK(kintraj::io::read_flo(tmp / "ok.flo", 20).u.width() == 5);
}
