#include "kintraj/io/frame_io.hpp"

#include "kintraj/io/camera_io.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;

namespace {
kintraj::rgbd_frame random_frame(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(0, 255);
  std::uniform_real_distribution<float> z(0.5f, 4.f);
  cv::Mat bgr(h, w, CV_8UC3), depth(h, w, CV_16UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(c(rng), c(rng), c(rng));
      depth.at<std::uint16_t>(y, x) = (x + y) % 7 == 0 ? 0 : static_cast<std::uint16_t>(std::lround(z(rng) * 1000));
    }
  return kintraj::make_rgbd_frame(bgr, depth, kintraj::kinect_v1_camera<double>());
}
}  // namespace

TEST_CASE("an RGB-D frame round trips through PNG files exactly", "[io]") {
  temp_dir tmp;
  const auto f = random_frame(32, 24, 1);
  kintraj::io::write_rgbd_frame(tmp / "c.png", tmp / "d.png", f);
  const auto g = kintraj::io::read_rgbd_frame(tmp / "c.png", tmp / "d.png", f.camera);
  REQUIRE(g.width() == 32);
  REQUIRE(g.height() == 24);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      CHECK(g.colour(x, y) == f.colour(x, y));
      CHECK(g.intensity(x, y) == f.intensity(x, y));
      const float a = f.depth_m(x, y), b = g.depth_m(x, y);
      CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
    }
  CHECK_NOTHROW(g.validate());
}

