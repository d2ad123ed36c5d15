#ifndef KINTRAJ_FLOW_SCENE_FLOW_SOLVER_HPP
#define KINTRAJ_FLOW_SCENE_FLOW_SOLVER_HPP

/// \file
/// `scene_flow_solver<Energy>`: coarse-to-fine warping, IRLS with lagged weights and
/// red-black SOR on the 3x3-per-pixel normal equations (docs/scene_flow.md, "Solver").

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/core/image.hpp"
#include "kintraj/core/rgbd_frame.hpp"
#include "kintraj/core/scene_flow_field.hpp"
#include "kintraj/detail/bilinear.hpp"
#include "kintraj/detail/openmp.hpp"
#include "kintraj/flow/concepts.hpp"
#include "kintraj/flow/dominant_motion.hpp"
#include "kintraj/flow/linearisation.hpp"
#include "kintraj/flow/pyramid.hpp"
#include "kintraj/flow/scene_flow_energy.hpp"
#include "kintraj/flow/solver_parameters.hpp"
#include "kintraj/opencv/convert.hpp"
#include "kintraj/opencv/median_blur.hpp"

namespace kintraj::flow {

namespace detail {

/// The (2r+1)^2 median of `src` over the window's pixels where `Z` has depth, written at
/// the pixels where `Z` has depth (elsewhere `src` is copied).  The whole window counts,
/// whatever r (a window of any size is sorted in full; the median of an even count is the
/// upper middle value).  `out` is resized to `src`'s size; `src`, `Z` and `out` are distinct.
inline void masked_median(const image<float>& src, const image<float>& Z, int r, image<float>& out) {
  if (r < 0) throw invalid_argument("masked_median: radius must be >= 0");
  if (Z.width() != src.width() || Z.height() != src.height())
    throw invalid_argument("masked_median: depth and flow sizes differ");
  const int w = src.width(), h = src.height();
  out.reshape(w, h);
  KINTRAJ_OMP_PARALLEL_IF(static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels)
  {
    std::vector<float> buf(static_cast<std::size_t>(2 * r + 1) * static_cast<std::size_t>(2 * r + 1));
    KINTRAJ_OMP_FOR
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (std::isnan(Z(x, y))) {
          out(x, y) = src(x, y);
          continue;
        }
        std::size_t n = 0;
        for (int yy = std::max(y - r, 0); yy <= std::min(y + r, h - 1); ++yy)
          for (int xx = std::max(x - r, 0); xx <= std::min(x + r, w - 1); ++xx)
            if (!std::isnan(Z(xx, yy))) buf[n++] = src(xx, yy);
        std::nth_element(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n / 2), buf.begin() + static_cast<std::ptrdiff_t>(n));
        out(x, y) = buf[n / 2];
      }
  }
}

/// The solver's stages one at a time, for the benchmarks that time a single stage
/// (benchmarks/kintraj_bench_flow.cpp).  Not part of the public interface: its members
/// follow the solver's internals and may change with them.
struct solver_access;

}  // namespace detail

/// The smallest frame width and height the solver accepts, pixels: below it the image
/// gradients, the 3x3 regulariser stencil and the matching have no interior to work on.
inline constexpr int min_frame_side = 8;

/// E(v) at one level after one warp (warp 0 = before the first warp of that level).
struct energy_record {
  int level = 0;
  int warp = 0;
  double energy = 0;
};

/// What the last `solve` did: per-stage wall times (milliseconds) and, with
/// `solver_parameters::record_energy`, the energy after each warp.
struct solve_report {
  double pyramid_ms = 0, matching_ms = 0, solve_ms = 0, total_ms = 0;
  double init_ms = 0;  ///< the DIS initialisation (part of solve_ms)
  int levels = 0;  ///< pyramid levels built
  rigid_motion dominant_motion{};  ///< with solver_parameters::rigid_prior: the last fit (frame t to t+1)
  std::vector<energy_record> energy;
};

