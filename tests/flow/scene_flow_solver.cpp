#include "kintraj/flow/scene_flow_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <opencv2/video/tracking.hpp>

#include "flow/scenes.hpp"
#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/flow_metrics.hpp"
#include "kintraj/flow/lift_optical_flow.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/opencv/convert.hpp"
#include "test_support.hpp"

using namespace kintraj;

namespace {
using solver_t = flow::scene_flow_solver<flow::default_energy>;

using flow::make_solver;

bool all_finite_where_depth(const scene_flow_field& v, const image<float>& Z) {
  for (int y = 0; y < v.height(); ++y)
    for (int x = 0; x < v.width(); ++x) {
      const bool has_depth = !std::isnan(Z(x, y));
      const bool finite = std::isfinite(v.vx(x, y)) && std::isfinite(v.vy(x, y)) && std::isfinite(v.vz(x, y));
      if (has_depth != finite) return false;
    }
  return true;
}
}  // namespace

// Instantiate every member of the solver once.
template class kintraj::flow::scene_flow_solver<kintraj::flow::default_energy>;

TEST_CASE("a textured plane under translation and a small rotation comes out within 1 mm", "[flow]") {
  const auto s = test_scenes::textured_plane(96, 72, 1.5f, {0.02f, -0.01f, 0.03f}, 2.f, 21);
  auto solver = make_solver();
  const auto v = solver.solve(s.t, s.t1);
  const double epe = test_scenes::mean_epe(v, s.truth, 6);
  INFO("mean EPE " << epe * 1e3 << " mm for a motion of about 38 mm");
  CHECK(epe < 1e-3);
  CHECK(all_finite_where_depth(v, s.t.depth_m));
}

TEST_CASE("two planes moving differently keep a sharp motion edge at the depth edge", "[flow]") {
  test_scenes::plane back, front;
  back.p0 = {0, 0, 2.f};
  back.t = {0.02f, 0.f, 0.f};
  back.tex = test_scenes::texture(4);
  front.p0 = {0, 0, 1.f};
  front.half = 0.25f;  // 50 px square in the middle of the image
  front.t = {-0.015f, 0.01f, 0.01f};
  front.tex = test_scenes::texture(9);
  const auto s = test_scenes::render(128, 96, {back, front});
  auto solver = make_solver();
  const auto v = solver.solve(s.t, s.t1);
  // Front square: x, y in [39, 89) x [23, 73); score 3 px away from its border.
  double ef = 0, eb = 0;
  long nf = 0, nb = 0;
  int sharp = 0, sharp_n = 0;
  for (int y = 4; y < 92; ++y)
    for (int x = 4; x < 124; ++x) {
      const bool inside = x >= 42 && x < 86 && y >= 26 && y < 70;
      const bool outside = x < 35 || x >= 93 || y < 19 || y >= 77;
      const double e = (v(x, y) - s.truth(x, y)).cast<double>().norm();
      if (inside) ef += e, ++nf;
      if (outside) eb += e, ++nb;
      // Two pixels inside the front square's left edge: closer to the front motion than the back one.
      if (x == 41 && y >= 30 && y < 66) {
        ++sharp_n;
        sharp += (v(x, y) - front.t).norm() < (v(x, y) - back.t).norm();
      }
    }
  INFO("front EPE " << ef / nf * 1e3 << " mm, back EPE " << eb / nb * 1e3 << " mm, sharp " << sharp << "/" << sharp_n);
  CHECK(ef / nf < 2e-3);
  CHECK(eb / nb < 2e-3);
  CHECK(sharp >= sharp_n * 9 / 10);
}

TEST_CASE("zero motion gives zero flow and identical frames give exactly none", "[flow]") {
  const auto s = test_scenes::textured_plane(96, 72, 1.2f, {0.f, 0.f, 0.f}, 0.f, 5);
  auto solver = make_solver();
  const auto v = solver.solve(s.t, s.t1);
  CHECK(test_scenes::mean_epe(v, s.truth, 0) < 1e-4);
  const auto same = solver.solve(s.t, s.t);
  float worst = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) worst = std::max(worst, same(x, y).norm());
  CHECK(worst < 1e-4f);
}

