#ifndef KINTRAJ_TESTS_RELIABILITY_PIPELINE_DATA_HPP
#define KINTRAJ_TESTS_RELIABILITY_PIPELINE_DATA_HPP

// Small real workloads for the determinism and thread-safety tests of the tracker,
// the k-means codebook and the classifier: a rendered gesture clip and random
// descriptors with structure.

#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "kintraj/pipeline/track_video.hpp"
#include "kintraj/synth/dataset.hpp"

namespace kintraj::reliability {

/// `count` frames from the middle of the first rendered video (one subject, one
/// gesture, width x 3/4 width): the arm moves in all of them, so the tracker keeps tracks.
struct gesture_clip {
  std::vector<rgbd_frame> frames;
  explicit gesture_clip(synth::gesture g, int count = 16, int width = 160) {
    synth::dataset_options o;
    o.subjects = 1;
    o.repetitions = 1;
    o.gestures = {g};
    o.width = width;
    o.height = width * 3 / 4;
    const synth::video v(synth::make_dataset(o).front());
    const int first = v.size() / 2 - count / 2;
    for (int i = 0; i < count; ++i) frames.push_back(v.frame(first + i));
  }
};

/// A FrameSource over a clip, for track_video.
struct clip_source {
  const std::vector<rgbd_frame>* frames;
  std::size_t next_index = 0;
  std::optional<rgbd_frame> next() {
    if (next_index >= frames->size()) return std::nullopt;
    return (*frames)[next_index++];
  }
};

inline pipeline::video_tracking_params clip_tracking() {
  pipeline::video_tracking_params p;
  p.flow_preset = flow::preset::realtime;
  p.sampling.stride_px = 4;
  p.pruning.length = 8;
  p.noise_aware.reset();  // the absolute 1 cm static test these clips were measured with
  p.pruning.min_spread_m = 0.01;
  return p;
}

inline std::vector<trajectory> track_clip(const gesture_clip& c) {
  clip_source src{&c.frames};
  return pipeline::track_video(src, clip_tracking());
}

/// Same tracks in the same order, every coordinate identical bit for bit.
inline bool bit_identical(const std::vector<trajectory>& a, const std::vector<trajectory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].start_frame != b[i].start_frame || a[i].size() != b[i].size()) return false;
    if (a[i].pixels.size() != b[i].pixels.size()) return false;
    for (std::size_t k = 0; k < a[i].size(); ++k)
      if (std::memcmp(a[i].points[k].data(), b[i].points[k].data(), sizeof(double) * 3) != 0) return false;
    for (std::size_t k = 0; k < a[i].pixels.size(); ++k)
      if (std::memcmp(a[i].pixels[k].data(), b[i].pixels[k].data(), sizeof(float) * 2) != 0) return false;
  }
  return true;
}

/// The largest distance between corresponding points, metres; +inf if the sets of
/// tracks differ in count, start or length.
inline double max_difference(const std::vector<trajectory>& a, const std::vector<trajectory>& b) {
  if (a.size() != b.size()) return INFINITY;
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].start_frame != b[i].start_frame || a[i].size() != b[i].size()) return INFINITY;
    for (std::size_t k = 0; k < a[i].size(); ++k) m = std::max(m, (a[i].points[k] - b[i].points[k]).norm());
  }
  return m;
}

/// `n` rows of dimension `d` drawn around `clusters` seeded centres (unit spread).
inline Eigen::MatrixXd clustered_rows(Eigen::Index n, Eigen::Index d, int clusters, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd centres(clusters, d);
  for (Eigen::Index i = 0; i < centres.size(); ++i) centres.data()[i] = 6.0 * g(rng);
  Eigen::MatrixXd X(n, d);
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::Index c = r % clusters;
    for (Eigen::Index j = 0; j < d; ++j) X(r, j) = centres(c, j) + g(rng);
  }
  return X;
}

}  // namespace kintraj::reliability

#endif  // KINTRAJ_TESTS_RELIABILITY_PIPELINE_DATA_HPP
