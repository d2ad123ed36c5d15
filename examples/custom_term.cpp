// custom_term: extending the scene-flow energy with a term of your own, without touching
// the solver.  A gradient-constancy term (Brox et al. 2004) joins the default terms; the
// program solves Teddy (or, without the shared data, a rendered plane) with and without it
// and prints both scores.   custom_term [teddy_dir]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <kintraj/kintraj.hpp>

namespace kf = kintraj::flow;

/// weight * Psi(|grad I_{t+1}(W(x; v)) - grad I_t(x)|^2), two residuals (x and y derivatives):
///   r = (I2x(W) - I1x(x), I2y(W) - I1y(x)),  J_r_v = H_{I2}(W) * J_uv_X(X + v0)  (H: Hessian).
/// Robust to additive illumination changes, which brightness constancy is not.
template <class P = kintraj::charbonnier<float>>
struct gradient_constancy {
  static constexpr int residual_count = 2;
  P penalty{};
  float weight = 1.f;
  kintraj::image<float> I1x{}, I1y{}, Hxx{}, Hxy{}, Hyx{}, Hyy{};  // per level

  // Optional hook: derivative images of this level, computed once per level.
  void begin_level(const kf::level_data& L) {
    kf::detail::derivative_5pt(L.I1, I1x, I1y);
    kf::detail::derivative_5pt(L.I2x, Hxx, Hxy);  // d(I2x)/dx, d(I2x)/dy
    kf::detail::derivative_5pt(L.I2y, Hyx, Hyy);
  }

  bool linearise(const kf::level_data& L, const kf::pixel_state& px, kf::linear_residual* out) const noexcept {
    using kintraj::detail::bilinear;
    const float u = px.w.x(), v = px.w.y();
    const float gx = bilinear(L.I2x, u, v), gy = bilinear(L.I2y, u, v);
    if (std::isnan(gx) || std::isnan(gy)) return false;
    Eigen::Matrix2f H;
    H << bilinear(Hxx, u, v), bilinear(Hxy, u, v), bilinear(Hyx, u, v), bilinear(Hyy, u, v);
    const Eigen::Matrix<float, 2, 3> J = H * px.J_w_v;
    out[0] = {gx - I1x(px.x, px.y), J.row(0)};
    out[1] = {gy - I1y(px.x, px.y), J.row(1)};
    return true;
  }
};
static_assert(kf::DataTerm<gradient_constancy<>>);

int main(int argc, char** argv) try {
  namespace fs = std::filesystem;
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::path(KINTRAJ_DEFAULT_DATA_DIR) / "middlebury-teddy";
  kintraj::rgbd_frame t, t1;
  kintraj::scene_flow_field truth;
  kintraj::optical_flow_field truth_of;
  kintraj::image<std::uint8_t> mask;
  if (fs::exists(dir / "rgb1.png")) {
    const auto cam = kintraj::io::read_camera(dir / "camera.yaml");
    t = kintraj::io::read_rgbd_frame(dir / "rgb1.png", dir / "depth1.png", cam);
    t1 = kintraj::io::read_rgbd_frame(dir / "rgb2.png", dir / "depth2.png", cam);
    truth = kintraj::io::read_pfm(dir / "gt_scene_flow.pfm");
    truth_of = kintraj::io::read_flo(dir / "gt_optical_flow.flo");
    mask = kintraj::to_image<std::uint8_t>(kintraj::io::read_image_file(dir / "gt_mask.png"));
  } else {
    // A rendered fronto-parallel plane at 1.5 m moving (2, -1, 0) cm, textured with smoothed
    // random noise (seeded) mapped at 4 mm per texel.
    std::printf("no Teddy data at %s: using a rendered plane\n", dir.c_str());
    const int w = 128, h = 96;
    const kintraj::pinhole_camera<double> cam{120, 120, 63.5, 47.5, 1000};
    const Eigen::Vector3f motion(0.02f, -0.01f, 0.f);
    cv::Mat noise(512, 512, CV_32F);
    cv::setRNGSeed(7);
    cv::randn(noise, 0.5, 0.25);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), 3.0);
    cv::normalize(noise, noise, 0.1, 0.9, cv::NORM_MINMAX);
    const auto texture = kintraj::to_image<float>(noise);
    auto tex = [&](float X, float Y) { return kintraj::detail::bilinear(texture, 256.f + 250.f * X, 256.f + 250.f * Y); };
    for (auto* f : {&t, &t1}) {
      f->camera = cam;
      f->intensity = kintraj::image<float>(w, h);
      f->depth_m = kintraj::image<float>(w, h, 1.5f);
    }
    truth = kintraj::scene_flow_field(w, h);
    mask = kintraj::image<std::uint8_t>(w, h, 255);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const auto X = cam.back_project(x, y, 1.5);
        t.intensity(x, y) = tex(static_cast<float>(X.x()), static_cast<float>(X.y()));
        t1.intensity(x, y) = tex(static_cast<float>(X.x()) - motion.x(), static_cast<float>(X.y()) - motion.y());
        truth.set(x, y, motion);
      }
    truth_of = kintraj::to_optical_flow(truth, t.depth_m, cam);
  }
  auto score = [&](const kintraj::scene_flow_field& v, const char* name) {
    const auto m = kf::score_scene_flow(v, truth, truth_of, mask, t.depth_m, t.camera);
    std::printf("%-34s EPE3D %.2f mm, RMS_OF %.3f px, AAE %.3f deg, density %.4f\n", name, m.epe3d_mm, m.rms_of_px,
                m.aae_deg, m.density);
  };
  const auto params = kf::parameters_for(kf::preset::balanced);

  auto d = kf::make_default_energy();
  kf::scene_flow_solver plain(d, params);
  score(plain.solve(t, t1), "default energy:");

  // The same four terms plus ours: the energy is just a longer list of terms.
  kf::scene_flow_energy extended{d.term<0>(), d.term<1>(), d.term<2>(), d.term<3>(),
                                 gradient_constancy<kintraj::charbonnier<float>>{{1e-3f}, 1.f}};
  kf::scene_flow_solver with_gradient(extended, params);
  score(with_gradient.solve(t, t1), "default + gradient constancy:");
} catch (const std::exception& e) {
  std::fprintf(stderr, "custom_term: %s\n", e.what());
  return 1;
}
