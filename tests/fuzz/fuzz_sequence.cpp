// Fuzzes kintraj::io::rgbd_sequence on a scratch folder.  The first byte picks the
// layout:
//  - even: TUM.  The rest is rgb.txt, the separator "\n--depth.txt--\n", then
//    depth.txt; the folder holds rgb/1.png rgb/2.png depth/1.png depth/2.png (4x3),
//    rgb/big.png (5x3), depth/d8.png (8-bit) for the lists to name.
//  - odd: folders.  The rest is lines "c NAME" / "d NAME": an empty rgb/ and depth/
//    get a 4x3 colour or 16-bit depth PNG called NAME.
// Every frame of a sequence that opens is read (at most 8).
// Properties: frames of an open sequence are valid and have the first frame's size;
// timestamps do not decrease.
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.hpp"
#include "kintraj/io/sequence.hpp"

namespace {
namespace fs = std::filesystem;
const cv::Mat& colour_png() {
  static const cv::Mat m(3, 4, CV_8UC3, cv::Scalar(10, 200, 30));
  return m;
}
const cv::Mat& depth_png() {
  static const cv::Mat m(3, 4, CV_16UC1, cv::Scalar(1500));
  return m;
}
std::string encoded(const cv::Mat& m) {
  std::vector<unsigned char> buf;
  cv::imencode(".png", m, buf);
  return {buf.begin(), buf.end()};
}
fs::path tum_root() { return kintraj::fuzz::scratch() / "tum"; }
fs::path folders_root() { return kintraj::fuzz::scratch() / "folders"; }

void exercise(kintraj::io::rgbd_sequence& s) {
  double last_t = -INFINITY;
  for (std::size_t i = 0; i < s.size() && i < 8; ++i) {
    const double t = s.timestamp(i);
    kintraj::fuzz::require(t >= last_t, "timestamps do not decrease");
    last_t = t;
    const kintraj::rgbd_frame f = s.frame(i);
    kintraj::fuzz::must("frame invariants", [&] { f.validate(); });
    const kintraj::rgbd_frame f0 = s.frame(0);
    kintraj::fuzz::require(f.width() == f0.width() && f.height() == f0.height(), "frames share one size");
  }
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path t = tum_root();
  fs::create_directories(t / "rgb");
  fs::create_directories(t / "depth");
  for (const char* n : {"1.png", "2.png"}) {
    cv::imwrite((t / "rgb" / n).string(), colour_png());
    cv::imwrite((t / "depth" / n).string(), depth_png());
  }
  cv::imwrite((t / "rgb" / "big.png").string(), cv::Mat(3, 5, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite((t / "depth" / "d8.png").string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(7)));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  if (size == 0) return 0;
  const bool folders = (data[0] & 1) != 0;
  ++data;
  --size;
  if (!folders) {
    const auto parts = fuzz::split_input(data, size, "\n--depth.txt--\n");
    fuzz::put(tum_root() / "rgb.txt", parts.first);
    fuzz::put(tum_root() / "depth.txt", parts.second);
    return fuzz::expect_only_kintraj_errors([&] {
      io::sequence_options o;
      o.layout = io::sequence_layout::tum;
      io::rgbd_sequence s(tum_root(), o);
      exercise(s);
    });
  }
  const fs::path r = folders_root();
  std::error_code ec;
  fs::remove_all(r, ec);
  fs::create_directories(r / "rgb");
  fs::create_directories(r / "depth");
  std::string_view text(reinterpret_cast<const char*>(data), size);
  int files = 0;
  while (!text.empty() && files < 16) {
    const std::size_t e = text.find('\n');
    const std::string_view line = text.substr(0, e);
    text = e == std::string_view::npos ? std::string_view() : text.substr(e + 1);
    if (line.size() < 3 || (line[0] != 'c' && line[0] != 'd') || line[1] != ' ') continue;
    const std::string name(line.substr(2));
    if (name.find('/') != std::string::npos || name.find('\0') != std::string::npos || name == "." || name == ".." ||
        name.size() > 64)
      continue;
    const fs::path p = r / (line[0] == 'c' ? "rgb" : "depth") / name;
    static const std::string colour_bytes = encoded(colour_png()), depth_bytes = encoded(depth_png());
    fuzz::put(p, line[0] == 'c' ? colour_bytes : depth_bytes);
    ++files;
  }
  return fuzz::expect_only_kintraj_errors([&] {
    io::sequence_options o;
    o.sensor = "kinect-v1";  // no camera.yaml in the scratch folder: name the sensor
    io::rgbd_sequence s(r, o);
    exercise(s);
  });
}
