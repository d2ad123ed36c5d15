#ifndef KINTRAJ_LEARN_SVM_HPP
#define KINTRAJ_LEARN_SVM_HPP

/// \file
/// `one_vs_rest_svm`: one binary cv::ml::SVM per class (one-against-rest, as Wang
/// et al. 2013), with chi-square (default), RBF or linear kernels; per-class
/// scores are the signed decision values (positive = this class).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/detail/openmp.hpp"

namespace kintraj::learn {

/// The SVM kernels.  chi2: K = exp(-gamma sum_i (x_i - y_i)^2 / (x_i + y_i))
/// (OpenCV's SVM::CHI2, without Wang's factor 1/2: it cancels against the mean,
/// see `chi2_normaliser`); rbf: K = exp(-gamma |x - y|^2); linear: K = x.y.
enum class kernel_type { chi2, rbf, linear };

inline const char* to_string(kernel_type k) noexcept {
  return k == kernel_type::chi2 ? "chi2" : k == kernel_type::rbf ? "rbf" : "linear";
}
inline kernel_type kernel_from_string(const std::string& s) {
  if (s == "chi2") return kernel_type::chi2;
  if (s == "rbf") return kernel_type::rbf;
  if (s == "linear") return kernel_type::linear;
  throw invalid_argument("unknown kernel '" + s + "' (expected chi2, rbf or linear)");
}

/// OpenCV's chi-square distance sum_i (x_i - y_i)^2 / (x_i + y_i) (terms with
/// x_i + y_i = 0 are 0), i.e. twice Wang et al.'s D.
inline double chi2_distance(const Eigen::Ref<const Eigen::RowVectorXd>& x, const Eigen::Ref<const Eigen::RowVectorXd>& y) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double d = x(i) - y(i), t = x(i) + y(i);
    if (t != 0) s += d * d / t;
  }
  return s;
}

/// A_c = mean chi-square distance between the rows of H (all pairs, or a seeded
/// sample of 200000 pairs for large H).  Wang et al. 2013: K = exp(-sum_c D_c / A_c);
/// dividing channel c's histograms by A_c and using gamma = 1 gives exactly that
/// kernel with OpenCV's CHI2, because the chi-square distance is 1-homogeneous.
inline double chi2_normaliser(const Eigen::MatrixXd& H, std::uint64_t seed = 1) {
  const Eigen::Index n = H.rows();
  if (n < 2) return 1;
  double sum = 0;
  long count = 0;
  if (n * (n - 1) / 2 <= 200000) {
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j, ++count) sum += chi2_distance(H.row(i), H.row(j));
  } else {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<Eigen::Index> u(0, n - 1);
    for (; count < 200000; ++count) {
      const Eigen::Index i = u(rng), j = u(rng);
      sum += chi2_distance(H.row(i), H.row(j));
    }
  }
  const double a = sum / static_cast<double>(count);
  return a > 0 ? a : 1;
}

/// Mean squared Euclidean distance between rows (the RBF analogue of A).
inline double mean_squared_distance(const Eigen::MatrixXd& H) {
  const Eigen::Index n = H.rows();
  if (n < 2) return 1;
  const Eigen::RowVectorXd mu = H.colwise().mean();
  const double a = 2.0 * (H.rowwise() - mu).rowwise().squaredNorm().sum() / static_cast<double>(n - 1);  // E|x - y|^2 = 2 tr Cov
  return a > 0 ? a : 1;
}

/// The kernel matrix K(A_i, B_j) of OpenCV's kernels (`kernel_type`), in float as
/// cv::ml::SVM computes it: chi2 exp(-gamma chi2_distance), rbf exp(-gamma |a - b|^2),
/// linear a.b.  OpenMP-parallel over the rows of A.
inline Eigen::MatrixXf kernel_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, kernel_type k, double gamma) {
  if (A.cols() != B.cols()) throw invalid_argument("kernel_matrix: feature dimensions differ");
  const Eigen::MatrixXf a = A.cast<float>(), b = B.cast<float>();
  Eigen::MatrixXf K(A.rows(), B.rows());
  KINTRAJ_OMP(parallel for schedule(dynamic, 8))
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j) {
      double v = 0;
      if (k == kernel_type::linear) {
        v = a.row(i).cast<double>().dot(b.row(j).cast<double>());
      } else {
        for (Eigen::Index c = 0; c < a.cols(); ++c) {
          const double d = double(a(i, c)) - double(b(j, c)), t = double(a(i, c)) + double(b(j, c));
          if (k == kernel_type::rbf) v += d * d;
          else if (t != 0) v += d * d / t;
        }
        v = std::exp(-gamma * v);
      }
      K(i, j) = static_cast<float>(v);
    }
  return K;
}

/// A cv::ml::SVM kernel that reads a precomputed kernel matrix: each sample is one
/// number, its row (= column) index into K.  K must outlive the SVMs that use it.
class gram_kernel : public cv::ml::SVM::Kernel {
 public:
  explicit gram_kernel(const Eigen::MatrixXf& K) : K_(&K) {}
  int getType() const override { return cv::ml::SVM::CUSTOM; }
  void calc(int vcount, int n, const float* vecs, const float* another, float* results) override {
    const auto b = static_cast<Eigen::Index>(another[0]);
    for (int j = 0; j < vcount; ++j) results[j] = (*K_)(static_cast<Eigen::Index>(vecs[static_cast<std::ptrdiff_t>(j) * n]), b);
  }