TEST_CASE("sensor noise on a static plane does not pull the flow into the image at its borders", "[flow]") {
  // A static low-contrast textured plane at 2.6 m with independent noise in both frames
  // (intensity sigma 0.01; depth sigma 2 cm, twice Kinect v1's at that range, Nguyen 2012).  The
  // true flow is 0; a border derivative that weighs its own pixel correlates with the residual
  // and biases the flow inwards (here 0.05 px/frame with fast, 0.03 with balanced; on the
  // renderer's wall 0.31: docs/scene_flow.md, "Image borders").  The mean inward optical flow
  // over the 4-pixel bands along the four borders, 6 noise draws, stays below 0.02 px.
  const int w = 160, h = 120;
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.f, 1.f);
  // balanced and realtime as shipped; fast with pyramid_parameters::unbiased_borders switched
  // on (the preset keeps the replicated borders: 0.052 px here).
  for (const auto p : {flow::preset::fast, flow::preset::balanced, flow::preset::realtime}) {
    CAPTURE(flow::to_string(p));
    auto params = flow::parameters_for(p);
    CHECK(params.pyramid.unbiased_borders == (p != flow::preset::fast));
    params.pyramid.unbiased_borders = true;
    solver_t solver(flow::make_default_energy(p), params);
    double inward = 0;
    long n = 0;
    for (int draw = 0; draw < 6; ++draw) {
      auto s = test_scenes::textured_plane(w, h, 2.6f, {0.f, 0.f, 0.f}, 0.f, 7);
      const image<float> texture = s.t.intensity;
      for (rgbd_frame* f : {&s.t, &s.t1})
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            f->intensity(x, y) = 0.5f + 0.3f * (texture(x, y) - 0.5f) + 0.01f * g(rng);
            f->depth_m(x, y) += 0.02f * g(rng);
          }
      const auto of = to_optical_flow(solver.solve(s.t, s.t1), s.t.depth_m, s.t.camera);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          if (x < 4) inward += of.u(x, y), ++n;
          if (x >= w - 4) inward -= of.u(x, y), ++n;
          if (y < 4) inward += of.v(x, y), ++n;
          if (y >= h - 4) inward -= of.v(x, y), ++n;
        }
    }
    CHECK(std::abs(inward / n) < 0.02);
  }
}

TEST_CASE("constant images give finite flow and no crash", "[flow]") {
  rgbd_frame f;
  f.camera = test_scenes::test_camera(64, 48);
  f.intensity = image<float>(64, 48, 0.5f);
  f.depth_m = image<float>(64, 48, 1.5f);
  auto solver = make_solver();
  const auto v = solver.solve(f, f);
  CHECK(all_finite_where_depth(v, f.depth_m));
  // Documented: no information anywhere, so the flow stays at its zero start.
  CHECK(std::abs(v.vx(30, 20)) < 1e-6f);
}

TEST_CASE("missing depth: NaN out exactly where frame t has no depth, the rest still right", "[flow]") {
  auto s = test_scenes::textured_plane(96, 72, 1.5f, {0.02f, 0.01f, 0.f}, 0.f, 13);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 30; y < 42; ++y)
    for (int x = 40; x < 52; ++x) s.t.depth_m(x, y) = nan;  // a hole in frame t
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 30; ++x) s.t1.depth_m(x, y) = nan;  // another in frame t+1
  auto solver = make_solver(flow::preset::accurate);
  const auto v = solver.solve(s.t, s.t1);
  CHECK(all_finite_where_depth(v, s.t.depth_m));
  const double epe = test_scenes::mean_epe(v, s.truth, 6);
  INFO("mean EPE " << epe * 1e3 << " mm for a motion of 22 mm");
  CHECK(epe < 1.5e-3);
}

TEST_CASE("the energy does not increase across warps", "[flow]") {
  const auto s = test_scenes::textured_plane(96, 72, 1.5f, {0.03f, -0.01f, 0.02f}, 1.f, 17);
  auto params = flow::parameters_for(flow::preset::balanced);
  params.record_energy = true;
  params.median_radius = 0;  // the median filter is not a descent step
  // Nor is the rigid prior's refit between warps (it changes the regulariser's o); the warps'
  // descent is the property checked here.
  params.rigid_prior = false;
  solver_t solver(flow::make_default_energy(), params);
  solver.solve(s.t, s.t1);
  const auto& e = solver.report().energy;
  REQUIRE(e.size() == static_cast<std::size_t>((solver.report().levels - params.finest_level) * (params.warps + 1)));
  for (std::size_t i = 1; i < e.size(); ++i) {
    if (e[i].level != e[i - 1].level) continue;
    INFO("level " << e[i].level << " warp " << e[i].warp << ": " << e[i - 1].energy << " -> " << e[i].energy);
    CHECK(e[i].energy <= e[i - 1].energy * (1 + 1e-4));
  }
  CHECK(e.back().energy < e[e.size() - 1 - static_cast<std::size_t>(params.warps)].energy);
}

