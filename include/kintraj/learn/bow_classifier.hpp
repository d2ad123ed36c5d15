#ifndef KINTRAJ_LEARN_BOW_CLASSIFIER_HPP
#define KINTRAJ_LEARN_BOW_CLASSIFIER_HPP

/// \file
/// `bow_classifier`: the trainable part of the gesture pipeline.  Per channel: a
/// standardiser and a k-means codebook (or, for Fisher vectors, a Gaussian mixture) over the
/// training descriptors; per video: the concatenated per-channel histograms (Fisher vectors);
/// then a one-vs-rest SVM with C chosen by cross-validation inside the training set.  `fit`
/// sees training videos only; with `classifier_params::mirror` it also learns from their
/// mirror images (the same gestures by the other hand), made in descriptor space.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "kintraj/bow/encoding.hpp"
#include "kintraj/bow/fisher.hpp"
#include "kintraj/bow/kmeans.hpp"
#include "kintraj/bow/standardiser.hpp"
#include "kintraj/core/error.hpp"
#include "kintraj/detail/hash.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/file_storage.hpp"
#include "kintraj/learn/protocol.hpp"
#include "kintraj/learn/svm.hpp"

namespace kintraj::learn {

/// The descriptors of one video, one matrix per channel (rows = descriptors,
/// e.g. one per trajectory; channel = a joint group, an image region, ...).
struct video_features {
  std::vector<Eigen::MatrixXd> channels;
};

/// Mirror copies of the training videos (`classifier_params::mirror`).
enum class mirror_copies { off, on, select };

/// The name of `m` ("off", "on", "select"), as `--mirror` and reports spell it.
inline const char* to_string(mirror_copies m) noexcept {
  return m == mirror_copies::on ? "on" : m == mirror_copies::select ? "select" : "off";
}

/// The mode named `s`; throws `invalid_argument` on another name.
inline mirror_copies mirror_copies_from_string(const std::string& s) {
  if (s == "off") return mirror_copies::off;
  if (s == "on") return mirror_copies::on;
  if (s == "select") return mirror_copies::select;
  throw invalid_argument("unknown mirror mode '" + s + "' (expected off, on or select)");
}

/// Parameters of `bow_classifier`.
struct classifier_params {
  bow::kmeans_params codebook{};              ///< per-channel k-means (k = 250 as the paper)
  bow::assignment encoding = bow::assignment::hard;
  double soft_sigma = 1.0;                    ///< soft assignment width (standardised units)
  /// encoding fisher: the per-channel Gaussian mixture (k = 16 Gaussians; its seed is the
  /// codebook's, so one seed sets both).
  bow::gmm_params mixture{};
  /// The SVM's kernel.  chi2 is defined on histograms: with the fisher encoding (signed
  /// entries) a chi2 request is served by the linear kernel, the Fisher vector's own (Perronnin
  /// et al. 2010), and `notes()` says so.
  kernel_type kernel = kernel_type::chi2;
  std::vector<double> c_grid{0.1, 1, 10, 100, 1000};  ///< C candidates (one value: no search)
  int inner_folds = 3;                        ///< stratified folds of the C search
  bool balanced = true;                       ///< inverse-frequency class weights per binary SVM
  /// chi2: channel c's term in the kernel's sum is channel_weights[c] D_c / A_c (empty: 1
  /// each, Wang et al.'s exp(-sum_c D_c / A_c)).  Each unit-weight term has mean 1 over the
  /// training pairs, so many channels (a temporal pyramid's cells) make the kernel's values
  /// e^-(channels): weight a group's cells to sum to 1 (`pipeline::feature_spec::channel_weights`).
  std::vector<double> channel_weights{};
  /// Mirror copies of the training videos: a left-handed person's gesture is the mirror image
  /// of a right-handed one's.  off; on: every training video is also trained on as its mirror
  /// image, its descriptors times `mirror_parity` (exact for descriptors with a mirror law,
  /// pipeline::feature_spec::mirror_parity), codebook included; select: on or off, whichever
  /// scores higher in a leave-one-group-out cross-validation over the training videos' groups
  /// (`fit`'s groups: the subjects; ties: off; fewer than 3 groups: off, with a note), each
  /// inner fold a whole classifier of its own (codebook, C, SVM): 2 G fits for G groups, on
  /// top of the final one.  docs/learning.md, "Mirror copies".
  mirror_copies mirror = mirror_copies::off;
  /// Per channel, per descriptor column: +1 or -1, the column's sign on the mirror image
  /// (needed by mirror on and select).
  std::vector<Eigen::VectorXd> mirror_parity{};
};

/// The kernel a classifier with `p` trains: `p.kernel`, but linear where the fisher encoding
/// meets a chi2 request (see `classifier_params::kernel`).
inline kernel_type effective_kernel(const classifier_params& p) noexcept {
  return p.encoding == bow::assignment::fisher && p.kernel == kernel_type::chi2 ? kernel_type::linear : p.kernel;
}

/// One prediction: the label index and a score per class (SVM decision values).
struct prediction {
  int label = -1;
  Eigen::VectorXd scores;
};

/// The classifier.  `fit` -> `predict`; `write`/`read` for model files.
class bow_classifier {
 public:
  bow_classifier() = default;
  explicit bow_classifier(classifier_params p) : params_(std::move(p)) {}

