#include "kintraj/io/sequence.hpp"

#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include <catch2/catch.hpp>

#include "kintraj/io/vector_frame_source.hpp"
#include "kintraj/testing/frame_source_laws.hpp"
#include "test_support.hpp"

using kintraj::testing_support::temp_dir;
namespace io = kintraj::io;
namespace fs = std::filesystem;
using Catch::Contains;

using kintraj::testing_support::write_text;
namespace {
// A frame built from 8-bit colour and 16-bit depth, so a PNG round trip is exact.
kintraj::rgbd_frame random_sequence_frame(int w, int h, unsigned seed, double depth_scale = 1000) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(0, 255);
  std::uniform_real_distribution<double> z(0.5, 4.0);
  cv::Mat bgr(h, w, CV_8UC3), depth(h, w, CV_16UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(c(rng), c(rng), c(rng));
      depth.at<std::uint16_t>(y, x) =
          (x * 3 + y + seed) % 5 == 0 ? 0 : static_cast<std::uint16_t>(std::lround(z(rng) * depth_scale / 8));
    }
  auto cam = kintraj::kinect_v1_camera<double>().scaled(w / 640.0);  // principal point inside the frame
  cam.depth_scale = depth_scale;
  return kintraj::make_rgbd_frame(bgr, depth, cam);
}

std::vector<kintraj::rgbd_frame> random_frames(int n, int w, int h, double depth_scale = 1000) {
  std::vector<kintraj::rgbd_frame> fs;
  for (int i = 0; i < n; ++i) fs.push_back(random_sequence_frame(w, h, 100 + i, depth_scale));
  return fs;
}

void require_same_pixels(const kintraj::rgbd_frame& a, const kintraj::rgbd_frame& b) {
  REQUIRE(a.width() == b.width());
  REQUIRE(a.height() == b.height());
  int bad = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float za = a.depth_m(x, y), zb = b.depth_m(x, y);
      const bool same_depth = (std::isnan(za) && std::isnan(zb)) || za == zb;
      bad += !(a.colour(x, y) == b.colour(x, y) && a.intensity(x, y) == b.intensity(x, y) && same_depth);
    }
  CHECK(bad == 0);
}


// A TUM layout: frame i at colour time 1000 + i/30 s, depth 4 ms later; returns the folder.
void write_tum(const fs::path& dir, const std::vector<kintraj::rgbd_frame>& frames, bool extra_colour = false) {
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  std::string rgb = "# colour images\n# file: 'test'\n# timestamp filename\n", depth = "# depth maps\n";
  char line[128];
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double tc = 1000 + i / 30.0, td = tc + 0.004;
    char cn[64], dn[64];
    std::snprintf(cn, sizeof cn, "rgb/%.6f.png", tc);
    std::snprintf(dn, sizeof dn, "depth/%.6f.png", td);
    io::write_rgbd_frame(dir / cn, dir / dn, frames[i]);
    std::snprintf(line, sizeof line, "%.6f %s\n", tc, cn);
    rgb += line;
    std::snprintf(line, sizeof line, "%.6f %s\n", td, dn);
    depth += line;
  }
  if (extra_colour) {  // a colour image 100 ms after the last, with no depth near it
    const double tc = 1000 + frames.size() / 30.0 + 0.1;
    char cn[64];
    std::snprintf(cn, sizeof cn, "rgb/%.6f.png", tc);
    io::write_image_file(dir / cn, kintraj::colour_to_mat_bgr(frames.back()));
    std::snprintf(line, sizeof line, "%.6f %s\r\n", tc, cn);
    rgb += line;
  }
  write_text(dir / "rgb.txt", rgb);
  write_text(dir / "depth.txt", depth);
}
}  // namespace

