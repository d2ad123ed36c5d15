#include "kintraj/learn/svm.hpp"

#include <random>

#include <catch2/catch.hpp>

using namespace kintraj::learn;

namespace {
/// Random L1-normalised histograms in two channels; class c favours bins 3c..3c+2 of each channel.
Eigen::MatrixXd histograms(int n_per_class, int classes, int bins, std::vector<int>& y, unsigned seed) {
  std::mt19937 rng(seed);
  std::gamma_distribution<double> g(1.0, 1.0);
  Eigen::MatrixXd H(n_per_class * classes, 2 * bins);
  y.clear();
  for (int c = 0; c < classes; ++c)
    for (int i = 0; i < n_per_class; ++i) {
      const int r = c * n_per_class + i;
      for (int ch = 0; ch < 2; ++ch) {
        for (int b = 0; b < bins; ++b) H(r, ch * bins + b) = g(rng) + ((b / 3 == c) ? 1.5 : 0.0);
        H.row(r).segment(ch * bins, bins) /= H.row(r).segment(ch * bins, bins).sum();
      }
      y.push_back(c);
    }
  return H;
}

/// Wang et al.'s multi-channel kernel computed directly: K = exp(-sum_c chi2_c / A_c).
struct multichannel_chi2 : cv::ml::SVM::Kernel {
  int bins;
  double a0, a1;
  multichannel_chi2(int b, double x, double z) : bins(b), a0(x), a1(z) {}
  int getType() const override { return cv::ml::SVM::CUSTOM; }
  void calc(int vcount, int n, const float* vecs, const float* another, float* results) override {
    for (int j = 0; j < vcount; ++j) {
      double d[2] = {0, 0};
      for (int k = 0; k < n; ++k) {
        const double a = vecs[j * n + k], b = another[k];
        if (a + b != 0) d[k / bins] += (a - b) * (a - b) / (a + b);
      }
      results[j] = static_cast<float>(std::exp(-d[0] / a0 - d[1] / a1));
    }
  }
};
}  // namespace

TEST_CASE("chi-square distance follows OpenCV's definition", "[learn]") {
  Eigen::RowVectorXd x(3), y(3);
  x << 0.5, 0.5, 0;
  y << 0.25, 0.25, 0.5;
  CHECK(chi2_distance(x, y) == Approx(2 * 0.0625 / 0.75 + 0.5));
  CHECK(chi2_distance(x, x) == 0);
}

TEST_CASE("the per-channel scaled CHI2 kernel equals the multi-channel kernel through setCustomKernel", "[learn]") {
  std::vector<int> y;
  const int bins = 9;
  const Eigen::MatrixXd H = histograms(15, 3, bins, y, 3);
  const double a0 = chi2_normaliser(H.leftCols(bins)), a1 = chi2_normaliser(H.rightCols(bins));
  Eigen::MatrixXd S(H.rows(), H.cols());
  S << H.leftCols(bins) / a0, H.rightCols(bins) / a1;
  cv::Mat raw(static_cast<int>(H.rows()), static_cast<int>(H.cols()), CV_32F), scaled = raw.clone();
  for (int i = 0; i < raw.rows; ++i)
    for (int j = 0; j < raw.cols; ++j) raw.at<float>(i, j) = float(H(i, j)), scaled.at<float>(i, j) = float(S(i, j));
  cv::Mat resp(raw.rows, 1, CV_32S);
  for (int i = 0; i < raw.rows; ++i) resp.at<int>(i) = y[static_cast<std::size_t>(i)] == 0 ? 1 : -1;
  auto custom = cv::ml::SVM::create();
  custom->setC(10);
  custom->setCustomKernel(cv::makePtr<multichannel_chi2>(bins, a0, a1));
  REQUIRE(custom->train(cv::ml::TrainData::create(raw, cv::ml::ROW_SAMPLE, resp)));
  auto builtin = cv::ml::SVM::create();
  builtin->setC(10);
  builtin->setKernel(cv::ml::SVM::CHI2);
  builtin->setGamma(1);
  REQUIRE(builtin->train(cv::ml::TrainData::create(scaled, cv::ml::ROW_SAMPLE, resp)));
  cv::Mat rc, rb;
  custom->predict(raw, rc, cv::ml::StatModel::RAW_OUTPUT);
  builtin->predict(scaled, rb, cv::ml::StatModel::RAW_OUTPUT);
  for (int i = 0; i < raw.rows; ++i) CHECK(rc.at<float>(i) == Approx(rb.at<float>(i)).margin(1e-3));
}

