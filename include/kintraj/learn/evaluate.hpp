#ifndef KINTRAJ_LEARN_EVALUATE_HPP
#define KINTRAJ_LEARN_EVALUATE_HPP

/// \file
/// `cross_validate`: fit a fresh `bow_classifier` on each fold's training videos
/// and predict its test videos.  The classifier is handed the training videos
/// only, so normaliser, codebook, kernel normalisers and SVM never see a test
/// video (tests/learn/evaluate.cpp proves it by perturbing test descriptors).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/learn/protocol.hpp"

namespace kintraj::learn {

/// The outcome of a cross-validation.
struct cv_outcome {
  std::vector<int> predicted;                 ///< per video; -1 if no fold tested it
  std::vector<std::vector<double>> scores;    ///< per video, per class
  std::vector<std::uint64_t> fingerprints;    ///< per fold: the fitted model's fingerprint
  std::vector<double> chosen_c;               ///< per fold
};

/// Runs the folds.  `progress(done, total)` (optional) is called after each fold.
/// Throws `invalid_argument` if a fold has no training or no test video.
inline cv_outcome cross_validate(const std::vector<video_features>& videos, const std::vector<int>& labels,
                                 const std::vector<std::string>& class_names, const std::vector<fold>& folds,
                                 const classifier_params& params,
                                 const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  cv_outcome out;
  out.predicted.assign(videos.size(), -1);
  out.scores.assign(videos.size(), {});
  for (std::size_t f = 0; f < folds.size(); ++f) {
    const auto& fo = folds[f];
    if (fo.train.empty() || fo.test.empty()) throw invalid_argument("fold '" + fo.name + "' has no training or no test video");
    std::vector<const video_features*> train;
    std::vector<int> y;
    for (std::size_t i : fo.train) train.push_back(&videos.at(i)), y.push_back(labels.at(i));
    bow_classifier model(params);
    model.fit(train, y, class_names);
    out.fingerprints.push_back(model.fingerprint());
    out.chosen_c.push_back(model.chosen_c());
    for (std::size_t i : fo.test) {
      const auto p = model.predict(videos.at(i));
      out.predicted[i] = p.label;
      out.scores[i].assign(p.scores.data(), p.scores.data() + p.scores.size());
    }
    if (progress) progress(f + 1, folds.size());
  }
  return out;
}

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_EVALUATE_HPP