TEST_CASE("the folder layout round trips exactly, lazily and in order", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(5, 16, 12);
  REQUIRE(io::write_sequence(tmp / "seq", frames) == 5);
  io::rgbd_sequence s(tmp / "seq");
  CHECK(s.layout() == io::sequence_layout::folders);
  REQUIRE(s.size() == 5);
  CHECK(s.camera() == frames[0].camera);
  REQUIRE(s.camera_file());
  CHECK(s.camera_file()->filename() == "camera.yaml");
  for (std::size_t i = 0; i < 5; ++i) {
    const auto f = s.frame(i);
    require_same_pixels(f, frames[i]);
    CHECK(f.timestamp_s == Approx(i / 30.0));
    CHECK(f.camera == frames[i].camera);
  }
  // Streaming yields the same frames, then stays exhausted.
  std::size_t n = 0;
  while (auto f = s.next()) require_same_pixels(*f, frames[n++]);
  CHECK(n == 5);
  CHECK_FALSE(s.next());
  s.seek(3);
  require_same_pixels(*s.next(), frames[3]);
}

TEST_CASE("a sequence reads frames on demand, not when opened", "[io]") {
  temp_dir tmp;
  io::write_sequence(tmp / "seq", random_frames(4, 8, 6));
  io::rgbd_sequence s(tmp / "seq");
  fs::remove(tmp / "seq" / "depth" / "000002.png");  // after listing: only frame 2 is affected
  CHECK_NOTHROW(s.frame(0));
  CHECK_NOTHROW(s.frame(3));
  CHECK_THROWS_WITH(s.frame(2), Contains("000002.png") && Contains("not found"));
}

TEST_CASE("sequence readers satisfy the frame-source laws", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(4, 10, 8);
  io::write_sequence(tmp / "a", frames);
  io::rgbd_sequence folders(tmp / "a");
  const auto r1 = kintraj::testing::check_frame_source_laws(folders);
  INFO(r1.message());
  CHECK(r1.ok());
  CHECK(r1.frames == 4);
  write_tum(tmp / "b", random_frames(3, 12, 9, 5000));
  io::rgbd_sequence tum(tmp / "b");
  const auto r2 = kintraj::testing::check_frame_source_laws(tum);
  INFO(r2.message());
  CHECK(r2.ok());
  CHECK(r2.frames == 3);
}

TEST_CASE("the folder layout orders names naturally and matches stems", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(3, 8, 6);
  const char* names[] = {"f2", "f10", "f1"};
  fs::create_directories(tmp / "rgb");
  fs::create_directories(tmp / "depth");
  for (int i = 0; i < 3; ++i)
    io::write_rgbd_frame(tmp / "rgb" / (std::string(names[i]) + ".png"), tmp / "depth" / (std::string(names[i]) + ".png"),
                         frames[i]);
  write_text(tmp / "rgb" / "notes.txt", "not an image");
  io::rgbd_sequence s(tmp.path(), {.sensor = "kinect-v1"});
  REQUIRE(s.size() == 3);
  CHECK(s.files(0).colour.stem() == "f1");
  CHECK(s.files(1).colour.stem() == "f2");
  CHECK(s.files(2).colour.stem() == "f10");
  require_same_pixels(s.frame(2), frames[1]);
  CHECK_FALSE(s.camera_file());  // no camera.yaml: the named sensor, scaled to the frames
  CHECK(s.camera() == kintraj::kinect_v1_camera<double>().scaled(8 / 640.0));
  CHECK(s.camera_source() == "sensor kinect-v1");

  SECTION("a colour image without depth is named") {
    io::write_image_file(tmp / "rgb" / "f5.png", kintraj::colour_to_mat_bgr(frames[0]));
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path(), {.sensor = "kinect-v1"}), Contains("f5.png") && Contains("no depth image"));
  }
  SECTION("a depth image without colour is named") {
    io::write_image_file(tmp / "depth" / "f0.png", kintraj::depth_to_mat16(frames[0].depth_m, 1000));
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path(), {.sensor = "kinect-v1"}), Contains("f0.png") && Contains("no colour image"));
  }
}