  /// Fits on `videos[i]` labelled `labels[i]` in [0, class_names.size()).  Every
  /// video must have the same number of channels, and every channel descriptors
  /// in some video.  `groups[i]` (e.g. the subject of video i; empty, or one per video) are
  /// the groups of `classifier_params::mirror`'s select, which needs them.
  void fit(const std::vector<const video_features*>& videos, const std::vector<int>& labels, std::vector<std::string> class_names,
           const std::vector<std::string>& groups = {}) {
    if (videos.empty() || videos.size() != labels.size()) throw invalid_argument("bow_classifier::fit: no videos or label count mismatch");
    if (!groups.empty() && groups.size() != videos.size())
      throw invalid_argument("bow_classifier::fit: " + std::to_string(groups.size()) + " groups for " + std::to_string(videos.size()) + " videos");
    if (params_.mirror == mirror_copies::select && groups.empty())
      throw invalid_argument("bow_classifier::fit: mirror select needs the training videos' groups (subjects)");
    classes_ = std::move(class_names);
    notes_.clear();
    mirrored_ = false;
    if (effective_kernel(params_) != params_.kernel) {
      params_.kernel = effective_kernel(params_);
      notes_.push_back("the fisher encoding uses the linear kernel, not chi2 (a Fisher vector is no histogram)");
    }
    const std::size_t nc = videos.front()->channels.size();
    if (nc == 0) throw invalid_argument("bow_classifier::fit: videos have no channels");
    if (!params_.channel_weights.empty() && params_.channel_weights.size() != nc)
      throw invalid_argument("bow_classifier::fit: " + std::to_string(params_.channel_weights.size()) + " channel weights for " +
                             std::to_string(nc) + " channels");
    for (const auto* v : videos)
      if (v->channels.size() != nc) throw invalid_argument("bow_classifier::fit: videos differ in channel count");
    // The training set: the videos, then (mirror on or select) their mirror images, same labels.
    std::vector<video_features> images;
    std::vector<const video_features*> with_images = videos;
    std::vector<int> y = labels;
    if (params_.mirror != mirror_copies::off) {
      check_mirror_parity(videos);
      images.reserve(videos.size());
      for (const auto* v : videos) images.push_back(mirror_image(*v));
      for (const auto& v : images) with_images.push_back(&v);
      y.insert(y.end(), labels.begin(), labels.end());
    }
    const std::size_t distinct_groups = std::set<std::string>(groups.begin(), groups.end()).size();
    Eigen::MatrixXd H;
    if (params_.mirror == mirror_copies::on) {
      H = fit_encoding(with_images);
      mirrored_ = true;
    } else if (params_.mirror == mirror_copies::select && distinct_groups >= 3) {
      const double without = group_accuracy(videos, labels, groups, mirror_copies::off);
      const double with = group_accuracy(videos, labels, groups, mirror_copies::on);
      mirrored_ = with > without + 1e-9;  // a tie (up to the sums' rounding) keeps them off
      H = fit_encoding(mirrored_ ? with_images : videos);
      char b[160];
      std::snprintf(b, sizeof b, "mirror copies %s: leave-one-group-out over %zu groups scored %.1f%% with them, %.1f%% without",
                    mirrored_ ? "on" : "off", distinct_groups, 100 * with, 100 * without);
      notes_.push_back(b);
    } else {
      if (params_.mirror == mirror_copies::select)
        notes_.push_back("mirror copies off: select needs at least 3 groups (subjects) in the training videos");
      H = fit_encoding(videos);
    }
    const std::vector<int>& yh = mirrored_ ? y : labels;
    chosen_c_ = select_c(H, yh, mirrored_ ? videos.size() : 0);
    svm_.train(H, yh, static_cast<int>(classes_.size()), {params_.kernel, chosen_c_, gamma_, params_.balanced});
  }

