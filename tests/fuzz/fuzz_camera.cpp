// Fuzzes kintraj::io::read_camera (camera.yaml through cv::FileStorage).
// Property: a camera that reads is valid, and writes back and reads to the same values.
#include "fuzz_support.hpp"
#include "kintraj/io/camera_io.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kintraj;
  const auto in = fuzz::put_input("camera.yaml", data, size);
  return fuzz::expect_only_kintraj_errors([&] {
    const pinhole_camera<double> cam = io::read_camera(in);
    fuzz::must("camera invariants", [&] { cam.validate(); });
    const auto out = fuzz::scratch() / "again.yaml";
    io::write_camera(out, cam);
    fuzz::require(fuzz::must("re-read camera", [&] { return io::read_camera(out); }) == cam, "camera.yaml round trip keeps every value");
  });
}