TEST_CASE("the TUM layout round trips and associates by nearest time", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(4, 12, 9, 5000);
  write_tum(tmp.path(), frames, true);
  io::rgbd_sequence s(tmp.path());
  CHECK(s.layout() == io::sequence_layout::tum);
  REQUIRE(s.size() == 4);
  CHECK(s.camera().depth_scale == 5000);  // TUM default without camera.yaml
  CHECK(s.camera() == io::sensor_model_named("tum").camera_for(12, 9));
  CHECK(s.camera_source() == "TUM defaults");
  CHECK(s.fps() == Approx(30).epsilon(1e-4));  // from the lists' timestamps, 1/30 s apart
  CHECK(s.fps_source() == "timestamps");
  REQUIRE(s.unmatched_colour().size() == 1);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(s.timestamp(i) == Approx(1000 + i / 30.0).epsilon(0).margin(1e-6));  // 6 decimals in rgb.txt
    require_same_pixels(s.frame(i), frames[i]);
  }
  SECTION("a caller camera overrides the default") {
    auto cam = kintraj::kinect_v1_camera<double>().scaled(12 / 640.0);
    cam.fx = 600;
    cam.depth_scale = 5000;
    io::rgbd_sequence o(tmp.path(), {.camera = cam});
    CHECK(o.camera().fx == 600);
  }
  SECTION("camera.yaml of the parent folder is used") {
    auto cam = kintraj::kinect_v1_camera<double>().scaled(12 / 640.0);
    cam.cx = 5;
    cam.depth_scale = 5000;
    fs::create_directories(tmp / "sub");
    write_tum(tmp / "sub", frames);
    io::write_camera(tmp / "camera.yaml", cam);
    io::rgbd_sequence o(tmp / "sub/");  // a trailing separator does not hide the parent
    CHECK(o.camera() == cam);
    REQUIRE(o.camera_file());
    CHECK(fs::equivalent(*o.camera_file(), tmp / "camera.yaml"));
  }
}

TEST_CASE("time association is one to one, within tolerance and greedy by distance", "[io]") {
  SECTION("known answer") {
    // 0.010 is closer to 0.012 than 0.000 is, so it wins; 0.000 finds no other partner.
    const auto m = io::associate_by_time({0.0, 0.010, 0.5}, {0.012, 0.49}, 0.02);
    REQUIRE(m.size() == 2);
    CHECK(m[0] == std::pair<std::size_t, std::size_t>{1, 0});
    CHECK(m[1] == std::pair<std::size_t, std::size_t>{2, 1});
  }
  SECTION("random lists") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.03, 0.03);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> a, b;
      for (int i = 0; i < 60; ++i) a.push_back(i / 30.0);
      for (int i = 0; i < 55; ++i) b.push_back(i / 28.0 + jitter(rng));
      std::sort(b.begin(), b.end());
      const auto m = io::associate_by_time(a, b, 0.02);
      std::set<std::size_t> ua, ub;
      for (std::size_t k = 0; k < m.size(); ++k) {
        const auto [i, j] = m[k];
        CHECK(std::abs(a[i] - b[j]) < 0.02);
        CHECK(ua.insert(i).second);
        CHECK(ub.insert(j).second);
        if (k > 0) CHECK(m[k - 1].first < i);
      }
      // Maximal: no unused a and unused b remain within the tolerance of each other.
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j)
          if (!ua.count(i) && !ub.count(j)) CHECK_FALSE(std::abs(a[i] - b[j]) < 0.02);
    }
  }
}