  /// The kernel-ready feature vector of a video: per-channel histograms, each
  /// multiplied by its channel weight (1 / A_c for chi2), concatenated.
  Eigen::VectorXd histogram(const video_features& v) const {
    if (v.channels.size() != channels_.size()) throw invalid_argument("bow_classifier: video has " + std::to_string(v.channels.size()) + " channels, the model " + std::to_string(channels_.size()));
    Eigen::VectorXd h(total_words());
    Eigen::Index at = 0;
    for (std::size_t c = 0; c < channels_.size(); ++c) {
      const Eigen::VectorXd hc = channel_histogram(c, v);
      h.segment(at, hc.size()) = channels_[c].weight * hc;
      at += hc.size();
    }
    return h;
  }

  prediction predict(const video_features& v) const {
    const Eigen::MatrixXd H = histogram(v).transpose();
    prediction p;
    p.scores = svm_.scores(H).row(0).transpose();
    p.scores.maxCoeff(&p.label);
    return p;
  }

  const std::vector<std::string>& class_names() const noexcept { return classes_; }
  const classifier_params& params() const noexcept { return params_; }
  double chosen_c() const noexcept { return chosen_c_; }
  /// True when the last `fit` trained on the mirror images too (mirror on, or select chose them).
  bool mirrored() const noexcept { return mirrored_; }
  /// What the last `fit` had to change and a user should hear about (e.g. a codebook with
  /// fewer words than asked for, because the training data held fewer descriptors).
  const std::vector<std::string>& notes() const noexcept { return notes_; }
  int channel_count() const noexcept { return static_cast<int>(channels_.size()); }
  const bow::kmeans_codebook& codebook(int c) const { return channels_.at(static_cast<std::size_t>(c)).codebook; }
  /// Channel c's Gaussian mixture (fitted with the fisher encoding only).
  const bow::gaussian_mixture& mixture(int c) const { return channels_.at(static_cast<std::size_t>(c)).mixture; }
  const bow::standardiser& normaliser(int c) const { return channels_.at(static_cast<std::size_t>(c)).norm; }

  /// FNV-1a hash of every fitted number (normalisers, words, channel weights,
  /// support vectors, C): equal fingerprints mean equal models.
  std::uint64_t fingerprint() const {
    std::uint64_t h = detail::fnv1a_offset;
    auto mix = [&](const void* p, std::size_t n) { h = detail::fnv1a(p, n, h); };
    for (const auto& c : channels_) {
      mix(c.norm.mean().data(), sizeof(double) * static_cast<std::size_t>(c.norm.mean().size()));
      mix(c.norm.scale().data(), sizeof(double) * static_cast<std::size_t>(c.norm.scale().size()));
      mix(c.codebook.centroids().data(), sizeof(double) * static_cast<std::size_t>(c.codebook.centroids().size()));
      mix(c.mixture.weights().data(), sizeof(double) * static_cast<std::size_t>(c.mixture.weights().size()));
      mix(c.mixture.means().data(), sizeof(double) * static_cast<std::size_t>(c.mixture.means().size()));
      mix(c.mixture.variances().data(), sizeof(double) * static_cast<std::size_t>(c.mixture.variances().size()));
      mix(&c.weight, sizeof c.weight);
    }
    for (const auto& sv : svm_.support_vectors())
      if (!sv.empty()) mix(sv.ptr(), sv.total() * sv.elemSize());
    mix(&chosen_c_, sizeof chosen_c_);
    return h;
  }

