#include "kintraj/flow/occlusion.hpp"

#include <catch2/catch.hpp>

#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "kintraj/flow/estimate_scene_flow.hpp"
#include "kintraj/flow/flow_metrics.hpp"
#include "kintraj/io/camera_io.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/opencv/convert.hpp"
#include "test_support.hpp"

using namespace kintraj;

namespace {
constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();

// A fronto-parallel square at 1 m (columns [x0, x0 + side) of frame t, rows [y0, y0 + side))
// moving d pixels to the right in front of a static wall at 2 m: the exact forward flow (t ->
// t+1) and backward flow (t+1 -> t) in the image plane, and the frames' depths.  The wall
// columns [x0 + side, x0 + side + d) of frame t are hidden in frame t+1: the occluded band.
struct occluding_square {
  int w = 48, h = 40, x0 = 10, y0 = 12, side = 14, d = 3;
  bool in_square(int x, int y, int shift) const { return x >= x0 + shift && x < x0 + side + shift && y >= y0 && y < y0 + side; }
  bool occluded(int x, int y) const { return !in_square(x, y, 0) && in_square(x, y, d); }
  optical_flow_field forward() const {
    optical_flow_field f{image<float>(w, h, 0.f), image<float>(w, h, 0.f)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (in_square(x, y, 0)) f.u(x, y) = static_cast<float>(d);
    return f;
  }
  optical_flow_field backward() const {
    optical_flow_field f{image<float>(w, h, 0.f), image<float>(w, h, 0.f)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (in_square(x, y, d)) f.u(x, y) = static_cast<float>(-d);
    return f;
  }
  image<float> depth(int shift) const {
    image<float> z(w, h, 2.f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (in_square(x, y, shift)) z(x, y) = 1.f;
    return z;
  }
  /// Frames t and t+1 seen with f = 50 px (so the square moves d / 50 m), uniform intensities.
  std::pair<rgbd_frame, rgbd_frame> frames(float intensity_t, float intensity_t1) const {
    std::pair<rgbd_frame, rgbd_frame> f;
    f.first.camera = f.second.camera = pinhole_camera<double>{50, 50, 24, 20};
    f.first.depth_m = depth(0);
    f.second.depth_m = depth(d);
    f.first.intensity = image<float>(w, h, intensity_t);
    f.second.intensity = image<float>(w, h, intensity_t1);
    return f;
  }
};
}  // namespace

TEST_CASE("forward_backward_check flags exactly the pixels an occluder covers", "[flow]") {
  // Law: with exact flows, |w + w^(x + w)| is 0 wherever the point is seen in both frames and d
  // (the occluder's motion coming back) on the wall the square moves onto.
  const occluding_square s;
  const auto m = flow::forward_backward_check(s.forward(), s.backward());
  int flagged = 0, wrong = 0, band = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      flagged += m(x, y) != 0;
      band += s.occluded(x, y);
      wrong += (m(x, y) != 0) != s.occluded(x, y);
    }
  CHECK(band == s.side * s.d);
  CHECK(flagged == band);
  CHECK(wrong == 0);
  // The check is directional: the band the square uncovers is seen in t+1 but is square in t,
  // whose flow the backward flow confirms; so is the whole square.
  for (int y = s.y0; y < s.y0 + s.side; ++y) CHECK(m(s.x0, y) == 0);
}

TEST_CASE("forward_backward_check: the bound of Sundaram et al., missing flows and the image border", "[flow]") {
  // One pixel moving u = 10 px; the backward flow returns -10 + e.  Eq. 5 with the defaults:
  // flagged iff e^2 > 0.01 (10^2 + (10 - e)^2) + 0.5, i.e. e > 1.6944... (root of
  // 0.99 e^2 + 0.2 e - 2.5 = 0).
  const double e_star = (-0.2 + std::sqrt(0.04 + 4 * 0.99 * 2.5)) / (2 * 0.99);
  auto check_at = [](double e) {
    optical_flow_field f{image<float>(24, 8, 0.f), image<float>(24, 8, 0.f)};
    optical_flow_field b{image<float>(24, 8, 0.f), image<float>(24, 8, 0.f)};
    f.u(2, 4) = 10.f;
    b.u(12, 4) = static_cast<float>(-10 + e);
    return flow::forward_backward_check(f, b)(2, 4);
  };
  CHECK(check_at(e_star - 0.01) == 0);
  CHECK(check_at(e_star + 0.01) == 255);
  // The relative part: the same e passes at twice the motion.
  {
    optical_flow_field f{image<float>(40, 8, 0.f), image<float>(40, 8, 0.f)}, b = f;
    f.u(2, 4) = 20.f;
    b.u(22, 4) = static_cast<float>(-20 + e_star + 0.01);
    CHECK(flow::forward_backward_check(f, b)(2, 4) == 0);
    CHECK(flow::forward_backward_check(f, b, {0.0, 0.5})(2, 4) == 255);  // no relative part
  }
  optical_flow_field f{image<float>(16, 8, 0.f), image<float>(16, 8, 0.f)}, b = f;
  f.u(3, 3) = nan_f;   // no forward estimate: nothing to flag
  f.u(5, 3) = 30.f;    // leaves the image: not seen in t+1
  f.u(7, 3) = 2.f;     // lands next to a hole of the backward flow: unknown, not flagged
  b.u(9, 4) = nan_f;
  const auto m = flow::forward_backward_check(f, b);
  CHECK(m(3, 3) == 0);
  CHECK(m(5, 3) == 255);
  CHECK(m(7, 3) == 0);
  CHECK(m(1, 1) == 0);
  CHECK_THROWS_AS(flow::forward_backward_check(f, optical_flow_field{image<float>(8, 8), image<float>(8, 8)}), invalid_argument);
  CHECK_THROWS_AS(flow::forward_backward_check(f, b, {-0.1, 0.5}), invalid_argument);
  CHECK_THROWS_AS(flow::forward_backward_check(f, b, {0.01, nan_f}), invalid_argument);
}

TEST_CASE("forward_backward_check of scene flows equals the check of the image-plane flows they imply", "[flow]") {
  // The square of the first test in 3-D: at 1 m with f = 50 px it moves d / 50 m to the right.
  const occluding_square s;
  const auto [t, t1] = s.frames(0.5f, 0.5f);
  scene_flow_field fwd(s.w, s.h), bwd(s.w, s.h);
  const float dx = static_cast<float>(s.d) / 50.f;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      fwd.set(x, y, Eigen::Vector3f(s.in_square(x, y, 0) ? dx : 0.f, 0, 0));
      bwd.set(x, y, Eigen::Vector3f(s.in_square(x, y, s.d) ? -dx : 0.f, 0, 0));
    }
  const auto m3 = flow::forward_backward_check(fwd, t, bwd, t1);
  const auto m2 = flow::forward_backward_check(to_optical_flow(fwd, t.depth_m, t.camera), to_optical_flow(bwd, t1.depth_m, t1.camera));
  int differ = 0, flagged = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) differ += m3(x, y) != m2(x, y), flagged += m3(x, y) != 0;
  CHECK(differ == 0);
  CHECK(flagged == s.side * s.d);
  CHECK_THROWS_AS(flow::forward_backward_check(fwd, t, scene_flow_field(8, 8), t1), invalid_argument);
}

