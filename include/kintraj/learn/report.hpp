#ifndef KINTRAJ_LEARN_REPORT_HPP
#define KINTRAJ_LEARN_REPORT_HPP

/// \file
/// Classification reports: accuracy, per-subject accuracy (Castillo et al.,
/// Tables 1-4), confusion matrix (counts and row-normalised), per-class precision,
/// recall and F1; printed as tables, written as report.json, per_subject.csv and a
/// labelled confusion heat map (confusion.png).  docs/learning.md gives the format.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "kintraj/core/error.hpp"
#include "kintraj/io/atomic_file.hpp"
#include "kintraj/io/frame_io.hpp"

namespace kintraj::learn {

/// A summary of predictions against truth.
struct classification_report {
  std::vector<std::string> classes;
  Eigen::MatrixXi confusion;  ///< rows = true class, columns = predicted class (counts)
  std::vector<std::pair<std::string, double>> per_subject;  ///< accuracy per subject, sorted by subject
  std::vector<std::pair<std::string, int>> subject_videos;  ///< videos per subject
  std::vector<double> precision, recall, f1;                ///< per class (0 when undefined)
  double accuracy = 0;
  double mean_subject_accuracy = 0;
  std::string protocol;
  std::size_t n_videos = 0;
  std::vector<std::pair<std::string, std::string>> params;  ///< shown and stored as given (values are JSON literals)
  /// Videos that could not be processed at all and were left out: (video, the error).
  std::vector<std::pair<std::string, std::string>> failed;

  /// Confusion with each row divided by its sum (rows with no video stay 0).
  Eigen::MatrixXd row_normalised() const {
    Eigen::MatrixXd r = confusion.cast<double>();
    for (Eigen::Index i = 0; i < r.rows(); ++i)
      if (r.row(i).sum() > 0) r.row(i) /= r.row(i).sum();
    return r;
  }
};

/// Builds the report.  Videos with predicted < 0 (never tested) are skipped.
inline classification_report make_report(const std::vector<int>& truth, const std::vector<int>& predicted,
                                         const std::vector<std::string>& subjects, std::vector<std::string> classes,
                                         std::string protocol, std::vector<std::pair<std::string, std::string>> params = {}) {
  if (truth.size() != predicted.size() || truth.size() != subjects.size()) throw invalid_argument("make_report: length mismatch");
  classification_report r;
  const int k = static_cast<int>(classes.size());
  r.classes = std::move(classes);
  r.protocol = std::move(protocol);
  r.params = std::move(params);
  r.confusion = Eigen::MatrixXi::Zero(k, k);
  std::map<std::string, std::pair<int, int>> subj;  // hits, total
  int hits = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (predicted[i] < 0) continue;
    if (truth[i] < 0 || truth[i] >= k || predicted[i] >= k) throw invalid_argument("make_report: label out of range");
    ++r.confusion(truth[i], predicted[i]);
    ++r.n_videos;
    hits += truth[i] == predicted[i];
    auto& s = subj[subjects[i]];
    s.first += truth[i] == predicted[i];
    ++s.second;
  }
  r.accuracy = r.n_videos ? static_cast<double>(hits) / static_cast<double>(r.n_videos) : 0.0;
  for (const auto& [name, hs] : subj) {
    r.per_subject.emplace_back(name, static_cast<double>(hs.first) / hs.second);
    r.subject_videos.emplace_back(name, hs.second);
    r.mean_subject_accuracy += r.per_subject.back().second / static_cast<double>(subj.size());
  }
  for (int c = 0; c < k; ++c) {
    const double tp = r.confusion(c, c), col = r.confusion.col(c).sum(), row = r.confusion.row(c).sum();
    const double p = col > 0 ? tp / col : 0, q = row > 0 ? tp / row : 0;
    r.precision.push_back(p);
    r.recall.push_back(q);
    r.f1.push_back(p + q > 0 ? 2 * p * q / (p + q) : 0);
  }
  return r;
}

namespace detail_report {
inline std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else o += c;
  }
  return o + "\"";
}
inline std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
}  // namespace detail_report