TEST_CASE("an explicit file list round trips and finds its camera", "[io]") {
  temp_dir tmp;
  auto frames = random_frames(3, 7, 5);
  auto cam = frames[0].camera;
  cam.fy = 500;
  for (auto& f : frames) f.camera = cam;
  std::vector<fs::path> paths;
  for (int i = 0; i < 3; ++i) {
    paths.push_back(tmp / ("c" + std::to_string(i) + ".png"));
    paths.push_back(tmp / ("d" + std::to_string(i) + ".png"));
    io::write_rgbd_frame(paths[2 * i], paths[2 * i + 1], frames[i]);
  }
  io::write_camera(tmp / "camera.yaml", cam);
  io::sequence_options opt;
  opt.fps = 10;
  io::rgbd_sequence s(io::frame_files_from_pairs(paths), opt);
  CHECK(s.layout() == io::sequence_layout::file_list);
  REQUIRE(s.size() == 3);
  CHECK(s.camera() == cam);
  for (std::size_t i = 0; i < 3; ++i) {
    require_same_pixels(s.frame(i), frames[i]);
    CHECK(s.timestamp(i) == Approx(i / 10.0));
  }
  CHECK_THROWS_AS(io::frame_files_from_pairs({paths[0], paths[1], paths[2]}), kintraj::invalid_argument);
  CHECK_THROWS_WITH(io::rgbd_sequence(io::frame_files_from_pairs({paths[0], tmp / "nope.png"})),
                    Contains("nope.png") && Contains("not found"));
  CHECK_THROWS_AS(io::rgbd_sequence(std::vector<io::frame_files>{}), kintraj::invalid_argument);
}

TEST_CASE("bad sequence folders fail with the file and the problem", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(2, 8, 6);
  SECTION("missing folder") {
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "none"), Contains("none") && Contains("not found"));
  }
  SECTION("a file, not a folder") {
    write_text(tmp / "f", "x");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "f"), Contains("not a folder"));
  }
  SECTION("no known layout") {
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("not an RGB-D sequence"));
  }
  SECTION("rgb without depth") {
    fs::create_directories(tmp / "rgb");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("depth") && Contains("folder not found"));
  }
  SECTION("empty sequence") {
    fs::create_directories(tmp / "rgb");
    fs::create_directories(tmp / "depth");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("empty sequence"));
  }
  SECTION("a one-frame sequence where a pair is needed") {
    io::write_sequence(tmp / "one", std::vector<kintraj::rgbd_frame>{frames[0]});
    io::rgbd_sequence s(tmp / "one");
    CHECK_NOTHROW(s.require_frames(1, "tracking"));
    CHECK_THROWS_WITH(s.require_frames(2, "scene flow"),
                      Contains("one") && Contains("1 frame ") && Contains("scene flow needs at least 2"));
  }
  SECTION("frames of different sizes") {
    io::write_sequence(tmp / "s", frames);
    const auto small = random_sequence_frame(6, 6, 9);
    io::write_rgbd_frame(tmp / "s" / "rgb" / "000001.png", tmp / "s" / "depth" / "000001.png", small);
    io::rgbd_sequence s(tmp / "s");
    CHECK_NOTHROW(s.frame(0));
    CHECK_THROWS_WITH(s.frame(1), Contains("000001.png") && Contains("6x6") && Contains("8x6"));
  }
  SECTION("8-bit depth and truncated images") {
    io::write_sequence(tmp / "s", frames);
    cv::imwrite((tmp / "s" / "depth" / "000000.png").string(), cv::Mat(6, 8, CV_8UC1, cv::Scalar(3)));
    write_text(tmp / "s" / "rgb" / "000001.png", "\x89PNG\r\n");
    io::rgbd_sequence s(tmp / "s");
    CHECK_THROWS_WITH(s.frame(0), Contains("000000.png") && Contains("16-bit"));
    CHECK_THROWS_WITH(s.frame(1), Contains("000001.png") && Contains("truncated PNG"));
  }
  SECTION("out-of-range frame index") {
    io::write_sequence(tmp / "s", frames);
    io::rgbd_sequence s(tmp / "s");
    CHECK_THROWS_AS(s.frame(2), kintraj::invalid_argument);
    CHECK_THROWS_AS(s.seek(3), kintraj::invalid_argument);
  }
  SECTION("bad options") {
    io::write_sequence(tmp / "s", frames);
    io::sequence_options opt;
    opt.fps = 0;
    CHECK_THROWS_AS(io::rgbd_sequence(tmp / "s", opt), kintraj::invalid_argument);
  }
}

