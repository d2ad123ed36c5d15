#ifndef KINTRAJ_KINEMATICS_DESCRIPTOR_HPP
#define KINTRAJ_KINEMATICS_DESCRIPTOR_HPP

/// \file
/// `descriptor<F...>`: features concatenated into one vector; the paper's 8-scalar
/// kinematic descriptor; windowing of long trajectories; descriptor matrices.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "kintraj/core/error.hpp"
#include "kintraj/kinematics/concepts.hpp"
#include "kintraj/kinematics/curvature.hpp"
#include "kintraj/kinematics/speed.hpp"
#include "kintraj/kinematics/statistics.hpp"
#include "kintraj/kinematics/torsion.hpp"
#include "kintraj/kinematics/velocity_angle.hpp"

namespace kintraj::kinematics {

/// The concatenation (f_1(t), ..., f_n(t)) of kinematic features; itself a
/// `KinematicFeature` of dimension sum(F::dimension), and a `MirrorSymmetricFeature` when
/// every part is one.
template <KinematicFeature... F>
struct descriptor {
  static constexpr int dimension = (0 + ... + static_cast<int>(F::dimension));
  static constexpr int min_points = std::max({1, static_cast<int>(F::min_points)...});
  std::tuple<F...> parts;

  /// The parts' parities, side by side.
  static Eigen::Matrix<double, dimension, 1> mirror_parity()
    requires(MirrorSymmetricFeature<F> && ...)
  {
    Eigen::Matrix<double, dimension, 1> out;
    int at = 0;
    ((out.template segment<F::dimension>(at) = F::mirror_parity(), at += F::dimension), ...);
    return out;
  }