  /// Writes the model into the currently open map of `fs`.
  void write(cv::FileStorage& fs) const {
    fs << "classes" << "[";
    for (const auto& c : classes_) fs << c;
    fs << "]";
    fs << "codebook_k" << params_.codebook.k << "encoding" << bow::to_string(params_.encoding)
       << "soft_sigma" << params_.soft_sigma << "components" << params_.mixture.k << "C" << chosen_c_ << "gamma" << gamma_
       << "mirror_copies" << static_cast<int>(mirrored_);
    fs << "channels" << "[";
    for (const auto& c : channels_) {
      cv::Mat mean, scale;
      cv::eigen2cv(Eigen::MatrixXd(c.norm.mean()), mean);
      cv::eigen2cv(Eigen::MatrixXd(c.norm.scale()), scale);
      fs << "{" << "mean" << mean << "scale" << scale;
      if (params_.encoding == bow::assignment::fisher) {
        cv::Mat w, m, v;
        cv::eigen2cv(Eigen::MatrixXd(c.mixture.weights()), w);
        cv::eigen2cv(c.mixture.means(), m);
        cv::eigen2cv(c.mixture.variances(), v);
        fs << "gmm_weights" << w << "gmm_means" << m << "gmm_variances" << v;
      } else {
        cv::Mat words;
        cv::eigen2cv(c.codebook.centroids(), words);
        fs << "words" << words;
      }
      fs << "weight" << c.weight << "}";
    }
    fs << "]";
    fs << "svm" << "{";
    svm_.write(fs);
    fs << "}";
  }
  void read(const cv::FileNode& n) {
    if (n["classes"].empty() || n["channels"].empty() || n["svm"].empty()) throw error("model: missing classes, channels or svm");
    classes_.clear();
    for (const auto& c : n["classes"]) classes_.push_back(static_cast<std::string>(c));
    params_.codebook.k = static_cast<int>(n["codebook_k"]);
    // Models written before the soft assignment have no encoding: they used the hard one.  Any
    // other name is refused (it used to read as hard, silently).
    params_.encoding =
        n["encoding"].empty() ? bow::assignment::hard : bow::assignment_from_string(static_cast<std::string>(n["encoding"]));
    params_.soft_sigma = static_cast<double>(n["soft_sigma"]);
    if (!n["components"].empty()) params_.mixture.k = static_cast<int>(n["components"]);
    chosen_c_ = static_cast<double>(n["C"]);
    gamma_ = static_cast<double>(n["gamma"]);
    mirrored_ = !n["mirror_copies"].empty() && static_cast<int>(n["mirror_copies"]) != 0;  // older models: none
    channels_.clear();
    for (const auto& c : n["channels"]) {
      cv::Mat mean, scale;
      c["mean"] >> mean;
      c["scale"] >> scale;
      Eigen::MatrixXd m, s;
      cv::cv2eigen(mean, m);
      cv::cv2eigen(scale, s);
      channel ch;
      ch.norm = bow::standardiser(m.row(0), s.row(0));
      if (params_.encoding == bow::assignment::fisher) {
        if (c["gmm_weights"].empty() || c["gmm_means"].empty() || c["gmm_variances"].empty())
          throw error("model: a fisher channel without gmm_weights, gmm_means or gmm_variances");
        cv::Mat gw, gm, gv;
        c["gmm_weights"] >> gw;
        c["gmm_means"] >> gm;
        c["gmm_variances"] >> gv;
        Eigen::MatrixXd ew, em, ev;
        cv::cv2eigen(gw, ew);
        cv::cv2eigen(gm, em);
        cv::cv2eigen(gv, ev);
        ch.mixture = bow::gaussian_mixture::from_parameters(Eigen::Map<Eigen::VectorXd>(ew.data(), ew.size()), em, ev, params_.mixture);
        if (ch.mixture.dimension() != m.cols()) throw error("model: a channel's mixture and standardiser differ in dimension");
      } else {
        cv::Mat words;
        c["words"] >> words;
        Eigen::MatrixXd w;
        cv::cv2eigen(words, w);
        ch.codebook = bow::kmeans_codebook::from_centroids(w, params_.codebook);
      }
      ch.weight = static_cast<double>(c["weight"]);
      channels_.push_back(std::move(ch));
    }
    svm_.read(n["svm"]);
    params_.kernel = svm_.params().kernel;
    if (svm_.classes() != static_cast<int>(classes_.size())) throw error("model: class count and SVM count differ");
  }