TEST_CASE("frame reading fails clearly on bad files", "[io]") {
  temp_dir tmp;
  const auto f = random_frame(16, 12, 2);
  kintraj::io::write_rgbd_frame(tmp / "c.png", tmp / "d.png", f);
  const auto cam = f.camera;

  SECTION("missing file") {
    CHECK_THROWS_WITH(kintraj::io::read_rgbd_frame(tmp / "c.png", tmp / "nope.png", cam),
                      Catch::Contains("nope.png") && Catch::Contains("not found"));
  }
  SECTION("empty file") {
    std::ofstream(tmp / "empty.png").close();
    CHECK_THROWS_WITH(kintraj::io::read_rgbd_frame(tmp / "empty.png", tmp / "d.png", cam),
                      Catch::Contains("empty.png") && Catch::Contains("empty"));
  }
  SECTION("truncated PNG") {
    std::ifstream in(tmp / "d.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(tmp / "trunc.png", std::ios::binary).write(bytes.data(), 40);
    CHECK_THROWS_WITH(kintraj::io::read_rgbd_frame(tmp / "c.png", tmp / "trunc.png", cam),
                      Catch::Contains("trunc.png") && (Catch::Contains("decode") || Catch::Contains("truncated PNG")));
  }
  SECTION("8-bit depth") {
    cv::imwrite((tmp / "d8.png").string(), cv::Mat(12, 16, CV_8UC1, cv::Scalar(100)));
    CHECK_THROWS_WITH(kintraj::io::read_rgbd_frame(tmp / "c.png", tmp / "d8.png", cam),
                      Catch::Contains("d8.png") && Catch::Contains("16-bit") && Catch::Contains("8-bit"));
  }
  SECTION("sizes differ") {
    cv::imwrite((tmp / "dsmall.png").string(), cv::Mat(10, 16, CV_16UC1, cv::Scalar(1000)));
    CHECK_THROWS_WITH(kintraj::io::read_rgbd_frame(tmp / "c.png", tmp / "dsmall.png", cam),
                      Catch::Contains("dsmall.png") && Catch::Contains("16x10") && Catch::Contains("16x12"));
  }
  SECTION("bad camera") {
    auto bad = cam;
    bad.fy = -3;
    CHECK_THROWS_AS(kintraj::io::read_rgbd_frame(tmp / "c.png", tmp / "d.png", bad), kintraj::invalid_argument);
  }
}

TEST_CASE("the shared TUM frames read with depth scale 5000 and real holes", "[io]") {
  auto dir = kintraj::testing_support::data_path("tum-fr2-desk-pair");
  if (!dir) return;
  const auto cam = kintraj::io::read_camera(*dir / "camera.yaml");
  const auto f = kintraj::io::read_rgbd_frame(*dir / "rgb1.png", *dir / "depth1.png", cam);
  CHECK(f.width() == 640);
  CHECK(f.height() == 480);
  CHECK_NOTHROW(f.validate());
  const double valid = double(f.valid_depth_count()) / (640.0 * 480.0);
  CHECK(valid > 0.4);  // about a third of the pixels are sensor holes
  CHECK(valid < 0.95);
  double zmin = 1e9, zmax = 0;
  for (float z : f.depth_m.pixels())
    if (!std::isnan(z)) zmin = std::min<double>(zmin, z), zmax = std::max<double>(zmax, z);
  CHECK(zmin > 0.3);  // a desk scene seen by a Kinect: metres, not millimetres
  CHECK(zmax < 10.0);
}

TEST_CASE("a PNG truncated at any length or with a flipped byte fails naming the file", "[io]") {
  temp_dir tmp;
  cv::Mat depth(9, 7, CV_16UC1);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(1000 + 37 * x + 11 * y);
  REQUIRE(cv::imwrite((tmp / "good.png").string(), depth));
  std::ifstream in(tmp / "good.png", std::ios::binary);
  const std::string full{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto p = tmp / "bad.png";
  for (std::size_t n = 1; n < full.size(); ++n) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << full.substr(0, n);
    INFO("truncated to " << n << " of " << full.size() << " bytes");
    CHECK_THROWS_WITH(kintraj::io::read_image_file(p), Catch::Contains("bad.png"));
  }
  for (std::size_t i = 8; i < full.size(); i += 3) {
    std::string flipped = full;
    flipped[i] = static_cast<char>(flipped[i] ^ 0x20);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << flipped;
    INFO("byte " << i << " flipped");
    CHECK_THROWS_WITH(kintraj::io::read_image_file(p), Catch::Contains("bad.png"));
  }
  std::ofstream(p, std::ios::binary | std::ios::trunc) << full;
  const cv::Mat back = kintraj::io::read_image_file(p);
  CHECK(cv::norm(back, depth, cv::NORM_INF) == 0);
}

TEST_CASE("only the image formats kintraj names reach the decoders; others fail naming the file", "[io]") {
  temp_dir tmp;
  const auto f = random_frame(16, 12, 3);
  kintraj::io::write_rgbd_frame(tmp / "c.png", tmp / "d.png", f);
  const auto write = [&](const char* name, const std::string& bytes) {
    std::ofstream(tmp / name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return tmp / name;
  };
  // A DICOM preamble (GDCM's reader aborted the process on such input, found by fuzz_frame_pair),
  // a PNG signature with one byte changed, Radiance HDR and plain text: refused before decoding.
  const std::string dicom = std::string(128, '\0') + "DICM" + std::string(60, '\x01');
  const std::string bent_png = std::string("\x89PNG\r+\n\x1a\n", 8) + std::string(40, '\0');
  for (const auto& [name, bytes] : {std::pair{"scan.dcm", dicom}, std::pair{"bent.png", bent_png},
                                    std::pair{"sky.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n")},
                                    std::pair{"notes.png", std::string("just text, no image")}}) {
    const auto p = write(name, bytes);
    CHECK_THROWS_WITH(kintraj::io::read_image_file(p), Catch::Contains(name) && Catch::Contains("not an image kintraj reads"));
    CHECK_THROWS_AS(kintraj::io::read_rgbd_frame(p, tmp / "d.png", f.camera), kintraj::file_error);
  }
  // The formats it names still decode: the frame's colour written as JPEG, TIFF, BMP, PPM and
  // WebP reads back at its size (lossless ones exactly).
  const cv::Mat bgr = kintraj::colour_to_mat_bgr(f);
  for (const char* ext : {".png", ".jpg", ".tif", ".bmp", ".ppm", ".webp"}) {
    const auto p = tmp / (std::string("colour") + ext);
    REQUIRE(cv::imwrite(p.string(), bgr));
    const cv::Mat back = kintraj::io::read_image_file(p);
    CHECK(back.size() == bgr.size());
    const std::string e = ext;
    if (e == ".png" || e == ".tif" || e == ".bmp" || e == ".ppm") CHECK(cv::norm(back, bgr, cv::NORM_INF) == 0);
  }
  CHECK(kintraj::io::detail::sniff_image_format({'P', '5', '\n'}) != nullptr);
  CHECK(kintraj::io::detail::sniff_image_format({'P', '7', '\n'}) == nullptr);
  CHECK(kintraj::io::detail::sniff_image_format({}) == nullptr);
}

namespace {
/// A PNG chunk: length, type, data, CRC.
std::string png_chunk(const std::string& type, const std::string& data) {
  std::string c;
  for (int s = 24; s >= 0; s -= 8) c.push_back(static_cast<char>((data.size() >> s) & 0xff));
  const std::string body = type + data;
  c += body;
  const std::uint32_t crc =
      kintraj::io::detail::png_crc32(reinterpret_cast<const unsigned char*>(body.data()), body.size()) ^ 0xFFFFFFFFu;
  for (int s = 24; s >= 0; s -= 8) c.push_back(static_cast<char>((crc >> s) & 0xff));
  return c;
}
/// A structurally valid PNG whose IHDR announces w x h RGB pixels and whose IDAT holds one
/// zlib-compressed zero byte: a few dozen bytes that would decode to w * h * 3 bytes.
std::string png_bomb(std::uint32_t w, std::uint32_t h) {
  std::string ihdr;
  for (std::uint32_t v : {w, h})
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back(static_cast<char>((v >> s) & 0xff));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB, deflate, no filter, no interlace
  return std::string(reinterpret_cast<const char*>(kintraj::io::detail::png_signature), 8) + png_chunk("IHDR", ihdr) +
         png_chunk("IDAT", std::string("\x78\x9c\x63\x00\x00\x00\x01\x00\x01", 9)) + png_chunk("IEND", "");
}
}  // namespace

TEST_CASE("a PNG decompression bomb is refused from its header, naming the file and the size", "[io]") {
  temp_dir tmp;
  for (const auto& [w, h] : {std::pair<std::uint32_t, std::uint32_t>{100000, 100000}, {9000, 9000}, {2000000000, 1}}) {
    const auto p = tmp / ("bomb_" + std::to_string(w) + ".png");
    std::ofstream(p, std::ios::binary) << png_bomb(w, h);
    CHECK(std::filesystem::file_size(p) < 100);
    CHECK_THROWS_WITH(kintraj::io::read_image_file(p),
                      Catch::StartsWith(p.string()) && Catch::Contains(std::to_string(w) + "x" + std::to_string(h)) &&
                          Catch::Contains("more than the limit"));
  }
  // The limit is a parameter: the same bytes, announced 40 x 30, pass the size check.
  const auto small = tmp / "small.png";
  std::ofstream(small, std::ios::binary) << png_bomb(40, 30);
  CHECK_THROWS_WITH(kintraj::io::read_image_file(small, 40 * 30 - 1), Catch::Contains("40x30"));
  CHECK_THROWS_WITH(kintraj::io::read_image_file(small, 40 * 30), !Catch::Contains("more than the limit"));
}

TEST_CASE("the size is read from the header of every format kintraj decodes", "[io]") {
  // Files made by OpenCV's own encoders; the limit one pixel below their size refuses them
  // naming their size, the limit at their size reads them.
  temp_dir tmp;
  cv::Mat img(30, 41, CV_8UC3, cv::Scalar(10, 120, 200));
  for (const char* ext : {".png", ".jpg", ".tif", ".bmp", ".ppm", ".pgm", ".webp"}) {
    const cv::Mat m = std::string(ext) == ".pgm" ? cv::Mat(30, 41, CV_8UC1, cv::Scalar(9)) : img;
    std::vector<unsigned char> bytes;
    if (!cv::imencode(ext, m, bytes)) {
      WARN("SKIPPED: OpenCV has no encoder for " << ext);
      continue;
    }
    INFO(ext);
    const auto p = tmp / (std::string("img") + ext);
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const auto format = kintraj::io::detail::sniff_image_format(bytes);
    REQUIRE(format != nullptr);
    const auto size = kintraj::io::detail::announced_image_size(bytes, format);
    REQUIRE(size.has_value());
    CHECK(size->first == 41);
    CHECK(size->second == 30);
    CHECK_THROWS_WITH(kintraj::io::read_image_file(p, 41 * 30 - 1), Catch::Contains("41x30"));
    CHECK(kintraj::io::read_image_file(p, 41 * 30).cols == 41);
  }
}

TEST_CASE("write_image_file refuses standard output and encodes by the extension", "[io]") {
  temp_dir tmp;
  const cv::Mat m(5, 6, CV_16UC1, cv::Scalar(1234));
  CHECK_THROWS_WITH(kintraj::io::write_image_file("-", m), Catch::Contains("standard output is not available"));
  CHECK_THROWS_WITH(kintraj::io::write_image_file(tmp / "noext", m), Catch::Contains("noext") && Catch::Contains("cannot write image"));
  kintraj::io::write_image_file(tmp / "d.png", m);
  const cv::Mat r = kintraj::io::read_image_file(tmp / "d.png");
  CHECK(r.type() == CV_16UC1);
  CHECK(r.at<std::uint16_t>(4, 5) == 1234);
}
