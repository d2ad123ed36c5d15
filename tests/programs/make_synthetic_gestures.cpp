// Test helper: writes the synthetic gesture dataset as a tracks manifest.
//   make_synthetic_gestures DIR SUBJECTS PER_CLASS
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <kintraj/kintraj.hpp>
#include <kintraj/testing/synthetic_gestures.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: make_synthetic_gestures DIR SUBJECTS PER_CLASS\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir / "tracks");
  kintraj::io::manifest m;
  m.kind = kintraj::io::manifest_kind::tracks;
  const auto names = kintraj::testing::synthetic_gesture_names();
  for (int p = 0; p < std::atoi(argv[2]); ++p)
    for (int g = 0; g < 4; ++g)
      for (int r = 0; r < std::atoi(argv[3]); ++r) {
        const std::string file = "tracks/p" + std::to_string(p) + "_" + names[static_cast<std::size_t>(g)] + std::to_string(r) + ".csv";
        kintraj::io::write_trajectories(dir / file, kintraj::testing::synthetic_gesture_video(g, 7000u + static_cast<unsigned>(p * 1000 + g * 100 + r)));
        m.entries.push_back({file, "p" + std::to_string(p), names[static_cast<std::size_t>(g)]});
      }
  kintraj::io::write_manifest(dir / "manifest.csv", m);
}
