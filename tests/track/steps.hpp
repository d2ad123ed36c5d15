#ifndef KINTRAJ_TESTS_TRACK_STEPS_HPP
#define KINTRAJ_TESTS_TRACK_STEPS_HPP

// Track steps for the pruning-policy tests.

#include "kintraj/track/track_step.hpp"

namespace kintraj::testing_support {

/// A step that every pruning rule accepts: 1 cm sideways and 1 cm back at 2 m, the
/// predicted point inside the image and the depth observed there 2 mm from the prediction.
inline track::track_step good_step() {
  track::track_step s;
  s.previous = {0, 0, 2};
  s.predicted = {0.01, 0, 2.01};
  s.next.point = s.predicted;
  s.inside = true;
  s.observed_depth_m = 2.012;
  return s;
}

}  // namespace kintraj::testing_support

#endif  // KINTRAJ_TESTS_TRACK_STEPS_HPP