TEST_CASE("malformed TUM lists fail with the file and the line", "[io]") {
  temp_dir tmp;
  write_tum(tmp.path(), random_frames(2, 8, 6, 5000));
  const std::string good_depth = [&] {
    std::ifstream in(tmp / "depth.txt");
    return std::string((std::istreambuf_iterator<char>(in)), {});
  }();
  const std::string c0 = "1000.000000 rgb/1000.000000.png\n", c1 = "1000.033333 rgb/1000.033333.png\n";
  SECTION("missing depth.txt") {
    fs::remove(tmp / "depth.txt");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("depth.txt") && Contains("not found"));
  }
  SECTION("three fields") {
    write_text(tmp / "rgb.txt", "# c\n" + c0 + "1000.033333 rgb/1000.033333.png extra\n");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("rgb.txt, line 3") && Contains("3 fields"));
  }
  SECTION("a bad timestamp") {
    write_text(tmp / "rgb.txt", c0 + "12:00 rgb/1000.033333.png\n");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("rgb.txt, line 2") && Contains("timestamp"));
  }
  SECTION("timestamps out of order") {
    write_text(tmp / "rgb.txt", c1 + c0);
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("rgb.txt, line 2") && Contains("increase"));
  }
  SECTION("a listed image that does not exist") {
    write_text(tmp / "rgb.txt", c0 + "1000.033333 rgb/gone.png\n");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("line 2") && Contains("gone.png") && Contains("not found"));
  }
  SECTION("no images listed") {
    write_text(tmp / "depth.txt", "# nothing\n\n");
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("depth.txt") && Contains("lists no images"));
  }
  SECTION("no association within 20 ms") {
    write_text(tmp / "rgb.txt", "1000.100000 rgb/1000.000000.png\n");
    write_text(tmp / "depth.txt", good_depth);
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp.path()), Contains("rgb.txt") && Contains("within 20"));
  }
}

TEST_CASE("the sequence writer refuses to mix sequences and enforces the laws", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(2, 8, 6);
  io::sequence_writer w(tmp / "s", frames[0].camera);
  w.append(frames[0]);
  CHECK_THROWS_WITH(io::sequence_writer(tmp / "s", frames[0].camera), Contains("rgb") && Contains("already holds"));
  auto narrow = random_sequence_frame(4, 6, 3);
  narrow.camera = frames[0].camera;
  CHECK_THROWS_WITH(w.append(narrow), Contains("4x6"));
  auto other = frames[1];
  other.camera.fx = 1;
  CHECK_THROWS_WITH(w.append(other), Contains("camera"));
  w.append(frames[1]);
  CHECK(w.size() == 2);
  CHECK(io::rgbd_sequence(tmp / "s").size() == 2);
  io::vector_frame_source none;
  CHECK_THROWS_AS(io::write_sequence(tmp / "t", none), kintraj::invalid_argument);
}

TEST_CASE("the shared TUM pair opens as a two-frame file list", "[io]") {
  auto dir = kintraj::testing_support::data_path("tum-fr2-desk-pair");
  if (!dir) return;
  io::rgbd_sequence s(io::frame_files_from_pairs(
      {*dir / "rgb1.png", *dir / "depth1.png", *dir / "rgb2.png", *dir / "depth2.png"}));
  REQUIRE(s.size() == 2);
  CHECK_NOTHROW(s.require_frames(2, "scene flow"));
  CHECK(s.camera().depth_scale == 5000);
  REQUIRE(s.camera_file());
  const auto r = kintraj::testing::check_frame_source_laws(s);
  INFO(r.message());
  CHECK(r.ok());
  CHECK(r.frames == 2);
}

