// Codebook fitting and assignment: kintraj's Eigen k-means against cv::kmeans on the
// same standardised 8-D descriptors (k = 250, 20000 rows, one k-means++ run each).
// Counters: objective (mean squared distance to the nearest word; lower is better).
// And a whole leave-one-subject-out cross-validation (codebook, histograms, SVM with its C
// search per fold) with the folds one after another and on a thread each.
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <kintraj/bow/kmeans.hpp>
#include <kintraj/learn/evaluate.hpp>

#include "learn/synthetic_data.hpp"  // tests/: the learn tests' synthetic descriptors

namespace {
const Eigen::MatrixXd& data() {
  static const Eigen::MatrixXd X = [] {
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0, 1);
    Eigen::MatrixXd C(60, 8), X(20000, 8);
    for (Eigen::Index i = 0; i < C.size(); ++i) C.data()[i] = 3 * g(rng);
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      for (Eigen::Index j = 0; j < 8; ++j) X(i, j) = C(i % 60, j) + g(rng);
    return X;
  }();
  return X;
}
double objective(const Eigen::MatrixXd& X, const kintraj::bow::kmeans_codebook& cb) {
  return cb.squared_distances(X).rowwise().minCoeff().mean();
}

void bm_kintraj_kmeans_fit(benchmark::State& st) {
  const auto& X = data();
  kintraj::bow::kmeans_codebook cb;
  for (auto _ : st) {
    cb = kintraj::bow::kmeans_codebook(kintraj::bow::kmeans_params{250, 1, 100, 100000, 1e-4, 7});
    cb.fit(X);
    benchmark::DoNotOptimize(cb.centroids().data());
  }
  st.counters["objective"] = objective(X, cb);
  st.counters["iterations"] = static_cast<double>(cb.objective_history().size());
  st.counters["rows/s"] = benchmark::Counter(static_cast<double>(X.rows()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_kintraj_kmeans_fit)->Unit(benchmark::kMillisecond);

void bm_opencv_kmeans_fit(benchmark::State& st) {
  const auto& X = data();
  cv::Mat samples(static_cast<int>(X.rows()), 8, CV_32F), labels, centres;
  for (int i = 0; i < samples.rows; ++i)
    for (int j = 0; j < 8; ++j) samples.at<float>(i, j) = static_cast<float>(X(i, j));
  for (auto _ : st) {
    cv::setRNGSeed(7);
    cv::kmeans(samples, 250, labels, cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100, 1e-4), 1,
               cv::KMEANS_PP_CENTERS, centres);
    benchmark::DoNotOptimize(centres.data);
  }
  Eigen::MatrixXd C(250, 8);
  for (int i = 0; i < 250; ++i)
    for (int j = 0; j < 8; ++j) C(i, j) = centres.at<float>(i, j);
  st.counters["objective"] = objective(X, kintraj::bow::kmeans_codebook::from_centroids(C));
  st.counters["rows/s"] = benchmark::Counter(static_cast<double>(X.rows()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_opencv_kmeans_fit)->Unit(benchmark::kMillisecond);

void bm_kintraj_encode(benchmark::State& st) {
  const auto& X = data();
  kintraj::bow::kmeans_codebook cb(kintraj::bow::kmeans_params{250, 1, 5, 100000, 1e-4, 7});
  cb.fit(X);
  for (auto _ : st) benchmark::DoNotOptimize(cb.encode_all(X).data());
  st.counters["rows/s"] = benchmark::Counter(static_cast<double>(X.rows()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_kintraj_encode)->Unit(benchmark::kMillisecond);

// 5 people x 4 synthetic gestures x 5 repetitions (the learn tests' synthetic descriptors:
// the paper's 8 scalars per trajectory), the library's default classifier (k = 250, chi2
// kernel, five C candidates); LOSO: 5 folds.
void bm_kintraj_cross_validate(benchmark::State& st) {
  namespace learn = kintraj::learn;
  static const auto set = kintraj::testing_support::synthetic_descriptors(5, 5, 0);
  const auto folds = learn::make_folds(learn::protocol::parse("loso"), set.subjects, set.labels);
  learn::cv_outcome out;
  for (auto _ : st) {
    out = learn::cross_validate(set.videos, set.labels, set.classes, folds, learn::classifier_params{}, {}, st.range(0) != 0);
    benchmark::DoNotOptimize(out.predicted.data());
  }
  std::size_t hits = 0;
  for (std::size_t i = 0; i < set.labels.size(); ++i) hits += out.predicted[i] == set.labels[i];
  st.counters["accuracy"] = static_cast<double>(hits) / static_cast<double>(set.labels.size());
  st.counters["folds/s"] = benchmark::Counter(static_cast<double>(folds.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_kintraj_cross_validate)->ArgName("parallel")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
