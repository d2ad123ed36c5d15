#ifndef KINTRAJ_PIPELINE_EVALUATION_HPP
#define KINTRAJ_PIPELINE_EVALUATION_HPP

/// \file
/// A cross-validation and its report, as `kintraj_gesture eval` and `demo` assemble them:
/// the report's settings (`report_params`), the report per video or over every (fold, test
/// video) pair (`fold_report`, `reports_by_fold`), the per-fold table (`fold_table`, its
/// per_fold.csv text `fold_table_csv`, `summarise`) and the whole run (`evaluate`).

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kintraj/learn/bow_classifier.hpp"
#include "kintraj/learn/evaluate.hpp"
#include "kintraj/learn/protocol.hpp"
#include "kintraj/learn/report.hpp"
#include "kintraj/pipeline/feature_spec.hpp"

namespace kintraj::pipeline {

/// The settings a report records (`classification_report::params`, JSON literals), in the
/// order `kintraj_gesture` has always written them: the feature preset's name, the
/// classifier's k, kernel (the one it trains: `learn::effective_kernel`) and encoding (with
/// fisher, its components; with mirror copies, their mode), the descriptor settings of `s`, the
/// seed (k-means and folds, `c.codebook.seed`).
inline std::vector<std::pair<std::string, std::string>> report_params(const std::string& preset, const learn::classifier_params& c,
                                                                      const feature_spec& s) {
  auto q = [](const std::string& x) { return "\"" + x + "\""; };
  std::vector<std::pair<std::string, std::string>> r{{"preset", q(preset)},
                                                     {"codebook", std::to_string(c.codebook.k)},
                                                     {"kernel", q(learn::to_string(learn::effective_kernel(c)))},
                                                     {"encoding", q(bow::to_string(c.encoding))}};
  if (c.encoding == bow::assignment::fisher) r.emplace_back("components", std::to_string(c.mixture.k));
  if (c.mirror != learn::mirror_copies::off) r.emplace_back("mirror", q(learn::to_string(c.mirror)));
  const std::vector<std::pair<std::string, std::string>> rest{
          {"window", std::to_string(s.window)},
          {"stride", std::to_string(s.stride)},
          {"channels", q(s.channels)},
          {"features", q(s.features)},
          {"depth_sigma_frames", std::to_string(s.depth_sigma_frames)},
          {"pyramid", std::to_string(s.pyramid)},
          {"step_m", std::to_string(s.kin.step_m)},
          {"sigma_frames", std::to_string(s.kin.smoothing_sigma_frames)},
          {"fps", std::to_string(s.kin.fps)},
          {"seed", std::to_string(c.codebook.seed)}};
  r.insert(r.end(), rest.begin(), rest.end());
  return r;
}

/// True when the folds are reported one by one: train:K, or any protocol whose folds test a
/// video more than once.
inline bool reports_by_fold(const learn::protocol& p, const std::vector<learn::fold>& folds) {
  return p.type == learn::protocol::kind::train || learn::tests_overlap(folds);
}

/// The report of a cross-validation `r` on `folds`: per video when `per_fold` is false (each
/// video tested once), else over every (fold, test video) pair (`learn::pool`).
inline learn::classification_report fold_report(const learn::cv_outcome& r, const std::vector<learn::fold>& folds, bool per_fold,
                                                const std::vector<int>& labels, const std::vector<std::string>& subjects,
                                                const std::vector<std::string>& classes, const std::string& protocol,
                                                std::vector<std::pair<std::string, std::string>> params) {
  if (!per_fold) return learn::make_report(labels, r.predicted, subjects, classes, protocol, std::move(params));
  const auto pooled = learn::pool(r, folds, labels, subjects);
  return learn::make_report(pooled.truth, pooled.predicted, pooled.subjects, classes, protocol, std::move(params));
}

/// Mean, min and max of the folds' accuracies (fractions).
struct fold_summary {
  double mean = 0, min = 1, max = 0;
};

/// The `fold_summary` of `r.per_fold`.
inline fold_summary summarise(const learn::cv_outcome& r) {
  fold_summary s;
  for (const auto& f : r.per_fold) {
    s.mean += f.accuracy / static_cast<double>(r.per_fold.size());
    s.min = std::min(s.min, f.accuracy);
    s.max = std::max(s.max, f.accuracy);
  }
  return s;
}

/// One line of the per-fold table.
struct fold_row {
  std::string trained_on;  ///< the fold's name (its training subjects for train:K)
  std::string tested_on;   ///< the subjects it tests on, sorted, joined by '+': "s04+s05"
  std::size_t videos = 0, correct = 0;
  double accuracy = 0;
};

/// The per-fold table of `r` on `folds` (subjects per video, as `folds` index them).
inline std::vector<fold_row> fold_table(const learn::cv_outcome& r, const std::vector<learn::fold>& folds,
                                        const std::vector<std::string>& subjects) {
  std::vector<fold_row> out;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    std::set<std::string> t;
    for (std::size_t i : folds[f].test) t.insert(subjects[i]);
    fold_row row{r.per_fold[f].name, "", folds[f].test.size(), r.per_fold[f].correct, r.per_fold[f].accuracy};
    for (const auto& x : t) row.tested_on += (row.tested_on.empty() ? "" : "+") + x;
    out.push_back(std::move(row));
  }
  return out;
}

/// per_fold.csv: `fold,tested_on,videos,correct,accuracy` (accuracy a fraction, %.6g).
inline std::string fold_table_csv(const std::vector<fold_row>& rows) {
  std::string csv = "fold,tested_on,videos,correct,accuracy\n";
  for (const auto& r : rows) {
    char acc[32];
    std::snprintf(acc, sizeof acc, "%.6g", r.accuracy);
    csv += r.trained_on + ',' + r.tested_on + ',' + std::to_string(r.videos) + ',' + std::to_string(r.correct) + ',' + acc + '\n';
  }
  return csv;
}

/// A whole cross-validation: its folds, outcome and report.
struct evaluation {
  std::vector<learn::fold> folds;
  learn::cv_outcome outcome;
  bool by_fold = false;  ///< `reports_by_fold`: `report` counts (fold, video) pairs
  learn::classification_report report;
};

/// Cross-validates `videos` on `folds` (`learn::make_folds` of `protocol`, made before any
/// descriptor so that a protocol the data cannot serve fails early) with a classifier of `c`
/// per fold (the subjects are the groups of mirror select), and reports it (`fold_report` with
/// `params`, the report's protocol `protocol.spec`).  `progress(folds done, folds)` as `learn::cross_validate`.
inline evaluation evaluate(const std::vector<learn::video_features>& videos, const std::vector<int>& labels,
                           const std::vector<std::string>& subjects, const std::vector<std::string>& classes,
                           const learn::protocol& protocol, std::vector<learn::fold> folds, const learn::classifier_params& c,
                           std::vector<std::pair<std::string, std::string>> params,
                           const std::function<void(std::size_t, std::size_t)>& progress = {}) {
  evaluation e;
  e.folds = std::move(folds);
  e.outcome = learn::cross_validate(videos, labels, classes, e.folds, c, progress, true, subjects);
  e.by_fold = reports_by_fold(protocol, e.folds);
  e.report = fold_report(e.outcome, e.folds, e.by_fold, labels, subjects, classes, protocol.spec, std::move(params));
  return e;
}

}  // namespace kintraj::pipeline

#endif  // KINTRAJ_PIPELINE_EVALUATION_HPP
