// Uses the installed umbrella header: back-projects and projects a point, then
// writes a trajectory CSV and reads it back (so the installed I/O headers are used).
#include <kintraj/kintraj.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

int main() {
  const auto cam = kintraj::kinect_v1_camera<double>();
  const auto X = cam.back_project(100.0, 50.0, 1.5);
  const auto p = cam.project(X);
  const bool projection_ok = std::abs(p.x() - 100.0) < 1e-9 && std::abs(p.y() - 50.0) < 1e-9;
  std::printf("consumer: round trip %s\n", projection_ok ? "ok" : "FAILED");

  kintraj::trajectory t;
  t.id = 7;
  t.start_frame = 3;
  for (int i = 0; i < 4; ++i) t.points.push_back(cam.back_project(100.0 + i, 50.0, 1.5 + 0.01 * i));
  const auto file = std::filesystem::temp_directory_path() / "kintraj_consumer_tracks.csv";
  bool io_ok = false;
  try {
    kintraj::io::write_trajectories(file, {t});
    const auto back = kintraj::io::read_trajectories(file);
    io_ok = back.size() == 1 && back[0].id == 7 && back[0].start_frame == 3 && back[0].size() == 4 &&
            (back[0].points[3] - t.points[3]).norm() < 1e-8;
  } catch (const kintraj::error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
  }
  std::filesystem::remove(file);
  std::printf("consumer: trajectory CSV %s\n", io_ok ? "ok" : "FAILED");
  return projection_ok && io_ok ? 0 : 1;
}