TEST_CASE("a folder without camera.yaml is refused unless a camera or sensor is named", "[io]") {
  temp_dir tmp;
  // TUM frames (depth in 1/5000 m) in the folder layout, with no camera.yaml anywhere above.
  const auto frames = random_frames(3, 16, 12, 5000);
  fs::create_directories(tmp / "seq" / "rgb");
  fs::create_directories(tmp / "seq" / "depth");
  for (int i = 0; i < 3; ++i)
    io::write_rgbd_frame(tmp / "seq" / "rgb" / (std::to_string(i) + ".png"), tmp / "seq" / "depth" / (std::to_string(i) + ".png"),
                         frames[static_cast<std::size_t>(i)]);
  if (io::find_camera_file(tmp / "seq")) {
    WARN("a camera.yaml above the temporary folder (" << io::find_camera_file(tmp / "seq")->string() << "): check skipped");
  } else {
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq"), Contains("seq") && Contains("no camera.yaml") && Contains("kinect-v1"));
  }
  CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq", {.sensor = "kinect"}), Contains("unknown sensor 'kinect'"));
  // Named as TUM, the depth reads back in metres as written (a 1000 scale would put it 5x too far).
  io::rgbd_sequence s(tmp / "seq", {.sensor = "tum"});
  CHECK(s.camera().depth_scale == 5000);
  CHECK(s.camera() == io::sensor_model_named("tum").camera_for(16, 12));
  CHECK(s.fps_source() == "sensor tum");
  CHECK(s.setup().find("16x12") != std::string::npos);
  require_same_pixels(s.frame(1), frames[1]);
}

TEST_CASE("the frame rate comes from camera.yaml, and a caller's overrides it", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(4, 16, 12);
  io::write_sequence(tmp / "seq", frames, 10.0);
  io::rgbd_sequence s(tmp / "seq");
  CHECK(s.fps() == 10.0);
  CHECK(s.fps_source() == "camera.yaml");
  CHECK(s.timestamp(3) == Approx(0.3));
  CHECK(s.frame(2).timestamp_s == Approx(0.2));
  io::rgbd_sequence o(tmp / "seq", {.fps = 15.0});
  CHECK(o.fps_source() == "given");
  CHECK(o.timestamp(3) == Approx(0.2));
  // A camera.yaml written without a frame rate: 30 is assumed, and said so.
  io::write_camera(tmp / "seq" / "camera.yaml", frames[0].camera);
  io::rgbd_sequence old(tmp / "seq");
  CHECK(old.fps() == 30.0);
  CHECK(old.fps_source().find("assumed") == 0);
}

TEST_CASE("a camera file given is read as a found camera.yaml is, frame rate included", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(4, 16, 12);
  io::write_sequence(tmp / "seq", frames, 30.0);  // the sequence's own camera.yaml says 30 fps
  auto cam = frames[0].camera;
  cam.fx *= 1.25;  // another camera than the sequence's own, so the file read is visible
  fs::create_directories(tmp / "calib");
  const fs::path file = tmp / "calib" / "cam.yaml";
  io::write_camera(file, cam, 12.5);
  io::rgbd_sequence s(tmp / "seq", {.camera_file = file});
  CHECK(s.camera() == cam);
  CHECK(s.fps() == 12.5);
  CHECK(s.fps_source() == "camera.yaml");
  CHECK(s.timestamp(2) == Approx(0.16));
  CHECK(s.camera_source() == "camera.yaml " + file.string() + " (given)");
  REQUIRE(s.camera_file());
  CHECK(*s.camera_file() == file);
  CHECK_THAT(s.setup(), Contains("(camera.yaml " + file.string() + " (given)); 12.5 fps (camera.yaml)"));
  // The fps option wins over the file's rate; the file's rate wins over a sensor fps, and says so.
  io::rgbd_sequence forced(tmp / "seq", {.camera_file = file, .fps = 15.0});
  CHECK(forced.camera() == cam);
  CHECK(forced.fps() == 15.0);
  CHECK(forced.fps_source() == "given");
  CHECK(forced.timestamp(3) == Approx(0.2));
  io::rgbd_sequence own(tmp / "seq", {.camera_file = file, .sensor = "kinect-v1", .sensor_fps = 10.0});
  CHECK(own.camera() == cam);
  CHECK(own.fps() == 12.5);
  CHECK(own.fps_source() == "camera.yaml, not the sensor fps given (10)");
  // A file without fps: neither the sequence's own camera.yaml (30) nor a silent guess.
  io::write_camera(file, cam);
  io::rgbd_sequence old(tmp / "seq", {.camera_file = file});
  CHECK(old.fps() == 30.0);
  CHECK(old.fps_source() == "assumed: camera.yaml has no fps");
  CHECK(io::rgbd_sequence(tmp / "seq", {.camera_file = file, .sensor_fps = 10.0}).fps_source() == "sensor fps given");
  // A file list and the TUM layout take it too; the TUM timestamps give way to the file's rate.
  io::write_camera(file, cam, 12.5);
  io::rgbd_sequence list({{tmp / "seq" / "rgb" / "000000.png", tmp / "seq" / "depth" / "000000.png"},
                          {tmp / "seq" / "rgb" / "000001.png", tmp / "seq" / "depth" / "000001.png"}},
                         {.camera_file = file});
  CHECK(list.camera() == cam);
  CHECK(list.fps() == 12.5);
  CHECK(list.timestamp(1) == Approx(0.08));
  write_tum(tmp / "tum", frames);
  io::rgbd_sequence tum(tmp / "tum", {.camera_file = file});
  CHECK(tum.camera_source() == "camera.yaml " + file.string() + " (given)");
  CHECK(tum.fps() == 12.5);
  CHECK(tum.timestamp(1) == Approx(1000 + 1 / 30.0));
  CHECK(tum.frame(1).camera == cam);
  require_same_pixels(tum.frame(1), frames[1]);
}