TEST_CASE("a warm start from the true flow stays at least as good as a cold start", "[flow]") {
  const auto s = test_scenes::textured_plane(96, 72, 1.5f, {0.04f, 0.02f, 0.f}, 0.f, 23);
  auto solver = make_solver(flow::preset::realtime);
  const double cold = test_scenes::mean_epe(solver.solve(s.t, s.t1), s.truth, 6);
  const double warm = test_scenes::mean_epe(solver.solve(s.t, s.t1, s.truth), s.truth, 6);
  INFO("cold " << cold * 1e3 << " mm, warm " << warm * 1e3 << " mm");
  CHECK(warm <= cold + 1e-4);
  CHECK(warm < 1e-3);
  CHECK_THROWS_AS(solver.solve(s.t, s.t1, scene_flow_field(10, 10)), invalid_argument);
}

TEST_CASE("the DIS start follows a motion that one level cannot from zero", "[flow]") {
  // 6 cm at 1.5 m with f = 300 px: 12 px at full size, 6 px at the half-size level solved
  // here alone, beyond the reach of the linearised brightness term from v = 0.
  const auto s = test_scenes::textured_plane(320, 240, 1.5f, {0.06f, 0.02f, 0.f}, 0.f, 31, 300.0);
  flow::solver_parameters p = flow::parameters_for(flow::preset::realtime);
  p.coarsest_level = p.finest_level = 1;
  p.warps = 3;
  p.sor_iterations = 10;
  auto energy = flow::make_default_energy(flow::preset::realtime);
  solver_t from_dis(energy, p);
  p.init = flow::initialisation::zero;
  solver_t from_zero(energy, p);
  const double e_dis = test_scenes::mean_epe(from_dis.solve(s.t, s.t1), s.truth, 24);
  const double e_zero = test_scenes::mean_epe(from_zero.solve(s.t, s.t1), s.truth, 24);
  INFO("DIS start " << e_dis * 1e3 << " mm, zero start " << e_zero * 1e3 << " mm, motion 63 mm");
  CHECK(e_dis < 3e-3);
  CHECK(e_zero > 2 * e_dis);
  CHECK(from_dis.report().init_ms > 0);
  CHECK(from_zero.report().init_ms == 0);
}

TEST_CASE("a pixel without regulariser weight does not make the solve diverge", "[flow]") {
  // A plane with a 1.5 m depth step every 8 columns: omega = exp(-alpha |grad Z|) ~ 1e-7 on
  // the step columns, where a rank-1 brightness matrix is all the pixel has.  The proximal
  // damping keeps the 3x3 inverse well conditioned (the TUM pair diverged to 1e19 m without).
  auto s = test_scenes::textured_plane(96, 72, 1.5f, {0.01f, 0.f, 0.f}, 0.f, 17);
  for (rgbd_frame* f : {&s.t, &s.t1})
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x)
        if (x % 8 == 0) f->depth_m(x, y) += 1.5f;
  auto solver = make_solver(flow::preset::realtime);
  const auto v = solver.solve(s.t, s.t1);
  CHECK(all_finite_where_depth(v, s.t.depth_m));
  float worst = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) worst = std::max(worst, v(x, y).norm());
  CHECK(worst < 0.5f);  // metres per frame: anything near it is a blow-up, the truth is 1 cm
}