  /// Saves to a cv::FileStorage file (`io::write_file_storage`: atomically, format by extension); `extra` may add more keys at top level.
  void save(const std::filesystem::path& path, const std::function<void(cv::FileStorage&)>& extra = {}) const {
    io::write_file_storage(path, [&](cv::FileStorage& fs) {
      fs << "kintraj_model" << 1;
      fs << "classifier" << "{";
      write(fs);
      fs << "}";
      if (extra) extra(fs);
    });
  }
  /// Loads a model saved by `save`; `extra` may read the keys it added.
  static bow_classifier load(const std::filesystem::path& path, const std::function<void(const cv::FileStorage&)>& extra = {}) {
    cv::FileStorage fs = io::open_file_storage(path, "model file");
    try {
      if (!fs.root().isMap() || static_cast<int>(fs["kintraj_model"]) != 1) throw file_error(path, "not a kintraj model file");
      bow_classifier m;
      m.read(fs["classifier"]);
      if (extra) extra(fs);
      return m;
    } catch (const file_error&) {
      throw;
    } catch (const std::exception& e) {
      throw file_error(path, std::string("cannot read model: ") + e.what());
    }
  }

 private:
  struct channel {
    bow::standardiser norm;
    bow::kmeans_codebook codebook;   // hard and soft
    bow::gaussian_mixture mixture;   // fisher
    double weight = 1;
  };

  // Fits the per-channel standardisers and codebooks (mixtures), the kernel's channel weights
  // and gamma on `videos`; returns their kernel-ready histograms, one row per video.
  Eigen::MatrixXd fit_encoding(const std::vector<const video_features*>& videos) {
    const std::size_t nc = videos.front()->channels.size();
    channels_.assign(nc, {});
    for (std::size_t c = 0; c < nc; ++c) {
      Eigen::Index rows = 0, cols = -1;
      for (const auto* v : videos) {
        rows += v->channels[c].rows();
        if (v->channels[c].rows() > 0) cols = v->channels[c].cols();
      }
      if (rows == 0) throw invalid_argument("bow_classifier::fit: channel " + std::to_string(c) + " has no descriptors in the training videos");
      Eigen::MatrixXd X(rows, cols);
      Eigen::Index at = 0;
      for (const auto* v : videos)
        if (v->channels[c].rows() > 0) {
          X.middleRows(at, v->channels[c].rows()) = v->channels[c];
          at += v->channels[c].rows();
        }
      channels_[c].norm.fit(X);
      if (params_.encoding == bow::assignment::fisher) {
        auto gp = params_.mixture;
        gp.seed = params_.codebook.seed + c;
        channels_[c].mixture = bow::gaussian_mixture(gp);
        channels_[c].mixture.fit(channels_[c].norm.transform(X));
        note_clamped(c, "the mixture", channels_[c].mixture.size(), gp.k, "Gaussians", rows);
        continue;
      }
      auto kp = params_.codebook;
      kp.seed += c;
      channels_[c].codebook = bow::kmeans_codebook(kp);
      channels_[c].codebook.fit(channels_[c].norm.transform(X));
      note_clamped(c, "the codebook", channels_[c].codebook.size(), kp.k, "words", rows);
    }
    // kernel normalisers from the training histograms only
    std::vector<Eigen::MatrixXd> raw(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      raw[c].resize(static_cast<Eigen::Index>(videos.size()), channel_size(c));
      for (std::size_t i = 0; i < videos.size(); ++i) raw[c].row(static_cast<Eigen::Index>(i)) = channel_histogram(c, *videos[i]).transpose();
      const double w = params_.channel_weights.empty() ? 1.0 : params_.channel_weights.at(c);
      channels_[c].weight = params_.kernel == kernel_type::chi2 ? w / chi2_normaliser(raw[c], params_.codebook.seed) : 1.0;
    }
    Eigen::MatrixXd H(static_cast<Eigen::Index>(videos.size()), total_words());
    for (Eigen::Index col = 0, c = 0; c < static_cast<Eigen::Index>(nc); col += raw[static_cast<std::size_t>(c)].cols(), ++c)
      H.middleCols(col, raw[static_cast<std::size_t>(c)].cols()) = channels_[static_cast<std::size_t>(c)].weight * raw[static_cast<std::size_t>(c)];
    gamma_ = params_.kernel == kernel_type::chi2 ? 1.0 : params_.kernel == kernel_type::rbf ? 1.0 / mean_squared_distance(H) : 1.0;
    return H;
  }

