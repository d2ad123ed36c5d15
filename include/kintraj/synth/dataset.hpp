#ifndef KINTRAJ_SYNTH_DATASET_HPP
#define KINTRAJ_SYNTH_DATASET_HPP

/// \file
/// A whole synthetic gesture dataset in the seed paper's design: every person
/// performs every gesture a number of times (5 x 5 x 5 = 125 videos by default).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/synth/gesture.hpp"
#include "kintraj/synth/noise.hpp"
#include "kintraj/synth/variation.hpp"
#include "kintraj/synth/video.hpp"

namespace kintraj::synth {

/// What to render.  The defaults are the paper's design at half Kinect resolution.
struct dataset_options {
  int subjects = 5;
  int repetitions = 5;
  std::vector<gesture> gestures{all_gestures.begin(), all_gestures.end()};
  int width = 320;  ///< 4:3 sizes only (the camera is kinect_v1_camera scaled)
  int height = 240;
  double fps = 30.0;
  std::uint64_t seed = 1;
  double difficulty = 1.0;  ///< see kintraj/synth/variation.hpp; both scales below default to it
  /// The sensor-noise scale alone (`sensor_at`); `difficulty` when unset.
  std::optional<double> noise_scale;
  /// The person-to-person and repetition variation scale alone (`sample_subject`,
  /// `sample_repetition`); `difficulty` when unset.
  std::optional<double> variation_scale;
  variation_ranges ranges;
  kinect_v1_noise sensor;  ///< at noise scale 1; scaled by sensor_at

  /// The sensor-noise scale in effect.
  double noise() const { return noise_scale.value_or(difficulty); }
  /// The variation scale in effect.
  double variation() const { return variation_scale.value_or(difficulty); }

  /// Throws `invalid_argument` on counts outside [1, 99] or [1, 999], no or repeated
  /// gestures, a bad size or fps, or a difficulty, noise or variation scale outside [0, 4].
  void validate() const {
    if (subjects < 1 || subjects > 99) throw invalid_argument("dataset: subjects must lie in [1, 99]");
    if (repetitions < 1 || repetitions > 999) throw invalid_argument("dataset: repetitions must lie in [1, 999]");
    if (gestures.empty()) throw invalid_argument("dataset: no gestures");
    for (std::size_t i = 0; i < gestures.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (gestures[i] == gestures[j])
          throw invalid_argument("dataset: gesture '" + std::string(to_string(gestures[i])) + "' listed twice");
    detail::check_difficulty(difficulty);
    if (!(noise() >= 0 && noise() <= 4)) throw invalid_argument("dataset: the noise scale must lie in [0, 4], got " + std::to_string(noise()));
    if (!(variation() >= 0 && variation() <= 4))
      throw invalid_argument("dataset: the variation scale must lie in [0, 4], got " + std::to_string(variation()));
    sequence_spec probe;
    probe.width = width;
    probe.height = height;
    probe.fps = fps;
    probe.validate();
  }
};

/// Gives `q` the dataset's image size, frame rate and sensor (`sensor_at(o.sensor, o.noise())`);
/// noise scale 0 renders noise-free.
inline void apply_rendering(const dataset_options& o, const kinect_v1_noise& sensor, sequence_spec& q) {
  q.width = o.width;
  q.height = o.height;
  q.fps = o.fps;
  q.sensor = sensor;
  q.noisy = o.noise() > 0;
}

/// The videos of the dataset, ordered by subject, then gesture (in the order
/// given), then repetition.  Deterministic for the options.
inline std::vector<sequence_spec> make_dataset(const dataset_options& o) {
  o.validate();
  std::vector<sequence_spec> out;
  const kinect_v1_noise sensor = sensor_at(o.sensor, o.noise());
  for (int s = 0; s < o.subjects; ++s) {
    const subject_params person = sample_subject(o.ranges, o.variation(), o.seed, s);
    for (const gesture g : o.gestures)
      for (int r = 0; r < o.repetitions; ++r) {
        sequence_spec q = sample_repetition(o.ranges, o.variation(), person, g, r, o.seed);
        apply_rendering(o, sensor, q);
        out.push_back(std::move(q));
      }
  }
  return out;
}

}  // namespace kintraj::synth

#endif  // KINTRAJ_SYNTH_DATASET_HPP