/// The variational scene-flow solver for an energy `Energy` (a `scene_flow_energy<...>`).
///
/// Per pyramid level, coarse to fine: `warps` times, every data term is linearised at the
/// current estimate v0 (r ~= r0 + J (v - v0)); then `irls_iterations` times the robust
/// weights are frozen at the current v (lagged IRLS: w = weight * rho'(r^2),
/// g = weight * omega * rho'(|grad v|^2)) and `sor_iterations` red-black SOR sweeps solve
/// the quadratic problem whose per-pixel normal equations are
///   (sum_k w_k J_k^T J_k + sum_n g_pn I) v_p = sum_k w_k J_k^T (J_k v0 - r0_k) + sum_n g_pn v_n.
/// With `solver_parameters::rigid_prior` the regulariser acts on r = v - o instead of v, o the
/// flow of the scene's dominant rigid motion (`fit_dominant_motion` on the current flow, refitted
/// before every warp): sum_n g_pn (o_p - o_n) joins the right-hand side.  A static scene under a
/// moving camera then has r = 0 everywhere although its flow grows with depth; a static
/// camera's dominant motion is ~0 and changes nothing (docs/scene_flow.md, "Rigid prior").
/// Flow is metric, so it is carried between levels by bilinear upsampling without rescaling.
/// Pixels without depth in frame t get no data term (the regulariser fills them) and are NaN
/// in the output.  Not thread-safe: one solver per thread (it reuses its buffers).
/// Threads: the solve runs on OpenMP's threads, including the OpenCV calls that matter (both
/// frames' SIFT, the pyramid's chains, the flow's resizes and median bands run as parallel
/// jobs).  OpenCV's own pool (TBB) only adds workers that compete for the cores, and the DIS
/// start of `initialisation::dis` is OpenCV's own parallel loop: call `run_opencv_on_openmp()`
/// (kintraj/opencv/threads.hpp) at the start of `main` so that OpenCV's loops share OpenMP's
/// threads, as every kintraj program does (docs/performance.md, "One thread pool"); without it,
/// `cv::setNumThreads(1)` is the next best on a machine with few cores.
template <class Energy>
class scene_flow_solver {
 public:
  explicit scene_flow_solver(solver_parameters p = {})
    requires std::default_initializable<Energy>
      : scene_flow_solver(Energy{}, p) {}
  explicit scene_flow_solver(Energy energy, solver_parameters p = {}) : energy_(std::move(energy)), params_(p) {
    params_.validate();
  }

  /// The scene flow from `t` to `t1` (metres per frame, camera of `t`).  Throws
  /// `invalid_argument` when the frames are invalid, differ in size, or `t` has no depth.
  scene_flow_field solve(const rgbd_frame& t, const rgbd_frame& t1) { return solve_impl(t, t1, nullptr); }

  /// As `solve`, starting from `initial` (e.g. the previous pair's flow) instead of zero;
  /// NaN in `initial` counts as zero.  `initial` must have the frames' size.
  scene_flow_field solve(const rgbd_frame& t, const rgbd_frame& t1, const scene_flow_field& initial) {
    if (initial.width() != t.width() || initial.height() != t.height())
      throw invalid_argument("scene_flow_solver: the initial flow is " + std::to_string(initial.width()) + "x" +
                             std::to_string(initial.height()) + " but the frames are " +
                             std::to_string(t.width()) + "x" + std::to_string(t.height()));
    return solve_impl(t, t1, &initial);
  }

  const solve_report& report() const noexcept { return report_; }
  Energy& energy() noexcept { return energy_; }
  const Energy& energy() const noexcept { return energy_; }
  const solver_parameters& parameters() const noexcept { return params_; }

 private:
  friend struct detail::solver_access;

  /// The pyramid of the last solve (finest first).
  const std::vector<level_data>& pyramid() const noexcept { return levels_; }

  /// Builds the pyramid and runs the terms' `begin_pair` hooks without solving (benchmarks).
  void prepare(const rgbd_frame& t, const rgbd_frame& t1) {
    check_inputs(t, t1);
    levels_ = build_pyramid(t, t1, params_.pyramid);
    begin_pair(t, t1);
  }

  /// One warp's linearisation of every data term at level `k` of the last pyramid, at the
  /// current flow of that level (zero unless set by a solve); for benchmarks.
  void linearise_level(int k) {
    start_level(k, true);
    linearise(levels_[static_cast<std::size_t>(k)]);
  }
  /// One IRLS iteration (weights, then the SOR sweeps) at level `k`, after `linearise_level(k)`.
  void irls_iteration_level(int k) {
    const auto& L = levels_[static_cast<std::size_t>(k)];
    // One thread team for the whole iteration: the passes below share out their rows
    // (KINTRAJ_OMP_FOR) and meet at a barrier after each, which red-black SOR needs anyway.
    const bool parallel = static_cast<long>(L.width()) * L.height() >= kintraj::detail::omp_min_pixels;
    KINTRAJ_OMP_PARALLEL_IF(parallel)
    {
      update_weights(L);
      for (int s = 0; s < params_.sor_iterations; ++s) {
        sor_sweep(L, 0);
        sor_sweep(L, 1);
      }
    }
  }
  /// The median filtering of the flow between warps at level `k` (benchmarks).
  void median_filter_level(int k) { median_filter(levels_[static_cast<std::size_t>(k)]); }

  static constexpr int C = Energy::residual_channels;
  using clock = std::chrono::steady_clock;
  static double ms_since(clock::time_point a) {
    return std::chrono::duration<double, std::milli>(clock::now() - a).count();
  }