  // A note when channel c's model got fewer parts than asked for (too few training rows).
  void note_clamped(std::size_t c, const char* model, int got, int wanted, const char* parts, Eigen::Index rows) {
    if (got < wanted)
      notes_.push_back("channel " + std::to_string(c) + ": " + model + " has " + std::to_string(got) + " " + parts + ", not " +
                       std::to_string(wanted) + ": the training videos hold only " + std::to_string(rows) + " descriptors");
  }

  /// Entries of channel c's encoding: its words, or k (2 d + 1) for a Fisher vector.
  Eigen::Index channel_size(std::size_t c) const {
    const auto& ch = channels_[c];
    return params_.encoding == bow::assignment::fisher ? bow::fisher_vector_size(ch.mixture) : ch.codebook.size();
  }

  Eigen::Index total_words() const {
    Eigen::Index n = 0;
    for (std::size_t c = 0; c < channels_.size(); ++c) n += channel_size(c);
    return n;
  }

  Eigen::VectorXd channel_histogram(std::size_t c, const video_features& v) const {
    const auto& ch = channels_[c];
    const Eigen::MatrixXd& X = v.channels[c];
    if (X.rows() == 0) return Eigen::VectorXd::Zero(channel_size(c));
    const Eigen::MatrixXd Z = ch.norm.transform(X);
    switch (params_.encoding) {
      case bow::assignment::hard: return bow::hard_histogram(ch.codebook, Z);
      case bow::assignment::soft: return bow::soft_histogram(ch.codebook, Z, params_.soft_sigma);
      case bow::assignment::fisher: return bow::fisher_vector(ch.mixture, Z);
    }
    return {};
  }