TEST_CASE("one-vs-rest SVMs separate distinct histogram classes with every kernel", "[learn]") {
  std::vector<int> y, yt;
  const Eigen::MatrixXd H = histograms(20, 3, 9, y, 5), T = histograms(10, 3, 9, yt, 6);
  for (kernel_type k : {kernel_type::chi2, kernel_type::rbf, kernel_type::linear}) {
    one_vs_rest_svm s;
    const double gamma = k == kernel_type::chi2 ? 1 / chi2_normaliser(H) : 1 / mean_squared_distance(H);
    s.train(H, y, 3, {k, 100, gamma, true});
    const auto p = s.predict(T);
    int hits = 0;
    for (std::size_t i = 0; i < p.size(); ++i) hits += p[i] == yt[i];
    CHECK(hits >= 27);  // of 30
    const Eigen::MatrixXd sc = s.scores(T);
    for (Eigen::Index i = 0; i < sc.rows(); ++i)
      if (p[static_cast<std::size_t>(i)] == yt[static_cast<std::size_t>(i)]) CHECK(sc(i, yt[static_cast<std::size_t>(i)]) > -1.0);
  }
}

TEST_CASE("one-vs-rest SVMs round trip through a FileStorage", "[learn]") {
  std::vector<int> y;
  const Eigen::MatrixXd H = histograms(12, 3, 9, y, 8);
  one_vs_rest_svm s;
  s.train(H, y, 4, {kernel_type::chi2, 10, 1 / chi2_normaliser(H), true});  // class 3 has no sample
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "m" << "{";
  s.write(fs);
  fs << "}";
  const std::string text = fs.releaseAndGetString();
  cv::FileStorage in(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  one_vs_rest_svm r;
  r.read(in["m"]);
  const Eigen::MatrixXd a = s.scores(H), b = r.scores(H);
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-5);
  CHECK(a.col(3).maxCoeff() < -1e20);
  CHECK(kernel_from_string("rbf") == kernel_type::rbf);
  CHECK_THROWS_AS(kernel_from_string("poly"), kintraj::invalid_argument);
}

TEST_CASE("the kernel matrix equals each kernel's formula", "[learn]") {
  std::vector<int> y;
  const Eigen::MatrixXd H = histograms(4, 2, 5, y, 7);
  const double g = 0.7;
  const Eigen::MatrixXf Kc = kernel_matrix(H, H, kernel_type::chi2, g), Kr = kernel_matrix(H, H, kernel_type::rbf, g),
                        Kl = kernel_matrix(H, H, kernel_type::linear, g);
  for (Eigen::Index i = 0; i < H.rows(); ++i)
    for (Eigen::Index j = 0; j < H.rows(); ++j) {
      CHECK(Kc(i, j) == Approx(std::exp(-g * chi2_distance(H.row(i), H.row(j)))).epsilon(1e-5));
      CHECK(Kr(i, j) == Approx(std::exp(-g * (H.row(i) - H.row(j)).squaredNorm())).epsilon(1e-5));
      CHECK(Kl(i, j) == Approx(H.row(i).dot(H.row(j))).epsilon(1e-5));
    }
  CHECK_THROWS_AS(kernel_matrix(H, H.leftCols(3), kernel_type::chi2, g), kintraj::invalid_argument);
}

TEST_CASE("machines trained on a precomputed kernel matrix score as machines trained on the histograms", "[learn]") {
  std::vector<int> y;
  const Eigen::MatrixXd H = histograms(12, 3, 9, y, 8);
  const double gamma = 1 / chi2_normaliser(H);
  std::vector<std::size_t> train, test;
  std::vector<int> yt;
  for (std::size_t i = 0; i < y.size(); ++i) (i % 3 == 0 ? test : train).push_back(i);
  for (std::size_t i : train) yt.push_back(y[i]);
  Eigen::MatrixXd Ht(static_cast<Eigen::Index>(train.size()), H.cols()), Hv(static_cast<Eigen::Index>(test.size()), H.cols());
  for (std::size_t i = 0; i < train.size(); ++i) Ht.row(static_cast<Eigen::Index>(i)) = H.row(static_cast<Eigen::Index>(train[i]));
  for (std::size_t i = 0; i < test.size(); ++i) Hv.row(static_cast<Eigen::Index>(i)) = H.row(static_cast<Eigen::Index>(test[i]));
  for (kernel_type k : {kernel_type::chi2, kernel_type::rbf}) {
    const Eigen::MatrixXf K = kernel_matrix(H, H, k, gamma);
    one_vs_rest_svm direct, gram;
    direct.train(Ht, yt, 3, {k, 10, gamma, true});
    gram.train_gram(K, train, yt, 3, {k, 10, gamma, true});
    const Eigen::MatrixXd a = direct.scores(Hv), b = gram.scores_gram(test);
    CHECK((a - b).cwiseAbs().maxCoeff() < 1e-3);
    CHECK(direct.predict(Hv) == gram.predict_gram(test));
    CHECK_THROWS_AS(gram.scores(Hv), kintraj::invalid_argument);
    CHECK_THROWS_AS(gram.scores_gram({static_cast<std::size_t>(H.rows())}), kintraj::invalid_argument);
  }
}