  Eigen::Matrix<double, dimension, 1> operator()(const trajectory& t) const {
    Eigen::Matrix<double, dimension, 1> out;
    int at = 0;
    std::apply([&](const auto&... f) { ((out.template segment<std::decay_t<decltype(f)>::dimension>(at) = f(t),
                                         at += std::decay_t<decltype(f)>::dimension), ...); }, parts);
    return out;
  }
};

/// Parameters of the paper's descriptor (Castillo et al., Sec. 3): mean and
/// standard deviation of speed, velocity angle, curvature and torsion.
struct kinematic_params {
  double fps = 30;                     ///< frame rate (frames per second)
  double smoothing_sigma_frames = 1.5; ///< Gaussian smoothing of positions in time (frames)
  double step_m = 0.01;                ///< arc-length step for curvature and torsion (metres)
  double min_speed_mps = 0.05;         ///< velocity angle invalid below this speed (m/s)
  double min_height_m = 2e-4;          ///< torsion invalid for triangles flatter than this (metres)
  bool compress_tails = true;          ///< log-compress curvature and torsion (scale = step_m)
};

/// The 8-scalar descriptor type: statistics of speed, velocity angle, curvature, torsion.
using paper_descriptor = descriptor<statistics<speed>, statistics<velocity_angle>, statistics<curvature>, statistics<torsion>>;
static_assert(KinematicFeature<paper_descriptor> && paper_descriptor::dimension == 8);
static_assert(MirrorSymmetricFeature<paper_descriptor>);

/// The paper's descriptor with the given parameters.  Entry order: speed mean, std
/// (m/s); velocity-angle mean, std (rad); curvature mean, std; torsion mean, std
/// (1/m, or log-compressed turning per step when `compress_tails`).
inline paper_descriptor make_paper_descriptor(const kinematic_params& k = {}) {
  const double sc = k.compress_tails ? k.step_m : 0.0;
  return paper_descriptor{{statistics<speed>{speed{k.fps, k.smoothing_sigma_frames}, 0.0},
                           statistics<velocity_angle>{velocity_angle{k.fps, k.smoothing_sigma_frames, k.min_speed_mps}, 0.0},
                           statistics<curvature>{curvature{k.smoothing_sigma_frames, k.step_m}, sc},
                           statistics<torsion>{torsion{k.smoothing_sigma_frames, k.step_m, k.min_height_m}, sc}}};
}

/// Windows of `length` consecutive frames every `stride` frames (Wang et al. cut
/// dense tracks to L = 15 frames); `length == 0` returns the trajectory whole.
/// A trajectory shorter than `length` gives one window, itself; ids are kept.
inline std::vector<trajectory> split_windows(const trajectory& t, int length, int stride) {
  if (length < 0 || (length > 0 && stride <= 0)) throw invalid_argument("split_windows: need length >= 0 and stride > 0");
  if (length == 0 || static_cast<int>(t.size()) <= length) return {t};
  std::vector<trajectory> out;
  for (int s = 0; s + length <= static_cast<int>(t.size()); s += stride) {
    trajectory w;
    w.id = t.id;
    w.start_frame = t.start_frame + s;
    w.points.assign(t.points.begin() + s, t.points.begin() + s + length);
    if (!t.pixels.empty()) w.pixels.assign(t.pixels.begin() + s, t.pixels.begin() + s + length);
    out.push_back(std::move(w));
  }
  return out;
}

/// One descriptor row per trajectory (or per window when `window_length > 0`) of at
/// least `min_points` points; shorter ones are skipped.
template <KinematicFeature F>
Eigen::MatrixXd descriptor_matrix(const F& f, const std::vector<trajectory>& tracks, int window_length = 0,
                                  int window_stride = 1, int min_points = 4) {
  std::vector<trajectory> parts;
  for (const auto& t : tracks)
    for (auto& w : split_windows(t, window_length, window_stride))
      if (static_cast<int>(w.size()) >= std::max(min_points, static_cast<int>(F::min_points))) parts.push_back(std::move(w));
  Eigen::MatrixXd X(static_cast<Eigen::Index>(parts.size()), F::dimension);
  for (std::size_t i = 0; i < parts.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = Eigen::VectorXd(f(parts[i])).transpose();
  return X;
}

/// A temporal pyramid of descriptor matrices (Laptev et al. 2008's spatio-temporal
/// grids, in time only): level l = 1..levels cuts the tracks' common span of frames
/// [first, end) into 2^(l-1) equal cells; a window (of `window_length` frames every
/// `window_stride`, as `descriptor_matrix`) belongs to the cell holding its centre
/// frame start + (n - 1) / 2.  Returns 2^levels - 1 matrices, level by level, cells in
/// time order: [0] holds every window, [1] and [2] the first and second halves, ...
template <KinematicFeature F>
std::vector<Eigen::MatrixXd> pyramid_descriptor_matrices(const F& f, const std::vector<trajectory>& tracks, int window_length,
                                                         int window_stride, int levels, int min_points = 4) {
  if (levels < 1 || levels > 8) throw invalid_argument("pyramid_descriptor_matrices: levels must be 1-8");
  int first = 0, end = 0;
  bool any = false;
  for (const auto& t : tracks)
    if (!t.empty()) {
      first = any ? std::min(first, t.start_frame) : t.start_frame;
      end = any ? std::max(end, t.end_frame()) : t.end_frame();
      any = true;
    }
  const int cells = (1 << levels) - 1;
  std::vector<std::vector<Eigen::VectorXd>> rows(static_cast<std::size_t>(cells));
  for (const auto& t : tracks)
    for (const auto& w : split_windows(t, window_length, window_stride)) {
      if (static_cast<int>(w.size()) < std::max(min_points, static_cast<int>(F::min_points))) continue;
      const Eigen::VectorXd d = f(w);
      const double u = (w.start_frame + 0.5 * static_cast<double>(w.size() - 1) - first) / std::max(1, end - first);
      for (int l = 0; l < levels; ++l) {
        const int n = 1 << l;
        const int c = std::clamp(static_cast<int>(std::floor(u * n)), 0, n - 1);
        rows[static_cast<std::size_t>(n - 1 + c)].push_back(d);
      }
    }
  std::vector<Eigen::MatrixXd> out;
  for (const auto& r : rows) {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(r.size()), F::dimension);
    for (std::size_t i = 0; i < r.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = r[i].transpose();
    out.push_back(std::move(X));
  }
  return out;
}

}  // namespace kintraj::kinematics

#endif  // KINTRAJ_KINEMATICS_DESCRIPTOR_HPP