  /// C by stratified k-fold inside the training set (ties -> smaller C).  The
  /// codebook is not refitted per inner fold (it saw the inner validation videos
  /// but never the outer test ones): a mild optimism in the choice of C only.  With
  /// `images` > 0 the last `images` rows of H are the mirror images of the first ones: the
  /// folds are made on the videos, each fold trains with its videos' images and tests on
  /// videos only, so that no video is validated against its own image.
  double select_c(const Eigen::MatrixXd& H, const std::vector<int>& y, std::size_t images = 0) const {
    if (params_.c_grid.empty()) throw invalid_argument("bow_classifier: empty C grid");
    const std::size_t n = static_cast<std::size_t>(H.rows()) - images;  // the videos; rows n + i: video i's image
    if (params_.c_grid.size() == 1 || params_.inner_folds < 2 || n < 2 * static_cast<std::size_t>(params_.inner_folds))
      return params_.c_grid.front();
    protocol p;
    p.type = protocol::kind::kfold;
    p.k = params_.inner_folds;
    p.spec = "kfold:" + std::to_string(p.k);
    const std::vector<int> yv(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    const auto folds = make_folds(p, std::vector<std::string>(n, "s"), yv, params_.codebook.seed + 1000);
    // One kernel matrix for every inner fold, class and C (the kernel does not depend on C).
    const Eigen::MatrixXf K = kernel_matrix(H, H, params_.kernel, gamma_);
    double best_c = params_.c_grid.front();
    int best_hits = -1;
    for (double C : params_.c_grid) {
      int hits = 0;
      for (const auto& f : folds) {
        std::vector<std::size_t> train = f.train;
        if (images > 0)
          for (std::size_t i : f.train) train.push_back(i + n);
        std::vector<int> yt;
        for (std::size_t i : train) yt.push_back(y[i]);
        one_vs_rest_svm s;
        s.train_gram(K, train, yt, static_cast<int>(classes_.size()), {params_.kernel, C, gamma_, params_.balanced});
        const auto pr = s.predict_gram(f.test);
        for (std::size_t i = 0; i < pr.size(); ++i) hits += pr[i] == y[f.test[i]];
      }
      if (hits > best_hits) best_hits = hits, best_c = C;
    }
    return best_c;
  }

  /// Mirror select's inner leave-one-group-out (`make_folds`' loso, the groups as subjects): the
  /// mean over groups of the accuracy on a group's videos of a whole classifier (codebook, C
  /// search, SVM) fitted on the other groups' videos with mirror copies `mode`.
  double group_accuracy(const std::vector<const video_features*>& videos, const std::vector<int>& labels,
                        const std::vector<std::string>& groups, mirror_copies mode) const {
    classifier_params p = params_;
    p.mirror = mode;
    const auto folds = make_folds(protocol{}, groups, labels);  // protocol{}: loso
    double sum = 0;
    for (const auto& f : folds) {
      std::vector<const video_features*> train;
      std::vector<int> y;
      for (std::size_t i : f.train) train.push_back(videos[i]), y.push_back(labels[i]);
      bow_classifier inner(p);
      inner.fit(train, y, classes_);
      std::size_t right = 0;
      for (std::size_t i : f.test) right += inner.predict(*videos[i]).label == labels[i];
      sum += static_cast<double>(right) / static_cast<double>(f.test.size());
    }
    return sum / static_cast<double>(folds.size());
  }

  // Mirror on or select: one parity per channel, of each channel's width, entries +-1.
  void check_mirror_parity(const std::vector<const video_features*>& videos) const {
    const std::size_t nc = videos.front()->channels.size();
    if (params_.mirror_parity.size() != nc)
      throw invalid_argument("bow_classifier::fit: mirror copies need a parity per channel (" + std::to_string(params_.mirror_parity.size()) +
                             " given for " + std::to_string(nc) + " channels; pipeline::feature_spec::mirror_parity)");
    for (std::size_t c = 0; c < nc; ++c) {
      const Eigen::VectorXd& p = params_.mirror_parity[c];
      if (!(p.array().abs() == 1).all()) throw invalid_argument("bow_classifier::fit: a mirror parity entry is not +1 or -1");
      for (const auto* v : videos)
        if (v->channels[c].rows() > 0 && v->channels[c].cols() != p.size())
          throw invalid_argument("bow_classifier::fit: channel " + std::to_string(c) + " has " + std::to_string(v->channels[c].cols()) +
                                 " columns, its mirror parity " + std::to_string(p.size()));
    }
  }

  // The mirror image of a video in descriptor space: each channel's columns times its parity.
  video_features mirror_image(const video_features& v) const {
    video_features m = v;
    for (std::size_t c = 0; c < m.channels.size(); ++c)
      if (m.channels[c].rows() > 0) m.channels[c] = m.channels[c] * params_.mirror_parity[c].asDiagonal();
    return m;
  }

  classifier_params params_{};
  std::vector<std::string> classes_;
  std::vector<channel> channels_;
  std::vector<std::string> notes_;
  bool mirrored_ = false;
  double gamma_ = 1;
  double chosen_c_ = 1;
  one_vs_rest_svm svm_;
};

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_BOW_CLASSIFIER_HPP