TEST_CASE("the proximal damping moves the SOR iterates and not the fixed point", "[flow]") {
  // d (v_p - v_p^current) vanishes at the solution of each warp's linear system: solved to
  // convergence, damped and undamped solves agree; cut short, they differ (the damping slows
  // the sweeps), which is why the fast preset, tuned undamped, keeps damping = 0.
  const auto s = test_scenes::textured_plane(64, 48, 1.5f, {0.008f, -0.004f, 0.f}, 0.f, 11);
  auto solve = [&](float damping, int sweeps) {
    auto p = flow::parameters_for(flow::preset::fast);
    p.damping = damping;
    p.sor_iterations = sweeps;
    return solver_t(flow::make_default_energy(flow::preset::fast), p).solve(s.t, s.t1);
  };
  auto mean_diff = [](const scene_flow_field& a, const scene_flow_field& b) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x)
        if (a.valid(x, y) && b.valid(x, y)) sum += (a(x, y) - b(x, y)).norm(), ++n;
    return n ? sum / n : std::numeric_limits<double>::infinity();
  };
  const double converged = mean_diff(solve(0.f, 400), solve(0.05f, 400));
  const double short_run = mean_diff(solve(0.f, 3), solve(0.05f, 3));
  INFO("mean |v_undamped - v_damped|: 400 sweeps " << converged * 1e6 << " um, 3 sweeps " << short_run * 1e6 << " um");
  CHECK(converged < 1e-6);
  CHECK(short_run > 1e-5);
  CHECK(flow::parameters_for(flow::preset::fast).damping == 0.f);
  for (const auto p : {flow::preset::realtime, flow::preset::balanced, flow::preset::accurate})
    CHECK(flow::parameters_for(p).damping > 0.f);
}

TEST_CASE("solve_report times the stages", "[flow]") {
  const auto s = test_scenes::textured_plane(64, 48, 1.5f, {0.01f, 0.f, 0.f}, 0.f, 2);
  auto solver = make_solver();
  solver.solve(s.t, s.t1);
  const auto& r = solver.report();
  CHECK(r.levels >= 2);
  CHECK(r.pyramid_ms >= 0);
  CHECK(r.solve_ms > 0);
  CHECK(r.total_ms >= r.pyramid_ms + r.matching_ms + r.solve_ms - 1e-3);
}

namespace {
/// The Middlebury Teddy pair and its ground truth (shared data), or nullopt without the data.
struct teddy_pair {
  pinhole_camera<double> cam;
  rgbd_frame a, b;
  scene_flow_field gt;
  optical_flow_field gt_of;
  image<std::uint8_t> mask;
  flow::scene_flow_metrics score(const scene_flow_field& v) const { return flow::score_scene_flow(v, gt, gt_of, mask, a.depth_m, cam); }
};
std::optional<teddy_pair> teddy() {
  const auto dir = testing_support::data_path("middlebury-teddy");
  if (!dir) return std::nullopt;
  teddy_pair t;
  t.cam = io::read_camera(*dir / "camera.yaml");
  t.a = io::read_rgbd_frame(*dir / "rgb1.png", *dir / "depth1.png", t.cam);
  t.b = io::read_rgbd_frame(*dir / "rgb2.png", *dir / "depth2.png", t.cam);
  t.gt = io::read_pfm(*dir / "gt_scene_flow.pfm");
  t.gt_of = io::read_flo(*dir / "gt_optical_flow.flo");
  t.mask = to_image<std::uint8_t>(io::read_image_file(*dir / "gt_mask.png"));
  return t;
}
}  // namespace

TEST_CASE("Teddy: the balanced preset meets RMS_OF <= 0.75 px, 99th pct <= 2.5 px, EPE3D <= 2.05 mm", "[flow]") {
  // Measured 2026-12-18: 0.718 px, 2.22 px, 1.90 mm (before the depth-edge test and the
  // depth weight 0.5: 0.769 px, 2.64 px, 2.09 mm).
  const auto t = teddy();
  if (!t) return;
  const auto m = t->score(flow::estimate_scene_flow(t->a, t->b, flow::preset::balanced));
  INFO("EPE3D " << m.epe3d_mm << " mm, RMS_OF " << m.rms_of_px << " px, 99th pct " << m.p99_of_px << " px, AAE "
                << m.aae_deg << " deg, density " << m.density);
  CHECK(m.rms_of_px <= 0.75);
  CHECK(m.p99_of_px <= 2.5);
  CHECK(m.epe3d_mm <= 2.05);
  CHECK(m.density >= 0.99);
}

