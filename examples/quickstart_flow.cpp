// quickstart_flow: the library path in twenty lines: read two RGB-D frames, compose an
// energy from terms and penalties, solve, read the result.   quickstart_flow [teddy_dir]
#include <cstdio>
#include <string>

#include <kintraj/kintraj.hpp>

int main(int argc, char** argv) try {
  namespace kf = kintraj::flow;
  const std::string dir = argc > 1 ? argv[1] : KINTRAJ_DEFAULT_DATA_DIR "/middlebury-teddy";
  const auto cam = kintraj::io::read_camera(dir + "/camera.yaml");
  const auto t = kintraj::io::read_rgbd_frame(dir + "/rgb1.png", dir + "/depth1.png", cam);
  const auto t1 = kintraj::io::read_rgbd_frame(dir + "/rgb2.png", dir + "/depth2.png", cam);

  // E = Psi_b(brightness) + lambda Psi_d(depth) + E_M(SIFT matches) + omega Psi_r(|grad v|^2).
  kf::scene_flow_energy energy{kf::brightness_constancy<kintraj::charbonnier<float>>{{1e-3f}, 1.f},
                               kf::depth_constancy<kintraj::huber<float>>{{1e-2f}, 1.f},
                               kf::sparse_matching<kintraj::charbonnier<float>>{{1e-2f}, 0.2f},
                               kf::edge_aware_smoothness<kintraj::charbonnier<float>>{{1e-3f}, 5.f, 10.f}};
  kf::scene_flow_solver solver(energy, kf::parameters_for(kf::preset::balanced));
  const kintraj::scene_flow_field v = solver.solve(t, t1);  // metres per frame, NaN = no depth

  const int x = t.width() / 2, y = t.height() / 2;
  std::printf("v(%d, %d) = (%.4f, %.4f, %.4f) m/frame, solved in %.0f ms\n", x, y, v.vx(x, y), v.vy(x, y),
              v.vz(x, y), solver.report().total_ms);
} catch (const std::exception& e) {
  std::fprintf(stderr, "quickstart_flow: %s\n", e.what());
  return 1;
}
