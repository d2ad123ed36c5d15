#ifndef KINTRAJ_TESTS_LEARN_SYNTHETIC_DATA_HPP
#define KINTRAJ_TESTS_LEARN_SYNTHETIC_DATA_HPP

// Descriptors of the synthetic gesture dataset, for the learn tests.

#include <string>
#include <vector>

#include "kintraj/kinematics/descriptor.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/testing/synthetic_gestures.hpp"

namespace kintraj::testing_support {

struct synthetic_set {
  std::vector<learn::video_features> videos;
  std::vector<int> labels;
  std::vector<std::string> subjects;
  std::vector<std::string> classes = testing::synthetic_gesture_names();
};

/// `per_class` videos per gesture for each of `subjects` people, one channel.
inline synthetic_set synthetic_descriptors(int subjects, int per_class, unsigned seed = 1) {
  synthetic_set s;
  const auto f = kinematics::make_paper_descriptor();
  for (int p = 0; p < subjects; ++p)
    for (int g = 0; g < 4; ++g)
      for (int r = 0; r < per_class; ++r) {
        const auto tracks = testing::synthetic_gesture_video(g, seed * 100000u + static_cast<unsigned>(p * 1000 + g * 100 + r));
        s.videos.push_back({{kinematics::descriptor_matrix(f, tracks)}});
        s.labels.push_back(g);
        s.subjects.push_back("p" + std::to_string(p));
      }
  return s;
}

/// A small classifier configuration that trains in milliseconds.
inline learn::classifier_params small_params(int k = 16) {
  learn::classifier_params p;
  p.codebook.k = k;
  p.codebook.restarts = 1;
  p.c_grid = {1, 100};
  return p;
}

}  // namespace kintraj::testing_support

#endif