  static void check_inputs(const rgbd_frame& t, const rgbd_frame& t1) {
    t.validate();
    t1.validate();
    if (t.width() != t1.width() || t.height() != t1.height())
      throw invalid_argument("scene_flow_solver: frame t is " + std::to_string(t.width()) + "x" +
                             std::to_string(t.height()) + " but frame t+1 is " + std::to_string(t1.width()) + "x" +
                             std::to_string(t1.height()));
    if (t.width() < min_frame_side || t.height() < min_frame_side)
      throw invalid_argument("scene_flow_solver: frames are " + std::to_string(t.width()) + "x" +
                             std::to_string(t.height()) + ", too small (at least " + std::to_string(min_frame_side) +
                             " pixels each way)");
    if (t.valid_depth_count() == 0) throw invalid_argument("scene_flow_solver: frame t has no depth at any pixel");
  }

  void begin_pair(const rgbd_frame& t, const rgbd_frame& t1) {
    energy_.for_each_data_term([&](auto& term, auto) {
      if constexpr (requires { term.begin_pair(t, t1); }) term.begin_pair(t, t1);
    });
  }

  scene_flow_field solve_impl(const rgbd_frame& t, const rgbd_frame& t1, const scene_flow_field* initial) {
    const auto t0 = clock::now();
    report_ = {};
    prior_fitted_ = false;
    check_inputs(t, t1);
    levels_ = build_pyramid(t, t1, params_.pyramid);
    report_.levels = static_cast<int>(levels_.size());
    report_.pyramid_ms = ms_since(t0);
    const auto t_match = clock::now();
    begin_pair(t, t1);
    report_.matching_ms = ms_since(t_match);
    const auto t_solve = clock::now();

    const int deepest = static_cast<int>(levels_.size()) - 1;
    const int coarsest = params_.coarsest_level < 0 ? deepest : std::min(params_.coarsest_level, deepest);
    const int finest = std::min(params_.finest_level, coarsest);
    for (int k = coarsest; k >= finest; --k) {
      const level_data& L = levels_[static_cast<std::size_t>(k)];
      if (k == coarsest) {
        v_ = {image<float>(L.width(), L.height(), 0.f), image<float>(L.width(), L.height(), 0.f),
              image<float>(L.width(), L.height(), 0.f)};
        if (initial) {
          const image<float>* src[3] = {&initial->vx, &initial->vy, &initial->vz};
          for (int c = 0; c < 3; ++c) v_[c] = resized(zero_nan(*src[c]), L.width(), L.height(), cv::INTER_AREA);
        } else if (params_.init == initialisation::dis) {
          const auto t_dis = clock::now();
          // DIS on level dis_level, or on a finer one where that level is narrower than 128 px:
          // its 8 px patches need the texture resolved (a 96x72 frame: 2.75 mm error from the
          // half-size DIS, 0.90 mm from the full-size one, for a 13 mm motion).
          int k_dis = std::min(params_.dis_level, deepest);
          while (k_dis > 0 && levels_[static_cast<std::size_t>(k_dis)].width() < 128) --k_dis;
          dis_start(k_dis, L);
          report_.init_ms = ms_since(t_dis);
        }
      } else {
        resize_flow(L.width(), L.height());
      }
      start_level(k, false);
      // The rigid prior is refitted before every warp; the energy recorded after a warp is the
      // one that warp minimised (regulariser on v - o with that warp's o).  No second pass from
      // v = o at the coarsest level: it gave the TUM pair 16.1 instead of 16.9 mm, but where a
      // textured object moves in front of a weakly textured static background it carried the
      // background with the object (0.8 -> 57 mm; docs/scene_flow.md, "Rigid prior").
      if (params_.rigid_prior) update_prior(L);
      if (params_.record_energy) report_.energy.push_back({k, 0, evaluate_energy(L)});
      for (int w = 0; w < params_.warps; ++w) {
        if (params_.rigid_prior && w > 0) update_prior(L);
        linearise(L);
        for (int it = 0; it < params_.irls_iterations; ++it) irls_iteration_level(k);
        if (params_.record_energy) report_.energy.push_back({k, w + 1, evaluate_energy(L)});
        if (params_.median_radius > 0) median_filter(L);
      }
    }
    scene_flow_field out;
    const int W = t.width(), H = t.height();
    if (finest > 0)
      resize_flow(W, H);
    out.vx = std::move(v_[0]);
    out.vy = std::move(v_[1]);
    out.vz = std::move(v_[2]);
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    KINTRAJ_OMP_PARALLEL_FOR_IF(static_cast<long>(W) * H >= kintraj::detail::omp_min_pixels_light)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (std::isnan(t.depth_m(x, y))) out.vx(x, y) = out.vy(x, y) = out.vz(x, y) = nan;
    v_ = {};
    report_.solve_ms = ms_since(t_solve);
    report_.total_ms = ms_since(t0);
    return out;
  }