TEST_CASE("fill_inconsistent takes the motion of the flagged pixel's own surface, not the occluder's", "[flow]") {
  // The occluded wall band gets a wrong flow (as a solver's fill-in would give it: the square's
  // motion); the fill must restore the wall's 0 from the wall pixels beside it, although the
  // square's pixels are as near.
  const occluding_square s;
  const image<float> z = s.depth(0);
  scene_flow_field v(s.w, s.h);
  const Eigen::Vector3f square_motion(0.06f, 0, 0), wall_motion(0, 0, 0);
  image<std::uint8_t> flagged(s.w, s.h, std::uint8_t{0});
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      v.set(x, y, s.in_square(x, y, 0) || s.occluded(x, y) ? square_motion : wall_motion);
      if (s.occluded(x, y)) flagged(x, y) = 255;
    }
  v.set(0, 0, Eigen::Vector3f(nan_f, nan_f, nan_f));  // no estimate: stays so
  const auto out = flow::fill_inconsistent(v, flagged, z);
  double worst = 0;
  int unchanged = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      if (s.occluded(x, y)) worst = std::max(worst, double((out(x, y) - wall_motion).norm()));
      else if (x || y) unchanged += out(x, y) == v(x, y);
    }
  CHECK(worst == 0);
  CHECK(unchanged == s.w * s.h - s.side * s.d - 1);
  CHECK_FALSE(out.valid(0, 0));

  // Without a pixel of its own depth within the radius a flagged pixel keeps its flow; with
  // a larger radius the window grows until it finds one.
  image<float> z2(9, 9, 1.f);
  z2(8, 8) = 1.01f;
  scene_flow_field v2(9, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x) v2.set(x, y, Eigen::Vector3f(1, 0, 0));
  v2.set(0, 0, Eigen::Vector3f(5, 0, 0));
  v2.set(8, 8, Eigen::Vector3f(0, 2, 0));
  z2(0, 0) = 1.01f;
  image<std::uint8_t> f2(9, 9, std::uint8_t{0});
  f2(0, 0) = 255;
  CHECK(flow::fill_inconsistent(v2, f2, z2, {4, 0.001})(0, 0) == Eigen::Vector3f(5, 0, 0));
  CHECK(flow::fill_inconsistent(v2, f2, z2, {8, 0.001})(0, 0) == Eigen::Vector3f(0, 2, 0));
  CHECK_THROWS_AS(flow::fill_inconsistent(v2, image<std::uint8_t>(3, 3), z2), invalid_argument);
  CHECK_THROWS_AS(flow::fill_inconsistent(v2, f2, z2, {0, 0.03}), invalid_argument);
  CHECK_THROWS_AS(flow::fill_inconsistent(v2, f2, z2, {16, -1}), invalid_argument);
}