 private:
  const Eigen::MatrixXf* K_;
};

/// Parameters of one training run.
struct svm_train_params {
  kernel_type kernel = kernel_type::chi2;
  double C = 10;            ///< soft-margin cost
  double gamma = 1;         ///< kernel width (chi2, rbf)
  bool balanced = true;     ///< weight each binary problem's classes by inverse frequency
};

/// K binary SVMs, class k against the rest.  Rows of the sample matrices are
/// feature vectors (histograms).
class one_vs_rest_svm {
 public:
  /// Trains on rows of H with labels y in [0, n_classes).  A class with no
  /// training sample gets no SVM (score -infinity).
  void train(const Eigen::MatrixXd& H, const std::vector<int>& y, int n_classes, const svm_train_params& p) {
    if (H.rows() != static_cast<Eigen::Index>(y.size()) || H.rows() == 0) throw invalid_argument("one_vs_rest_svm: no samples or label count mismatch");
    kernel_.release();
    gram_size_ = 0;
    train_on(to_cv(H), y, n_classes, p, nullptr);
  }
  /// Trains on the samples with indices `rows` into a precomputed kernel matrix K
  /// (`kernel_matrix` of all samples with themselves); the same machines as `train` on
  /// those rows, without recomputing the kernel per class and per C.  Such a machine
  /// predicts with `scores_gram` only (and is not written to model files).
  void train_gram(const Eigen::MatrixXf& K, const std::vector<std::size_t>& rows, const std::vector<int>& y, int n_classes,
                  const svm_train_params& p) {
    if (rows.size() != y.size() || rows.empty()) throw invalid_argument("one_vs_rest_svm: no samples or label count mismatch");
    kernel_ = cv::makePtr<gram_kernel>(K);
    gram_size_ = K.rows();
    train_on(index_samples(rows, K.rows()), y, n_classes, p, kernel_);
  }
  /// Decision values of the samples with indices `rows` into the kernel matrix given to `train_gram`.
  Eigen::MatrixXd scores_gram(const std::vector<std::size_t>& rows) const {
    if (!kernel_) throw invalid_argument("one_vs_rest_svm: scores_gram needs a machine trained by train_gram");
    return scores_of(index_samples(rows, gram_size_), static_cast<Eigen::Index>(rows.size()));
  }

