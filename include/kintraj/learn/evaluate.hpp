#ifndef KINTRAJ_LEARN_EVALUATE_HPP
#define KINTRAJ_LEARN_EVALUATE_HPP

/// \file
/// `cross_validate`: fit a fresh `bow_classifier` on each fold's training videos
/// and predict its test videos.  The classifier is handed the training videos
/// only, so normaliser, codebook, kernel normalisers and SVM never see a test
/// video (tests/learn/evaluate.cpp proves it by perturbing test descriptors).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/learn/protocol.hpp"

namespace kintraj::learn {

/// What one fold's model made of that fold's test videos.
struct fold_outcome {
  std::string name;            ///< the fold's name
  std::vector<int> predicted;  ///< aligned with the fold's `test`
  std::size_t correct = 0;     ///< test videos predicted right
  double accuracy = 0;         ///< correct / test.size()
};

/// The outcome of a cross-validation.
struct cv_outcome {
  std::vector<int> predicted;                 ///< per video; -1 if no fold tested it (the last fold's, if several did)
  std::vector<std::vector<double>> scores;    ///< per video, per class (same fold as `predicted`)
  std::vector<std::uint64_t> fingerprints;    ///< per fold: the fitted model's fingerprint
  std::vector<double> chosen_c;               ///< per fold
  std::vector<fold_outcome> per_fold;         ///< per fold, in the order of the folds
  std::vector<std::string> notes;             ///< the models' `notes()`, "fold <name>: <note>"
};

/// Every (fold, test video) pair of a cross-validation, flattened in fold order:
/// what a report should count when folds test a video more than once.
struct pooled_predictions {
  std::vector<int> truth, predicted;
  std::vector<std::string> subjects;
};

/// Pools `r.per_fold` over `folds` (the folds `r` was computed on).
inline pooled_predictions pool(const cv_outcome& r, const std::vector<fold>& folds, const std::vector<int>& labels,
                               const std::vector<std::string>& subjects) {
  if (r.per_fold.size() != folds.size()) throw invalid_argument("pool: the outcome and the folds differ in number");
  pooled_predictions p;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    if (r.per_fold[f].predicted.size() != folds[f].test.size()) throw invalid_argument("pool: fold '" + folds[f].name + "' differs from its outcome");
    for (std::size_t j = 0; j < folds[f].test.size(); ++j) {
      const std::size_t i = folds[f].test[j];
      p.truth.push_back(labels.at(i));
      p.predicted.push_back(r.per_fold[f].predicted[j]);
      p.subjects.push_back(subjects.at(i));
    }
  }
  return p;
}

/// Runs the folds.  `progress(done, total)` (optional) is called after each fold.
/// `predicted`/`scores` keep one result per video; `per_fold` keeps every fold's.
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
    for (const auto& n : model.notes()) out.notes.push_back("fold " + fo.name + ": " + n);
    fold_outcome fr;
    fr.name = fo.name;
    for (std::size_t i : fo.test) {
      const auto p = model.predict(videos.at(i));
      out.predicted[i] = p.label;
      out.scores[i].assign(p.scores.data(), p.scores.data() + p.scores.size());
      fr.predicted.push_back(p.label);
      fr.correct += p.label == labels.at(i);
    }
    fr.accuracy = static_cast<double>(fr.correct) / static_cast<double>(fo.test.size());
    out.per_fold.push_back(std::move(fr));
    if (progress) progress(f + 1, folds.size());
  }
  return out;
}

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_EVALUATE_HPP