  /// v_ at level `L` from DIS optical flow on level `k`'s intensities (initialisation::dis):
  /// u = DIS(I_t, I_{t+1}) at level k, then v = back_project(x + u, Z_{t+1}(x + u)) - X(x)
  /// (bilinear Z_{t+1}, level k's camera); where Z_{t+1} is missing there, the point keeps its
  /// depth (v = back_project(x + u, Z_t(x)) - X(x)); where frame t has no depth, v = 0 (the
  /// regulariser fills it in).  Then resized to L (INTER_AREA; metric, so no rescaling).
  /// Kept only if it lowers the mean absolute brightness residual below that of v = 0.
  /// Levels smaller than 24 px either way keep the zero start (too small for DIS's patches).
  void dis_start(int k, const level_data& L) {
    const level_data& D = levels_[static_cast<std::size_t>(k)];
    if (D.width() < 24 || D.height() < 24) return;
    if (!dis_) dis_ = cv::DISOpticalFlow::create(params_.dis_preset);
    cv::Mat a, b, f;
    as_mat(D.I1).convertTo(a, CV_8U, 255.0);
    as_mat(D.I2).convertTo(b, CV_8U, 255.0);
    dis_->calc(a, b, f);
    const int w = D.width(), h = D.height();
    std::array<image<float>, 3> v{image<float>(w, h, 0.f), image<float>(w, h, 0.f), image<float>(w, h, 0.f)};
    const auto& cam = D.camera;
    // One pass lifts the flow and scores it: the start must explain the images better than no
    // motion does, sum |I_{t+1}(x + u) - I_t(x)| over the pixels with depth against
    // sum |I_{t+1}(x) - I_t(x)|; otherwise (DIS locked onto an alias of a periodic texture, too
    // little texture) the solve starts from zero.  On the OpenMP threads: DIS runs on them too
    // (run_opencv_on_openmp), and a serial pass here left the second core waiting.
    double e_dis = 0, e_zero = 0;
    KINTRAJ_OMP(parallel for schedule(static) reduction(+ : e_dis, e_zero)
                    if (static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels))
    for (int y = 0; y < h; ++y) {
      const cv::Vec2f* fr = f.ptr<cv::Vec2f>(y);
      for (int x = 0; x < w; ++x) {
        const float z = D.Z1(x, y);
        if (std::isnan(z)) continue;
        const float x2 = static_cast<float>(x) + fr[x][0], y2 = static_cast<float>(y) + fr[x][1];
        const bool inside = x2 >= 0 && y2 >= 0 && x2 <= static_cast<float>(w - 1) && y2 <= static_cast<float>(h - 1);
        float z2 = inside ? kintraj::detail::bilinear(D.Z2, x2, y2) : std::numeric_limits<float>::quiet_NaN();
        if (std::isnan(z2)) z2 = z;
        const Eigen::Vector3f d = cam.back_project(x2, y2, z2) - cam.back_project(static_cast<float>(x), static_cast<float>(y), z);
        v[0](x, y) = d.x();
        v[1](x, y) = d.y();
        v[2](x, y) = d.z();
        const float xc = std::clamp(x2, 0.f, static_cast<float>(w - 1)), yc = std::clamp(y2, 0.f, static_cast<float>(h - 1));
        e_dis += std::abs(kintraj::detail::bilinear(D.I2, xc, yc) - D.I1(x, y));
        e_zero += std::abs(D.I2(x, y) - D.I1(x, y));
      }
    }
    if (!(e_dis < e_zero)) return;
    for (int c = 0; c < 3; ++c) v_[c] = resized(v[c], L.width(), L.height(), cv::INTER_AREA);
  }

  double evaluate_energy(const level_data& L) const {
    return energy_.evaluate(L, v_[0], v_[1], v_[2], prior_on_ ? &o_ : nullptr);
  }