TEST_CASE("a camera file given that cannot be read is a camera setup error naming it", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(2, 16, 12);
  io::write_sequence(tmp / "seq", frames, 30.0);
  // Missing, malformed, without a key, with a bad frame rate: a camera_setup_error (a file_error)
  // naming the file given, not the sequence's own camera.yaml read in its place.
  const auto refused = [&](const fs::path& file, const std::string& problem) {
    INFO(file.string() << ": " << problem);
    try {
      io::rgbd_sequence s(tmp / "seq", {.camera_file = file});
      FAIL("opened with " << s.camera_source());
    } catch (const io::camera_setup_error& e) {
      CHECK(e.path() == file);
      CHECK_THAT(e.what(), Contains(file.string()) && Contains(problem));
    }
  };
  refused(tmp / "nowhere.yaml", "not found");
  write_text(tmp / "garbage.yaml", "fx: [1, 2\n");
  refused(tmp / "garbage.yaml", "not an OpenCV FileStorage file");
  write_text(tmp / "no_fy.yaml", "%YAML:1.0\nfx: 20.\ncx: 7.5\ncy: 5.5\ndepth_scale: 1000.\n");
  refused(tmp / "no_fy.yaml", "missing key 'fy'");
  write_text(tmp / "bad_fps.yaml", "%YAML:1.0\nfx: 20.\nfy: 20.\ncx: 7.5\ncy: 5.5\ndepth_scale: 1000.\nfps: -3\n");
  refused(tmp / "bad_fps.yaml", "key 'fps'");
  // Intrinsics for another image size, given as a file: refused, saying where they came from.
  io::write_camera(tmp / "big.yaml", kintraj::kinect_v1_camera<double>(), 30.0);
  CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq", {.camera_file = tmp / "big.yaml"}),
                    Contains("principal point") && Contains((tmp / "big.yaml").string() + " (given)"));
  // A camera and a camera file both given: no silent choice between them.
  io::write_camera(tmp / "good.yaml", frames[0].camera, 30.0);
  CHECK_THROWS_AS(io::rgbd_sequence(tmp / "seq", {.camera = frames[0].camera, .camera_file = tmp / "good.yaml"}),
                  kintraj::invalid_argument);
  CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq", {.camera = frames[0].camera, .camera_file = tmp / "good.yaml"}),
                    Contains("camera") && Contains("camera_file") && Contains("not both"));
  CHECK_THROWS_AS(io::rgbd_sequence(io::frame_files_from_pairs({tmp / "seq" / "rgb" / "000000.png", tmp / "seq" / "depth" / "000000.png"}),
                                    {.camera = frames[0].camera, .camera_file = tmp / "good.yaml"}),
                  kintraj::invalid_argument);
}