/// The report as JSON: keys accuracy, mean_subject_accuracy, per_subject {subject:
/// accuracy}, subject_videos, classes, confusion (counts, rows = truth),
/// confusion_normalised, precision, recall, f1, protocol, n_videos, params, failed
/// [{video, error}] (empty when every video was processed).
inline std::string to_json(const classification_report& r) {
  using detail_report::json_string;
  using detail_report::num;
  std::ostringstream o;
  o << "{\n  \"accuracy\": " << num(r.accuracy) << ",\n  \"mean_subject_accuracy\": " << num(r.mean_subject_accuracy)
    << ",\n  \"protocol\": " << json_string(r.protocol) << ",\n  \"n_videos\": " << r.n_videos << ",\n  \"classes\": [";
  for (std::size_t i = 0; i < r.classes.size(); ++i) o << (i ? ", " : "") << json_string(r.classes[i]);
  o << "],\n  \"per_subject\": {";
  for (std::size_t i = 0; i < r.per_subject.size(); ++i) o << (i ? ", " : "") << json_string(r.per_subject[i].first) << ": " << num(r.per_subject[i].second);
  o << "},\n  \"subject_videos\": {";
  for (std::size_t i = 0; i < r.subject_videos.size(); ++i) o << (i ? ", " : "") << json_string(r.subject_videos[i].first) << ": " << r.subject_videos[i].second;
  o << "},\n  \"confusion\": [";
  for (Eigen::Index i = 0; i < r.confusion.rows(); ++i) {
    o << (i ? ", " : "") << "[";
    for (Eigen::Index j = 0; j < r.confusion.cols(); ++j) o << (j ? ", " : "") << r.confusion(i, j);
    o << "]";
  }
  const Eigen::MatrixXd rn = r.row_normalised();
  o << "],\n  \"confusion_normalised\": [";
  for (Eigen::Index i = 0; i < rn.rows(); ++i) {
    o << (i ? ", " : "") << "[";
    for (Eigen::Index j = 0; j < rn.cols(); ++j) o << (j ? ", " : "") << num(rn(i, j));
    o << "]";
  }
  auto vec = [&](const char* key, const std::vector<double>& v) {
    o << ",\n  \"" << key << "\": [";
    for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << num(v[i]);
    o << "]";
  };
  o << "]";
  vec("precision", r.precision);
  vec("recall", r.recall);
  vec("f1", r.f1);
  o << ",\n  \"params\": {";
  for (std::size_t i = 0; i < r.params.size(); ++i) o << (i ? ", " : "") << json_string(r.params[i].first) << ": " << r.params[i].second;
  o << "},\n  \"failed\": [";
  for (std::size_t i = 0; i < r.failed.size(); ++i)
    o << (i ? ", " : "") << "{\"video\": " << json_string(r.failed[i].first) << ", \"error\": " << json_string(r.failed[i].second) << "}";
  o << "]\n}\n";
  return o.str();
}

/// Prints the per-subject table, the confusion matrix and the per-class table.
inline void print_report(std::FILE* out, const classification_report& r) {
  std::fprintf(out, "protocol %s, %zu videos, %zu classes\n\n%-16s %7s %8s\n", r.protocol.c_str(), r.n_videos, r.classes.size(),
               "subject", "videos", "accuracy");
  for (std::size_t i = 0; i < r.per_subject.size(); ++i)
    std::fprintf(out, "%-16s %7d %7.1f%%\n", r.per_subject[i].first.c_str(), r.subject_videos[i].second, 100 * r.per_subject[i].second);
  std::fprintf(out, "%-16s %7zu %7.1f%%\n%-16s %7s %7.1f%%\n\nconfusion (rows = truth, columns = predicted)\n%-12s", "overall",
               r.n_videos, 100 * r.accuracy, "mean of subjects", "", 100 * r.mean_subject_accuracy, "");
  for (std::size_t j = 0; j < r.classes.size(); ++j) std::fprintf(out, " %5.5s", r.classes[j].c_str());
  std::fprintf(out, "\n");
  for (Eigen::Index i = 0; i < r.confusion.rows(); ++i) {
    std::fprintf(out, "%-12.12s", r.classes[static_cast<std::size_t>(i)].c_str());
    for (Eigen::Index j = 0; j < r.confusion.cols(); ++j) std::fprintf(out, " %5d", r.confusion(i, j));
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "\n%-16s %9s %7s %6s\n", "class", "precision", "recall", "F1");
  for (std::size_t c = 0; c < r.classes.size(); ++c)
    std::fprintf(out, "%-16.16s %9.3f %7.3f %6.3f\n", r.classes[c].c_str(), r.precision[c], r.recall[c], r.f1[c]);
  if (!r.failed.empty()) {
    std::fprintf(out, "\n%zu video%s failed and %s left out:\n", r.failed.size(), r.failed.size() == 1 ? "" : "s",
                 r.failed.size() == 1 ? "was" : "were");
    for (const auto& [video, why] : r.failed) std::fprintf(out, "  %s: %s\n", video.c_str(), why.c_str());
  }
}