TEST_CASE("solve_with_occlusion_fill with exact flows gives the truth on the occluded band", "[flow]") {
  // A solver that knows the answer but, like a variational one, gives the occluded wall band
  // the occluder's image motion (its data term there matches nothing); the check and the fill must
  // turn that into the wall's true motion, 0, and leave every other pixel exact.
  const occluding_square s;
  const auto [t, t1] = s.frames(0.25f, 0.75f);  // the intensity tells the solver which direction it is asked
  const float dx = static_cast<float>(s.d) / 50.f;
  struct oracle {
    const occluding_square* s;
    float dx;
    int calls = 0;
    scene_flow_field solve(const rgbd_frame& a, const rgbd_frame&) {
      ++calls;
      const bool forward = a.intensity(0, 0) < 0.5f;
      scene_flow_field v(s->w, s->h);
      for (int y = 0; y < s->h; ++y)
        for (int x = 0; x < s->w; ++x) {
          float vx = 0.f;
          if (forward && s->in_square(x, y, 0)) vx = dx;
          if (forward && s->occluded(x, y)) vx = 2 * dx;  // at 2 m: the square's 3 px in the image
          if (!forward && s->in_square(x, y, s->d)) vx = -dx;
          v.set(x, y, Eigen::Vector3f(vx, 0, 0));
        }
      return v;
    }
  } solver{&s, dx};
  const auto r = flow::solve_with_occlusion_fill(solver, t, t1);
  CHECK(solver.calls == 2);
  int flagged = 0, wrong = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      flagged += r.inconsistent(x, y) != 0;
      const Eigen::Vector3f truth(s.in_square(x, y, 0) ? dx : 0.f, 0, 0);
      wrong += (r.flow(x, y) - truth).norm() > 1e-6f;
    }
  CHECK(flagged == s.side * s.d);
  CHECK(wrong == 0);
}

TEST_CASE("Teddy: the forward-backward check finds the occlusions, and the fill lowers the all-pixel RMS", "[flow]") {
  // Middlebury's masks: all.png (every pixel with a true disparity) and nonocc.png (those seen
  // in both views); their difference is the true occlusion.  Measured 2026-12-25 (balanced):
  // 10.0% flagged, precision 92.6%, recall 86.7%; RMS_OF over all.png 1.204 -> 0.966 px, 99th
  // percentile 5.63 -> 2.89 px; over the usual nonocc mask 0.741 -> 0.664 px.
  const auto dir = testing_support::data_path("middlebury-teddy");
  if (!dir) return;
  const auto cam = io::read_camera(*dir / "camera.yaml");
  const auto a = io::read_rgbd_frame(*dir / "rgb1.png", *dir / "depth1.png", cam);
  const auto b = io::read_rgbd_frame(*dir / "rgb2.png", *dir / "depth2.png", cam);
  const auto gt = io::read_pfm(*dir / "gt_scene_flow.pfm");
  const auto gt_of = io::read_flo(*dir / "gt_optical_flow.flo");
  const auto scored = to_image<std::uint8_t>(io::read_image_file(*dir / "gt_mask.png"));
  const cv::Mat all = cv::imread((*dir / "original" / "all.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat nonocc = cv::imread((*dir / "original" / "nonocc.png").string(), cv::IMREAD_GRAYSCALE);
  REQUIRE(all.cols == a.width());
  REQUIRE(nonocc.rows == a.height());
  image<std::uint8_t> every(a.width(), a.height(), std::uint8_t{0});
  long truth = 0, hit = 0, flagged = 0;
  auto solver = flow::make_solver(flow::preset::balanced);
  const auto r = flow::solve_with_occlusion_fill(solver, a, b);
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (all.at<std::uint8_t>(y, x) != 255 || !gt.valid(x, y) || !std::isfinite(a.depth_m(x, y))) continue;
      every(x, y) = 255;
      const bool occluded = nonocc.at<std::uint8_t>(y, x) != 255, f = r.inconsistent(x, y) != 0;
      truth += occluded, flagged += f, hit += occluded && f;
    }
  const double precision = double(hit) / double(flagged), recall = double(hit) / double(truth);
  const auto raw = flow::make_solver(flow::preset::balanced).solve(a, b);
  const auto before = flow::score_scene_flow(raw, gt, gt_of, every, a.depth_m, cam);
  const auto after = flow::score_scene_flow(r.flow, gt, gt_of, every, a.depth_m, cam);
  const auto usual = flow::score_scene_flow(r.flow, gt, gt_of, scored, a.depth_m, cam);
  INFO("precision " << precision << ", recall " << recall << "; all-pixel RMS_OF " << before.rms_of_px << " -> "
                    << after.rms_of_px << " px, 99th pct " << before.p99_of_px << " -> " << after.p99_of_px
                    << "; usual mask RMS_OF " << usual.rms_of_px);
  CHECK(precision >= 0.85);
  CHECK(recall >= 0.8);
  CHECK(after.rms_of_px <= 1.05);
  CHECK(after.rms_of_px < before.rms_of_px - 0.15);
  CHECK(after.p99_of_px < 0.7 * before.p99_of_px);
  CHECK(usual.rms_of_px <= 0.70);
}
