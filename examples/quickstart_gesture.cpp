// quickstart_gesture: trajectories -> descriptors -> codebook -> histograms -> SVM -> prediction.
#include <cstdio>

#include <kintraj/kintraj.hpp>
#include <kintraj/testing/synthetic_gestures.hpp>

int main() {
  using namespace kintraj;
  const auto names = testing::synthetic_gesture_names();  // circle, swipe, helix, wave
  const auto describe = kinematics::make_paper_descriptor();  // speed, velocity angle, curvature, torsion: mean, std

  // 1. training videos: a set of trajectories each, described by one 8-vector per trajectory
  std::vector<learn::video_features> videos;
  std::vector<int> labels;
  for (int g = 0; g < 4; ++g)
    for (unsigned seed = 0; seed < 10; ++seed) {
      videos.push_back({{kinematics::descriptor_matrix(describe, testing::synthetic_gesture_video(g, 100 * g + seed))}});
      labels.push_back(g);
    }
  // 2. codebook (k-means on standardised descriptors), histograms and chi-square SVM, fitted together
  learn::classifier_params params;
  params.codebook.k = 32;
  learn::bow_classifier model(params);
  std::vector<const learn::video_features*> train;
  for (const auto& v : videos) train.push_back(&v);
  model.fit(train, labels, names);

  // 3. a new video
  const learn::video_features query{{kinematics::descriptor_matrix(describe, testing::synthetic_gesture_video(2, 9999))}};
  const learn::prediction p = model.predict(query);
  std::printf("predicted %s (C = %g)\n", names[static_cast<std::size_t>(p.label)].c_str(), model.chosen_c());
  return p.label == 2 ? 0 : 1;
}