TEST_CASE("a sensor fps serves sequences that state no frame rate, and their own rate wins", "[io]") {
  temp_dir tmp;
  const auto frames = random_frames(4, 16, 12);
  io::write_sequence(tmp / "seq", frames, 30.0);
  const io::sequence_options ten{.sensor = "kinect-v1", .sensor_fps = 10.0};
  // camera.yaml's fps wins, and the source says the sensor fps was not used.
  io::rgbd_sequence own(tmp / "seq", ten);
  CHECK(own.fps() == 30.0);
  CHECK(own.fps_source() == "camera.yaml, not the sensor fps given (10)");
  CHECK(own.setup().find("30 fps (camera.yaml, not the sensor fps given (10))") != std::string::npos);
  CHECK(io::rgbd_sequence(tmp / "seq", {.sensor_fps = 30.0}).fps_source() == "camera.yaml");  // the same rate: nothing to say
  // A camera.yaml without fps: the sensor fps, not the assumed 30, and timestamps i / 10.
  io::write_camera(tmp / "seq" / "camera.yaml", frames[0].camera);
  io::rgbd_sequence old(tmp / "seq", ten);
  CHECK(old.fps() == 10.0);
  CHECK(old.fps_source() == "sensor fps given");
  CHECK(old.timestamp(3) == Approx(0.3));
  // No camera.yaml at all: the sensor's camera, the sensor fps over the sensor's nominal 30.
  fs::remove(tmp / "seq" / "camera.yaml");
  if (io::find_camera_file(tmp / "seq")) {
    WARN("a camera.yaml above the temporary folder (" << io::find_camera_file(tmp / "seq")->string() << "): check skipped");
  } else {
    io::rgbd_sequence bare(tmp / "seq", ten);
    CHECK(bare.camera_source() == "sensor kinect-v1");
    CHECK(bare.fps() == 10.0);
    CHECK(bare.fps_source() == "sensor fps given");
    CHECK(bare.setup().find("10 fps (sensor fps given)") != std::string::npos);
    CHECK(bare.frame(2).timestamp_s == Approx(0.2));
    io::rgbd_sequence nominal(tmp / "seq", {.sensor = "kinect-v1"});
    CHECK(nominal.fps() == 30.0);
    CHECK(nominal.fps_source() == "sensor kinect-v1");
    // A caller's override still wins over everything.
    io::rgbd_sequence forced(tmp / "seq", {.sensor = "kinect-v1", .fps = 15.0, .sensor_fps = 10.0});
    CHECK(forced.fps() == 15.0);
    CHECK(forced.fps_source() == "given");
  }
  // The TUM lists' timestamps are the sequence's own record: they win too.
  write_tum(tmp / "tum", random_frames(4, 12, 9, 5000), true);
  io::rgbd_sequence tum(tmp / "tum", {.sensor_fps = 10.0});
  CHECK(tum.fps() == Approx(30).epsilon(1e-4));
  CHECK(tum.fps_source() == "timestamps, not the sensor fps given (10)");
  for (const double bad : {0.0, -10.0, std::nan("")})
    CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq", {.sensor = "kinect-v1", .sensor_fps = bad}), Contains("sensor_fps"));
}

TEST_CASE("intrinsics for another image size are refused when the sequence is opened", "[io]") {
  temp_dir tmp;
  auto frames = random_frames(2, 32, 24);
  io::write_sequence(tmp / "seq", frames);
  // The 640x480 Kinect v1 camera for 32x24 frames: the principal point (319.5, 239.5) is outside.
  io::write_camera(tmp / "seq" / "camera.yaml", kintraj::kinect_v1_camera<double>());
  CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq"), Contains("000000.png") && Contains("principal point") && Contains("32x24"));
  CHECK_THROWS_WITH(io::rgbd_sequence(tmp / "seq", {.camera = kintraj::kinect_v1_camera<double>()}), Contains("outside"));
  CHECK_NOTHROW(io::rgbd_sequence(tmp / "seq", {.camera = kintraj::kinect_v1_camera<double>().scaled(32 / 640.0)}));
}
