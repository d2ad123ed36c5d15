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
#include <mutex>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"
#include "kintraj/detail/openmp.hpp"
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

/// Runs the folds, each on the next free OpenMP thread when `parallel` holds and there are
/// several (a fold's codebook and SVM are its own; its k-means then runs on that one thread).
/// The outcome does not depend on `parallel` or on the threads' order (tests/learn/evaluate.cpp).
/// `progress(done, total)` (optional) is called after each fold, one call at a time, from the
/// thread that finished it.  `predicted`/`scores` keep one result per video; `per_fold` keeps
/// every fold's.  Throws `invalid_argument` if a fold has no training or no test video (before
/// any fit), else the first failing fold's exception once all folds are done.  `groups` (empty,
/// or one per video: the subjects) are handed to each fold's `bow_classifier::fit` for its
/// training videos: the groups of `classifier_params::mirror`'s select.
inline cv_outcome cross_validate(const std::vector<video_features>& videos, const std::vector<int>& labels,
                                 const std::vector<std::string>& class_names, const std::vector<fold>& folds,
                                 const classifier_params& params,
                                 const std::function<void(std::size_t, std::size_t)>& progress = {}, bool parallel = true,
                                 const std::vector<std::string>& groups = {}) {
  for (const auto& fo : folds)
    if (fo.train.empty() || fo.test.empty()) throw invalid_argument("fold '" + fo.name + "' has no training or no test video");
  if (!groups.empty() && groups.size() != videos.size())
    throw invalid_argument("cross_validate: " + std::to_string(groups.size()) + " groups for " + std::to_string(videos.size()) + " videos");
  struct fold_result {
    fold_outcome outcome;
    std::vector<std::vector<double>> scores;  // aligned with the fold's test
    std::uint64_t fingerprint = 0;
    double chosen_c = 0;
    std::vector<std::string> notes;
  };
  std::vector<fold_result> results(folds.size());
  std::mutex mu;
  std::size_t done = 0;
  kintraj::detail::parallel_jobs(static_cast<int>(folds.size()), parallel && folds.size() > 1, [&](int j) {
    const auto& fo = folds[static_cast<std::size_t>(j)];
    auto& r = results[static_cast<std::size_t>(j)];
    std::vector<const video_features*> train;
    std::vector<int> y;
    std::vector<std::string> g;
    for (std::size_t i : fo.train) {
      train.push_back(&videos.at(i)), y.push_back(labels.at(i));
      if (!groups.empty()) g.push_back(groups[i]);
    }
    bow_classifier model(params);
    model.fit(train, y, class_names, g);
    r.fingerprint = model.fingerprint();
    r.chosen_c = model.chosen_c();
    for (const auto& n : model.notes()) r.notes.push_back("fold " + fo.name + ": " + n);
    r.outcome.name = fo.name;
    for (std::size_t i : fo.test) {
      const auto p = model.predict(videos.at(i));
      r.scores.emplace_back(p.scores.data(), p.scores.data() + p.scores.size());
      r.outcome.predicted.push_back(p.label);
      r.outcome.correct += p.label == labels.at(i);
    }
    r.outcome.accuracy = static_cast<double>(r.outcome.correct) / static_cast<double>(fo.test.size());
    if (progress) {
      std::lock_guard lock(mu);
      progress(++done, folds.size());
    }
  });
  cv_outcome out;
  out.predicted.assign(videos.size(), -1);
  out.scores.assign(videos.size(), {});
  for (std::size_t f = 0; f < folds.size(); ++f) {
    auto& r = results[f];
    for (std::size_t j = 0; j < folds[f].test.size(); ++j) {
      const std::size_t i = folds[f].test[j];
      out.predicted[i] = r.outcome.predicted[j];
      out.scores[i] = std::move(r.scores[j]);
    }
    out.fingerprints.push_back(r.fingerprint);
    out.chosen_c.push_back(r.chosen_c);
    for (auto& n : r.notes) out.notes.push_back(std::move(n));
    out.per_fold.push_back(std::move(r.outcome));
  }
  return out;
}

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_EVALUATE_HPP