/// A labelled heat map of the row-normalised confusion: white (0) to dark blue (1),
/// each cell showing its count, class names on both axes, accuracy in the title.
inline cv::Mat render_confusion(const classification_report& r) {
  const int k = static_cast<int>(r.classes.size());
  const int cell = std::clamp(560 / std::max(1, k), 28, 64);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double fs = 0.45;
  int label_w = 0;
  for (const auto& c : r.classes) label_w = std::max(label_w, cv::getTextSize(c, font, fs, 1, nullptr).width);
  label_w += 16;
  const int left = label_w + 24, top = label_w + 52, W = left + k * cell + 20, H = top + k * cell + 40;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const Eigen::MatrixXd rn = r.row_normalised();
  char title[128];
  std::snprintf(title, sizeof title, "accuracy %.1f%%  (%zu videos, %s)", 100 * r.accuracy, r.n_videos, r.protocol.c_str());
  cv::putText(img, title, {10, 22}, font, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double v = rn(i, j);
      const cv::Scalar colour(255 - 115 * v, 255 - 200 * v, 255 - 235 * v);  // BGR: white -> dark blue
      const cv::Rect box(left + j * cell, top + i * cell, cell, cell);
      cv::rectangle(img, box, colour, cv::FILLED);
      cv::rectangle(img, box, {200, 200, 200}, 1);
      const std::string t = std::to_string(r.confusion(i, j));
      const auto sz = cv::getTextSize(t, font, fs, 1, nullptr);
      cv::putText(img, t, {box.x + (cell - sz.width) / 2, box.y + (cell + sz.height) / 2}, font, fs,
                  v > 0.5 ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
  for (int i = 0; i < k; ++i) {  // row labels (truth)
    const auto sz = cv::getTextSize(r.classes[static_cast<std::size_t>(i)], font, fs, 1, nullptr);
    cv::putText(img, r.classes[static_cast<std::size_t>(i)], {left - 8 - sz.width, top + i * cell + (cell + sz.height) / 2}, font, fs, {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::Mat col(label_w, k * cell, CV_8UC3, cv::Scalar(255, 255, 255));  // column labels, drawn flat then rotated
  cv::Mat colt;
  cv::rotate(col, colt, cv::ROTATE_90_CLOCKWISE);
  for (int j = 0; j < k; ++j) {
    const auto sz = cv::getTextSize(r.classes[static_cast<std::size_t>(j)], font, fs, 1, nullptr);
    cv::putText(colt, r.classes[static_cast<std::size_t>(j)], {8, j * cell + (cell + sz.height) / 2}, font, fs, {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::rotate(colt, col, cv::ROTATE_90_COUNTERCLOCKWISE);
  col.copyTo(img(cv::Rect(left, top - label_w - 4, k * cell, label_w)));
  cv::putText(img, "predicted", {left, 44}, font, 0.5, {90, 90, 90}, 1, cv::LINE_AA);
  cv::Mat side(24, k * cell, CV_8UC3, cv::Scalar(255, 255, 255)), sider;
  cv::putText(side, "truth", {4, 17}, font, 0.5, {90, 90, 90}, 1, cv::LINE_AA);
  cv::rotate(side, sider, cv::ROTATE_90_COUNTERCLOCKWISE);
  sider.copyTo(img(cv::Rect(0, top, 24, k * cell)));
  return img;
}

/// Writes `dir`/report.json, per_subject.csv (subject,videos,accuracy) and
/// confusion.png, each atomically; creates `dir`.
inline void write_report(const std::filesystem::path& dir, const classification_report& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) throw file_error(dir, "cannot create the report folder");
  auto text = [](const std::filesystem::path& p, const std::string& s) { io::write_file(p, s); };
  text(dir / "report.json", to_json(r));
  std::ostringstream csv;
  csv << "subject,videos,accuracy\n";
  for (std::size_t i = 0; i < r.per_subject.size(); ++i)
    csv << r.per_subject[i].first << ',' << r.subject_videos[i].second << ',' << detail_report::num(r.per_subject[i].second) << '\n';
  text(dir / "per_subject.csv", csv.str());
  io::write_image_file(dir / "confusion.png", render_confusion(r));
}

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_REPORT_HPP