 private:
  static cv::Mat index_samples(const std::vector<std::size_t>& rows, Eigen::Index n) {
    cv::Mat m(static_cast<int>(rows.size()), 1, CV_32F);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (static_cast<Eigen::Index>(rows[i]) >= n) throw invalid_argument("one_vs_rest_svm: sample index beyond the kernel matrix");
      m.at<float>(static_cast<int>(i)) = static_cast<float>(rows[i]);
    }
    return m;
  }
  void train_on(const cv::Mat& samples, const std::vector<int>& y, int n_classes, const svm_train_params& p,
                const cv::Ptr<cv::ml::SVM::Kernel>& custom) {
    params_ = p;
    svms_.assign(static_cast<std::size_t>(n_classes), {});
    signs_.assign(static_cast<std::size_t>(n_classes), 1.0);
    for (int k = 0; k < n_classes; ++k) {
      cv::Mat resp(static_cast<int>(y.size()), 1, CV_32S);
      int pos = 0;
      for (std::size_t i = 0; i < y.size(); ++i) {
        resp.at<int>(static_cast<int>(i)) = y[i] == k ? 1 : -1;
        pos += y[i] == k;
      }
      const int neg = static_cast<int>(y.size()) - pos;
      if (pos == 0) continue;
      auto svm = cv::ml::SVM::create();
      svm->setType(cv::ml::SVM::C_SVC);
      if (custom) svm->setCustomKernel(custom);
      else svm->setKernel(p.kernel == kernel_type::chi2 ? cv::ml::SVM::CHI2 : p.kernel == kernel_type::rbf ? cv::ml::SVM::RBF : cv::ml::SVM::LINEAR);
      svm->setC(p.C);
      svm->setGamma(p.gamma);
      svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-6));
      if (p.balanced && neg > 0) {  // weights in the order of the sorted labels (-1, +1)
        const double n = static_cast<double>(y.size());
        svm->setClassWeights((cv::Mat_<double>(2, 1) << n / (2.0 * neg), n / (2.0 * pos)));
      }
      if (neg == 0) {  // every sample in one class: constant score
        svms_[static_cast<std::size_t>(k)] = nullptr;
        signs_[static_cast<std::size_t>(k)] = std::numeric_limits<double>::infinity();
        continue;
      }
      svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, resp));
      // OpenCV's raw output sign convention depends on the label order; fix it so
      // that positive means "class k" from the training data itself.
      cv::Mat raw;
      svm->predict(samples, raw, cv::ml::StatModel::RAW_OUTPUT);
      double sp = 0, sn = 0;
      for (std::size_t i = 0; i < y.size(); ++i) (y[i] == k ? sp : sn) += raw.at<float>(static_cast<int>(i));
      signs_[static_cast<std::size_t>(k)] = sp / pos >= sn / neg ? 1.0 : -1.0;
      svms_[static_cast<std::size_t>(k)] = svm;
    }
  }

 public:
  int classes() const noexcept { return static_cast<int>(svms_.size()); }
  const svm_train_params& params() const noexcept { return params_; }

  /// Decision values (rows of H x classes); positive = the class.
  Eigen::MatrixXd scores(const Eigen::MatrixXd& H) const {
    if (kernel_) throw invalid_argument("one_vs_rest_svm: a machine trained by train_gram predicts with scores_gram");
    return scores_of(to_cv(H), H.rows());
  }
  /// argmax of the scores per row.
  std::vector<int> predict(const Eigen::MatrixXd& H) const { return argmax(scores(H)); }
  /// argmax of `scores_gram` per row.
  std::vector<int> predict_gram(const std::vector<std::size_t>& rows) const { return argmax(scores_gram(rows)); }

 private:
  static std::vector<int> argmax(const Eigen::MatrixXd& S) {
    std::vector<int> out(static_cast<std::size_t>(S.rows()));
    for (Eigen::Index i = 0; i < S.rows(); ++i) S.row(i).maxCoeff(&out[static_cast<std::size_t>(i)]);
    return out;
  }
  Eigen::MatrixXd scores_of(const cv::Mat& samples, Eigen::Index rows) const {
    Eigen::MatrixXd S(rows, classes());
    for (int k = 0; k < classes(); ++k) {
      const auto& svm = svms_[static_cast<std::size_t>(k)];
      const double sign = signs_[static_cast<std::size_t>(k)];
      if (!svm) {
        S.col(k).setConstant(std::isinf(sign) ? 1e30 : -1e30);
        continue;
      }
      cv::Mat raw;
      svm->predict(samples, raw, cv::ml::StatModel::RAW_OUTPUT);
      for (Eigen::Index i = 0; i < rows; ++i) S(i, k) = sign * raw.at<float>(static_cast<int>(i));
    }
    return S;
  }

 public:

  /// Writes into the currently open map of `fs`.
  void write(cv::FileStorage& fs) const {
    if (kernel_) throw invalid_argument("one_vs_rest_svm: a machine trained by train_gram cannot be written");
    fs << "kernel" << to_string(params_.kernel) << "C" << params_.C << "gamma" << params_.gamma << "balanced" << int(params_.balanced);
    fs << "machines" << "[";
    for (int k = 0; k < classes(); ++k) {
      fs << "{" << "sign" << signs_[static_cast<std::size_t>(k)] << "trained" << int(bool(svms_[static_cast<std::size_t>(k)]));
      if (svms_[static_cast<std::size_t>(k)]) {
        fs << "svm" << "{";
        svms_[static_cast<std::size_t>(k)]->write(fs);
        fs << "}";
      }
      fs << "}";
    }
    fs << "]";
  }
  void read(const cv::FileNode& n) {
    params_.kernel = kernel_from_string(static_cast<std::string>(n["kernel"]));
    params_.C = static_cast<double>(n["C"]);
    params_.gamma = static_cast<double>(n["gamma"]);
    params_.balanced = static_cast<int>(n["balanced"]) != 0;
    svms_.clear();
    signs_.clear();
    kernel_.release();
    gram_size_ = 0;
    for (const auto& m : n["machines"]) {
      signs_.push_back(static_cast<double>(m["sign"]));
      if (static_cast<int>(m["trained"])) {
        auto svm = cv::ml::SVM::create();
        svm->read(m["svm"]);
        if (!svm->isTrained()) throw error("one_vs_rest_svm: a stored SVM could not be read");
        svms_.push_back(svm);
      } else {
        svms_.push_back(nullptr);
      }
    }
  }

  /// Support-vector matrices (for fingerprints).
  std::vector<cv::Mat> support_vectors() const {
    std::vector<cv::Mat> v;
    for (const auto& s : svms_) v.push_back(s ? s->getSupportVectors() : cv::Mat());
    return v;
  }

 private:
  static cv::Mat to_cv(const Eigen::MatrixXd& H) {
    cv::Mat m(static_cast<int>(H.rows()), static_cast<int>(H.cols()), CV_32F);
    for (Eigen::Index i = 0; i < H.rows(); ++i)
      for (Eigen::Index j = 0; j < H.cols(); ++j) m.at<float>(static_cast<int>(i), static_cast<int>(j)) = static_cast<float>(H(i, j));
    return m;
  }

  svm_train_params params_{};
  std::vector<cv::Ptr<cv::ml::SVM>> svms_;
  std::vector<double> signs_;
  cv::Ptr<cv::ml::SVM::Kernel> kernel_;  ///< set by train_gram
  Eigen::Index gram_size_ = 0;
};

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_SVM_HPP