TEST_CASE("Teddy: the realtime preset beats OpenCV DIS medium lifted to 3-D", "[flow]") {
  // The bar for `realtime`: more accurate than DIS (medium preset) + depth on the same pair,
  // both EPE3D and RMS_OF, computed here in the same run.  `fast` (no SIFT, 4 levels) is
  // printed for comparison: it cannot follow Teddy's large motions (docs/scene_flow.md).
  const auto t = teddy();
  if (!t) return;
  cv::Mat of;
  cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM)->calc(intensity_to_mat8(t->a.intensity), intensity_to_mat8(t->b.intensity), of);
  const optical_flow_field dis_of = optical_flow_from_mat(of);
  const auto dis = t->score(flow::lift_optical_flow(dis_of, t->a, t->b));
  const auto rt = t->score(flow::estimate_scene_flow(t->a, t->b, flow::preset::realtime));
  const auto fast = t->score(flow::estimate_scene_flow(t->a, t->b, flow::preset::fast));
  INFO("realtime EPE3D " << rt.epe3d_mm << " mm, RMS_OF " << rt.rms_of_px << " px, 99th pct " << rt.p99_of_px
                         << " px; DIS medium + depth " << dis.epe3d_mm << " mm, " << dis.rms_of_px << " px, "
                         << dis.p99_of_px << " px; fast " << fast.epe3d_mm << " mm, " << fast.rms_of_px << " px");
  CHECK(rt.epe3d_mm < dis.epe3d_mm);
  CHECK(rt.rms_of_px < dis.rms_of_px);
  CHECK(rt.p99_of_px < dis.p99_of_px);
  CHECK(rt.density >= 0.99);
}

TEST_CASE("the masked median uses the whole window at every radius, depth-less pixels skipped", "[flow]") {
  // A seeded random field with holes; the median at each pixel with depth is checked against
  // a sort of every in-window pixel with depth (the old solver kept only the first 121 of a
  // window for radius > 5).
  const int w = 23, h = 19;
  image<float> src(w, h), Z(w, h), out;
  std::uint32_t state = 12345u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      src(x, y) = next();
      Z(x, y) = next() < 0.2f ? std::numeric_limits<float>::quiet_NaN() : 1.f + next();
    }
  for (int r : {0, 1, 3, 6, 9}) {
    flow::detail::masked_median(src, Z, r, out);
    REQUIRE(out.width() == w);
    REQUIRE(out.height() == h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (std::isnan(Z(x, y))) {
          CHECK(out(x, y) == src(x, y));
          continue;
        }
        std::vector<float> win;
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx)
            if (!std::isnan(Z(xx, yy))) win.push_back(src(xx, yy));
        std::sort(win.begin(), win.end());
        CHECK(out(x, y) == win[win.size() / 2]);
      }
  }
  CHECK_THROWS_AS(flow::detail::masked_median(src, image<float>(w, h - 1), 3, out), kintraj::invalid_argument);
}


namespace {
/// Mean |v - truth| over the pixels at least 4 px inside the image whose depth in frame t is
/// beyond `z0` metres.
double mean_epe_beyond(const scene_flow_field& v, const test_scenes::scene& s, float z0) {
  double sum = 0;
  long n = 0;
  for (int y = 4; y < v.height() - 4; ++y)
    for (int x = 4; x < v.width() - 4; ++x)
      if (v.valid(x, y) && s.truth.valid(x, y) && s.t.depth_m(x, y) > z0) {
        sum += (v(x, y) - s.truth(x, y)).cast<double>().norm();
        ++n;
      }
  return sum / static_cast<double>(n);
}

/// `balanced` on `s` with its rigid prior (`with`, and the fitted motion) and without it.
struct prior_comparison {
  scene_flow_field with, without;
  flow::rigid_motion dominant;
};
prior_comparison solve_with_and_without_prior(const test_scenes::scene& s) {
  auto on = flow::parameters_for(flow::preset::balanced);
  REQUIRE(on.rigid_prior);
  auto off = on;
  off.rigid_prior = false;
  solver_t a(flow::make_default_energy(), on), b(flow::make_default_energy(), off);
  prior_comparison r;
  r.with = a.solve(s.t, s.t1);
  r.without = b.solve(s.t, s.t1);
  r.dominant = a.report().dominant_motion;
  return r;
}
}  // namespace

