// Fuzzes kintraj::io::read_rgbd_frame on a colour and a depth image file (PNG in
// the seeds, any format cv::imread knows in principle).  The input is the colour
// file, the separator "\n--kintraj-depth--\n", then the depth file.
// Properties: a frame that reads satisfies rgbd_frame::validate(), and writing it
// and reading it back gives the same colour, intensity and depth.
#include <cmath>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "kintraj/io/frame_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // cv::imread allocates the decoded image before libpng reads the rows, so a
  // header claiming 2^30 pixels costs gigabytes; OpenCV's documented cap keeps
  // the harness inside libFuzzer's memory limit.
  setenv("OPENCV_IO_MAX_IMAGE_PIXELS", "16777216", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const auto parts = fuzz::split_input(data, size, "\n--kintraj-depth--\n");
  const auto colour = fuzz::put(fuzz::scratch() / "colour.png", parts.first);
  const auto depth = fuzz::put(fuzz::scratch() / "depth.png", parts.second);
  const pinhole_camera<double> camera = kinect_v1_camera<double>();
  return fuzz::expect_only_kintraj_errors([&] {
    const rgbd_frame f = io::read_rgbd_frame(colour, depth, camera);
    fuzz::must("frame invariants", [&] { f.validate(); });
    const auto c2 = fuzz::scratch() / "colour2.png", d2 = fuzz::scratch() / "depth2.png";
    io::write_rgbd_frame(c2, d2, f);
    const rgbd_frame g = fuzz::must("re-read frame", [&] { return io::read_rgbd_frame(c2, d2, camera); });
    fuzz::require(g.width() == f.width() && g.height() == f.height(), "frame round trip keeps the size");
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) {
        fuzz::require(g.colour(x, y) == f.colour(x, y), "frame round trip keeps the colour");
        fuzz::require(g.intensity(x, y) == f.intensity(x, y), "frame round trip keeps the intensity");
        const float a = f.depth_m(x, y), b = g.depth_m(x, y);
        fuzz::require((std::isnan(a) && std::isnan(b)) || a == b, "frame round trip keeps the depth");
      }
  });
}