  static image<float> zero_nan(const image<float>& a) {
    image<float> o(a.width(), a.height());
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x) o(x, y) = std::isnan(a(x, y)) ? 0.f : a(x, y);
    return o;
  }
  /// Bilinear resize of the three flow planes to w x h: one plane per job, on the OpenMP
  /// threads for large targets (each plane's cv::resize is the same call either way).
  void resize_flow(int w, int h) {
    const bool parallel = static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels_light;
    kintraj::detail::parallel_jobs(3, parallel, [&](int c) {
      auto& p = v_[static_cast<std::size_t>(c)];
      p = resized(p, w, h, cv::INTER_LINEAR);
    });
  }
  static image<float> resized(const image<float>& a, int w, int h, int interp) {
    if (a.width() == w && a.height() == h) return clone(a);
    image<float> o(w, h);
    cv::Mat dst = as_mat(o);
    cv::resize(as_mat(a), dst, cv::Size(w, h), 0, 0, interp);
    return o;
  }

  /// Allocates this level's buffers, runs the `begin_level` hooks and fills omega.
  void start_level(int k, bool keep_flow_if_sized) {
    const level_data& L = levels_[static_cast<std::size_t>(k)];
    const int w = L.width(), h = L.height();
    prior_on_ = false;
    if (keep_flow_if_sized && !(v_[0].width() == w && v_[0].height() == h))
      for (auto& p : v_) p = image<float>(w, h, 0.f);
    energy_.for_each_data_term([&](auto& term, auto) {
      if constexpr (requires { term.begin_level(L); }) term.begin_level(L);
    });
    term_weight_.clear();
    energy_.for_each_data_term([&](const auto& term, auto) {
      if constexpr (requires { term.level_weight(L); }) term_weight_.push_back(static_cast<float>(term.level_weight(L)));
      else term_weight_.push_back(static_cast<float>(term.weight));
    });
    // Every one of these planes is written before it is read (linearise, update_weights,
    // the omega loop below, the median's output), so they only need the right shape:
    // `reshape` reuses the storage of the finest level seen, no allocation or fill per level.
    for (auto& p : r0_) p.reshape(w, h);
    for (auto& p : J_) p.reshape(w, h);
    for (auto& p : v0_) p.reshape(w, h);
    for (auto& p : Ainv_) p.reshape(w, h);
    for (auto& p : b_) p.reshape(w, h);
    g_.reshape(w, h);
    damp_.reshape(w, h);
    omega_.reshape(w, h);
    tmp_.reshape(w, h);
    const auto& R = energy_.regulariser();
    KINTRAJ_OMP_PARALLEL_FOR_IF(static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) omega_(x, y) = R.edge_weight(L, x, y);
  }

  /// The rigid prior (solver_parameters::rigid_prior): fits the dominant rigid motion T to
  /// the current flow of level L (X = back_project(x, Z_t(x)) to X + v, on a grid of at most
  /// ~1,000 pixels with depth, each counted with its squared image gradient |grad I_{t+1}|^2:
  /// texture is what measures a flow) and writes o = T(X) - X at every pixel; pixels without depth
  /// take the median depth of the sampled ones (their flow is not scored; o only shapes what
  /// the regulariser fills in there).
  void update_prior(const level_data& L) {
    const int w = L.width(), h = L.height();
    const int step = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(w) * h / 1000.0)));
    prior_X_.clear();
    prior_Y_.clear();
    prior_z_.clear();
    prior_c_.clear();
    const auto& cam = L.camera;
    for (int y = 0; y < h; y += step)
      for (int x = 0; x < w; x += step) {
        const float z = L.Z1(x, y);
        if (std::isnan(z)) continue;
        const Eigen::Vector3d X = cam.back_project(static_cast<float>(x), static_cast<float>(y), z).template cast<double>();
        const Eigen::Vector3d v(v_[0](x, y), v_[1](x, y), v_[2](x, y));
        if (!v.allFinite()) continue;
        prior_X_.push_back(X);
        prior_Y_.push_back(X + v);
        prior_z_.push_back(z);
        prior_c_.push_back(static_cast<double>(sq(L.I2x(x, y)) + sq(L.I2y(x, y))));
      }
    for (auto& p : o_) p.reshape(w, h);
    double c_total = 0;
    for (const double c : prior_c_) c_total += c;
    if (prior_X_.size() < 3 || !(c_total > 0)) {
      for (auto& p : o_) p.fill(0.f);
      prior_on_ = true;
      return;
    }
    dominant_motion_parameters dp;
    const bool warm = prior_fitted_;
    if (warm) {
      dp.trimmed_steps = 1;
      dp.iterations = 2;
    }
    const dominant_motion_fit fit = fit_dominant_motion(prior_X_, prior_Y_, dp, warm ? &report_.dominant_motion : nullptr, prior_c_);
    prior_fitted_ = true;
    report_.dominant_motion = fit.motion;
    const auto mid = prior_z_.begin() + static_cast<std::ptrdiff_t>(prior_z_.size() / 2);
    std::nth_element(prior_z_.begin(), mid, prior_z_.end());
    const float z_fill = *mid;
    const Eigen::Matrix3f Rm = fit.motion.R.cast<float>() - Eigen::Matrix3f::Identity();
    const Eigen::Vector3f tm = fit.motion.t.cast<float>();
    KINTRAJ_OMP_PARALLEL_FOR_IF(static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels_light)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float z = L.Z1(x, y);
        if (std::isnan(z)) z = z_fill;
        const Eigen::Vector3f X = cam.back_project(static_cast<float>(x), static_cast<float>(y), z);
        const Eigen::Vector3f o = Rm * X + tm;
        o_[0](x, y) = o.x();
        o_[1](x, y) = o.y();
        o_[2](x, y) = o.z();
      }
    prior_on_ = true;
  }

  /// r0 and J for every data term and pixel at v0 = the current v (NaN r0 = term off).
  void linearise(const level_data& L) {
    const int w = L.width(), h = L.height();
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    // Rows handed out two at a time: a row's cost depends on how many of its pixels have
    // depth (the others skip the terms), and a static split left one thread waiting.
    KINTRAJ_OMP_PARALLEL_FOR_DYNAMIC2_IF(static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) v0_[c](x, y) = v_[c](x, y);
        pixel_state px;
        const bool ok = make_pixel_state(L, x, y, Eigen::Vector3f(v_[0](x, y), v_[1](x, y), v_[2](x, y)), px);
        energy_.for_each_data_term([&](const auto& term, auto first) {
          using T = std::remove_cvref_t<decltype(term)>;
          constexpr int O = decltype(first)::value;
          std::array<linear_residual, T::residual_count> res;
          const bool on = ok && term.linearise(L, px, res.data());
          for (int i = 0; i < T::residual_count; ++i) {
            const int c = O + i;
            r0_[c](x, y) = on ? res[i].r : nan;
            J_[3 * c](x, y) = on ? res[i].J_r_v[0] : 0.f;
            J_[3 * c + 1](x, y) = on ? res[i].J_r_v[1] : 0.f;
            J_[3 * c + 2](x, y) = on ? res[i].J_r_v[2] : 0.f;
          }
        });
      }
  }

  /// Lagged IRLS weights at the current v: g (regulariser) and the inverse of each pixel's
  /// 3x3 system matrix plus its data right-hand side.  Work-shared loops: call inside the
  /// iteration's parallel region (or serially).
  void update_weights(const level_data& L) {
    const int w = L.width(), h = L.height();
    const auto& R = energy_.regulariser();
    const image<float>&vx = v_[0], &vy = v_[1], &vz = v_[2];
    if (prior_on_) {
      // The rigid prior: the regulariser acts on r = v - o, o the dominant motion's flow.
      const image<float>&ox = o_[0], &oy = o_[1], &oz = o_[2];
      KINTRAJ_OMP_FOR
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          float s = 0;
          const float rx = vx(x, y) - ox(x, y), ry = vy(x, y) - oy(x, y), rz = vz(x, y) - oz(x, y);
          if (x + 1 < w)
            s += sq(vx(x + 1, y) - ox(x + 1, y) - rx) + sq(vy(x + 1, y) - oy(x + 1, y) - ry) +
                 sq(vz(x + 1, y) - oz(x + 1, y) - rz);
          if (y + 1 < h)
            s += sq(vx(x, y + 1) - ox(x, y + 1) - rx) + sq(vy(x, y + 1) - oy(x, y + 1) - ry) +
                 sq(vz(x, y + 1) - oz(x, y + 1) - rz);
          g_(x, y) = R.weight * omega_(x, y) * static_cast<float>(R.penalty.weight(s));
        }
    } else {
      KINTRAJ_OMP_FOR
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          float s = 0;
          if (x + 1 < w) s += sq(vx(x + 1, y) - vx(x, y)) + sq(vy(x + 1, y) - vy(x, y)) + sq(vz(x + 1, y) - vz(x, y));
          if (y + 1 < h) s += sq(vx(x, y + 1) - vx(x, y)) + sq(vy(x, y + 1) - vy(x, y)) + sq(vz(x, y + 1) - vz(x, y));
          g_(x, y) = R.weight * omega_(x, y) * static_cast<float>(R.penalty.weight(s));
        }
    }
    KINTRAJ_OMP_FOR
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0;
        const float v0x = v0_[0](x, y), v0y = v0_[1](x, y), v0z = v0_[2](x, y);
        const float dvx = vx(x, y) - v0x, dvy = vy(x, y) - v0y, dvz = vz(x, y) - v0z;
        int term_index = 0;
        energy_.for_each_data_term([&](const auto& term, auto first) {
          using T = std::remove_cvref_t<decltype(term)>;
          constexpr int O = decltype(first)::value;
          const float tw = term_weight_[static_cast<std::size_t>(term_index++)];
          for (int i = 0; i < T::residual_count; ++i) {
            const int c = O + i;
            const float r0 = r0_[c](x, y);
            if (std::isnan(r0)) continue;
            const float j0 = J_[3 * c](x, y), j1 = J_[3 * c + 1](x, y), j2 = J_[3 * c + 2](x, y);
            const float r = r0 + j0 * dvx + j1 * dvy + j2 * dvz;
            const float wt = tw * static_cast<float>(term.penalty.weight(r * r));
            const float rhs = wt * (j0 * v0x + j1 * v0y + j2 * v0z - r0);
            a00 += wt * j0 * j0;
            a01 += wt * j0 * j1;
            a02 += wt * j0 * j2;
            a11 += wt * j1 * j1;
            a12 += wt * j1 * j2;
            a22 += wt * j2 * j2;
            b0 += rhs * j0;
            b1 += rhs * j1;
            b2 += rhs * j2;
          }
        });
        float sw = 0;
        if (x + 1 < w) sw += g_(x, y);
        if (x > 0) sw += g_(x - 1, y);
        if (y + 1 < h) sw += g_(x, y);
        if (y > 0) sw += g_(x, y - 1);
        if (prior_on_) {
          // d/dv_p of sum_n g_pn |(v_p - o_p) - (v_n - o_n)|^2 = 0 moves sum_n g_pn (o_p - o_n)
          // to the right-hand side; the SOR sweep's neighbour sums stay those of v.
          auto add_prior = [&](float gn, int xn, int yn) {
            b0 += gn * (o_[0](x, y) - o_[0](xn, yn));
            b1 += gn * (o_[1](x, y) - o_[1](xn, yn));
            b2 += gn * (o_[2](x, y) - o_[2](xn, yn));
          };
          if (x + 1 < w) add_prior(g_(x, y), x + 1, y);
          if (x > 0) add_prior(g_(x - 1, y), x - 1, y);
          if (y + 1 < h) add_prior(g_(x, y), x, y + 1);
          if (y > 0) add_prior(g_(x, y - 1), x, y - 1);
        }
        // Proximal damping d (v_p - v_p^current) added to the pixel's equations: zero at the
        // fixed point, so the solution is unchanged, but it bounds the condition number of the
        // 3x3 matrix the SOR step inverts in float.  Without it a pixel whose regulariser
        // weight vanishes (omega = exp(-alpha |grad Z|) ~ 1e-9 at a far depth edge) is left
        // with a rank-1 brightness matrix, its float inverse is garbage and the flow diverged
        // (the TUM pair, realtime preset: |v| ~ 1e19 m).
        // solver_parameters::damping = 0 (the fast preset) leaves damp_ exactly 0: the undamped
        // solver, bit for bit.
        const float d = params_.damping * (a00 + a11 + a22);
        damp_(x, y) = d;
        sw += d + 1e-12f;
        a00 += sw;
        a11 += sw;
        a22 += sw;
        // Inverse of the symmetric 3x3 by cofactors, in double: depth terms at slanted
        // surfaces make the matrix badly conditioned for float cofactors.
        const double d00 = a00, d01 = a01, d02 = a02, d11 = a11, d12 = a12, d22 = a22;
        const double c00 = d11 * d22 - d12 * d12, c01 = d02 * d12 - d01 * d22, c02 = d01 * d12 - d02 * d11;
        const double c11 = d00 * d22 - d02 * d02, c12 = d01 * d02 - d00 * d12, c22 = d00 * d11 - d01 * d01;
        const double det = d00 * c00 + d01 * c01 + d02 * c02;
        const double id = det > 0 ? 1.0 / det : 0.0;
        Ainv_[0](x, y) = static_cast<float>(c00 * id);
        Ainv_[1](x, y) = static_cast<float>(c01 * id);
        Ainv_[2](x, y) = static_cast<float>(c02 * id);
        Ainv_[3](x, y) = static_cast<float>(c11 * id);
        Ainv_[4](x, y) = static_cast<float>(c12 * id);
        Ainv_[5](x, y) = static_cast<float>(c22 * id);
        b_[0](x, y) = b0;
        b_[1](x, y) = b1;
        b_[2](x, y) = b2;
      }
  }

  /// One half sweep of red-black SOR over the pixels with (x + y) % 2 == colour; a
  /// work-shared loop, like `update_weights`.
  void sor_sweep(const level_data& L, int colour) {
    const int w = L.width(), h = L.height();
    const float om = params_.sor_relaxation;
    image<float>&vx = v_[0], &vy = v_[1], &vz = v_[2];
    KINTRAJ_OMP_FOR
    for (int y = 0; y < h; ++y) {
      const float* g = g_.row(y);
      const float* gu = y > 0 ? g_.row(y - 1) : nullptr;
      for (int x = (y + colour) & 1; x < w; x += 2) {
        const float d = damp_(x, y);
        float q0 = b_[0](x, y) + d * vx(x, y), q1 = b_[1](x, y) + d * vy(x, y), q2 = b_[2](x, y) + d * vz(x, y);
        auto add = [&](float wn, int xn, int yn) {
          q0 += wn * vx(xn, yn);
          q1 += wn * vy(xn, yn);
          q2 += wn * vz(xn, yn);
        };
        if (x + 1 < w) add(g[x], x + 1, y);
        if (x > 0) add(g[x - 1], x - 1, y);
        if (y + 1 < h) add(g[x], x, y + 1);
        if (y > 0) add(gu[x], x, y - 1);
        const float i00 = Ainv_[0](x, y), i01 = Ainv_[1](x, y), i02 = Ainv_[2](x, y);
        const float i11 = Ainv_[3](x, y), i12 = Ainv_[4](x, y), i22 = Ainv_[5](x, y);
        const float n0 = i00 * q0 + i01 * q1 + i02 * q2;
        const float n1 = i01 * q0 + i11 * q1 + i12 * q2;
        const float n2 = i02 * q0 + i12 * q1 + i22 * q2;
        vx(x, y) += om * (n0 - vx(x, y));
        vy(x, y) += om * (n1 - vy(x, y));
        vz(x, y) += om * (n2 - vz(x, y));
      }
    }
  }

  /// (2r+1)^2 median of each component; for r > 2 over the window's pixels that have depth
  /// (frame t), applied at pixels with depth (Sun, Roth & Black 2010: median filtering between warps).
  void median_filter(const level_data& L) {
    const int r = params_.median_radius;
    const int w = L.width(), h = L.height();
    const bool parallel = static_cast<long>(w) * h >= kintraj::detail::omp_min_pixels_light;
    for (int c = 0; c < 3; ++c) {
      // With the rigid prior the median is of r = v - o, then v = median(r) + o: a turning
      // camera's flow grows with depth, and the median of v itself would pull a far pixel
      // toward nearer neighbours.
      if (prior_on_) {
        KINTRAJ_OMP_PARALLEL_FOR_IF(parallel)
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) v_[c](x, y) -= o_[c](x, y);
      }
      if (r <= 2) {
        // OpenCV's vectorised float median (3x3, 5x5) over every pixel, in bands on the OpenMP
        // threads; pixels without depth hold the regulariser's fill-in, so they are plausible
        // neighbours.
        median_blur(v_[c], tmp_, 2 * r + 1);
      } else {
        detail::masked_median(v_[c], L.Z1, r, tmp_);
      }
      std::swap(v_[c], tmp_);
      if (prior_on_) {
        KINTRAJ_OMP_PARALLEL_FOR_IF(parallel)
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) v_[c](x, y) += o_[c](x, y);
      }
    }
  }

  static constexpr float sq(float a) noexcept { return a * a; }

  Energy energy_;
  solver_parameters params_;
  solve_report report_;
  std::vector<level_data> levels_;
  std::array<image<float>, 3> v_, v0_, b_;
  std::array<image<float>, 6> Ainv_;
  std::array<image<float>, C> r0_;
  std::array<image<float>, 3 * C> J_;
  image<float> g_, damp_, omega_, tmp_;
  std::array<image<float>, 3> o_;  // the rigid prior's flow o = T(X) - X (rigid_prior)
  bool prior_on_ = false;          // o_ is set for the current level
  bool prior_fitted_ = false;      // report_.dominant_motion holds a fit of this solve
  std::vector<Eigen::Vector3d> prior_X_, prior_Y_;
  std::vector<float> prior_z_;
  std::vector<double> prior_c_;
  std::vector<float> term_weight_;  // each data term's weight at the current level
  cv::Ptr<cv::DISOpticalFlow> dis_;  // created on the first DIS initialisation, then reused
};

namespace detail {

struct solver_access {
  /// The pyramid of the last solve or `prepare` (finest first).
  template <class Energy>
  static const auto& pyramid(const scene_flow_solver<Energy>& s) noexcept { return s.levels_; }
  /// Builds the pyramid and runs the terms' `begin_pair` hooks without solving.
  template <class Energy>
  static void prepare(scene_flow_solver<Energy>& s, const rgbd_frame& t, const rgbd_frame& t1) { s.prepare(t, t1); }
  /// One warp's linearisation of every data term at level `k`, at that level's current flow.
  template <class Energy>
  static void linearise_level(scene_flow_solver<Energy>& s, int k) { s.linearise_level(k); }
  /// One IRLS iteration (weights, then the SOR sweeps) at level `k`, after `linearise_level`.
  template <class Energy>
  static void irls_iteration_level(scene_flow_solver<Energy>& s, int k) { s.irls_iteration_level(k); }
  /// The median filtering of the flow between warps at level `k`.
  template <class Energy>
  static void median_filter_level(scene_flow_solver<Energy>& s, int k) { s.median_filter_level(k); }
};

}  // namespace detail

}  // namespace kintraj::flow

#endif  // KINTRAJ_FLOW_SCENE_FLOW_SOLVER_HPP