TEST_CASE("the rigid prior carries a plane's faint far part with the camera's motion", "[flow]") {
  // A static plane slanted away from the camera (1.9 m at the top of the image, 3.6 m at the
  // bottom), its texture at 30 % contrast beyond 2.7 m; the camera turns and moves.  The flow of
  // a static point under a turn grows with its depth, so the plain regulariser, which spreads
  // the textured part's flow over the faint part, gets the far part wrong; the prior spreads the
  // residual from the rigid motion fitted on the textured part, zero there (docs/scene_flow.md,
  // "Rigid prior"; the far floor of the TUM pair is this case).  Measured: 9.8 -> 6.9 mm on the
  // faint part, 3.2 -> 2.3 mm over the image.
  const auto C = test_scenes::camera_moves({0.02, -0.005, 0.01}, 1.0);
  const flow::rigid_motion T = C.inverse();
  test_scenes::plane p;
  p.p0 = {0.f, 0.f, 2.5f};
  p.n = Eigen::Vector3f(0.f, 0.6f, -0.8f);
  p.tex = test_scenes::texture(5);
  p.faint_beyond_z = 2.7f;
  p.far_contrast = 0.3f;
  p.R = T.R.cast<float>();
  p.t = T.R.cast<float>() * p.p0 + T.t.cast<float>() - p.p0;
  const auto s = test_scenes::render(160, 120, {p}, 150.0);
  const auto [va, vb, D] = solve_with_and_without_prior(s);
  const double far_a = mean_epe_beyond(va, s, 2.9f), far_b = mean_epe_beyond(vb, s, 2.9f);
  const double all_a = test_scenes::mean_epe(va, s.truth, 4), all_b = test_scenes::mean_epe(vb, s.truth, 4);
  INFO("faint part beyond 2.9 m: " << far_a * 1e3 << " mm with the prior, " << far_b * 1e3
                                   << " mm without; whole image " << all_a * 1e3 << " / " << all_b * 1e3 << " mm");
  CHECK(far_a < 0.8 * far_b);
  CHECK(all_a < 0.8 * all_b);
  CHECK(all_finite_where_depth(va, s.t.depth_m));
  // The fitted dominant motion is the camera's inverse.
  CHECK((D.t - T.t).norm() < 2e-3);
  CHECK(Eigen::AngleAxisd(D.R.transpose() * T.R).angle() < 0.2 * 3.14159265358979 / 180.0);
}

TEST_CASE("the rigid prior does not carry a faint static background with a textured object", "[flow]") {
  // The prior's failure mode: under a static camera a textured plane (a third of the image)
  // moves in front of a static wall at 10 % contrast, so the texture-weighted fit finds the
  // object's motion.  The wall must keep (nearly) its own, zero, flow: measured 0.77 mm without
  // the prior, 1.19 mm with it; 57 mm with the coarsest level re-solved from the prior's flow,
  // which is why the solver does not do that.
  test_scenes::plane back, front;
  back.p0 = {0, 0, 2.5f};
  back.tex = test_scenes::texture(4);
  for (auto& amp : back.tex.amp) amp *= 0.1f;
  front.p0 = {0, 0, 1.2f};
  front.half = 0.3f;
  front.t = {0.02f, -0.01f, 0.015f};
  front.R = Eigen::AngleAxisf(0.03f, Eigen::Vector3f::UnitY()).toRotationMatrix();
  front.tex = test_scenes::texture(9);
  const auto s = test_scenes::render(160, 120, {back, front}, 150.0);
  const auto [va, vb, D] = solve_with_and_without_prior(s);
  const double wa = mean_epe_beyond(va, s, 2.0f), wb = mean_epe_beyond(vb, s, 2.0f);
  INFO("wall: " << wa * 1e3 << " mm with the prior, " << wb * 1e3 << " mm without; fitted |t| " << D.t.norm() * 1e3
                << " mm");
  CHECK(D.t.norm() > 0.01);  // the fit did find the object's motion
  CHECK(wa < 2.0 * wb);
  CHECK(wa < 2e-3);
}

TEST_CASE("the rigid prior changes nothing that matters under a static camera", "[flow]") {
  // A static textured wall and a plane in front of it moving on its own: the dominant motion
  // is the wall's (none), so the prior's flow is ~0 and the solution is the plain regulariser's.
  test_scenes::plane back, front;
  back.p0 = {0, 0, 2.f};
  back.tex = test_scenes::texture(4);
  front.p0 = {0, 0, 1.2f};
  front.half = 0.15f;
  front.t = {0.015f, -0.01f, 0.02f};
  front.tex = test_scenes::texture(9);
  const auto s = test_scenes::render(120, 90, {back, front});
  const auto [va, vb, D] = solve_with_and_without_prior(s);
  const double ea = test_scenes::mean_epe(va, s.truth, 4), eb = test_scenes::mean_epe(vb, s.truth, 4);
  INFO("with the prior " << ea * 1e3 << " mm, without " << eb * 1e3 << " mm");
  CHECK(ea < eb + 2e-4);
  CHECK(D.t.norm() < 1e-3);
  CHECK(D.angle_rad() < 1e-3);
}
