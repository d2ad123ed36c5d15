#include "kintraj/learn/report.hpp"

#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using namespace kintraj::learn;

namespace {
classification_report example() {
  // truth:     0 0 0 1 1 2 ; predicted: 0 0 1 1 2 2 ; subjects a a b b c c
  return make_report({0, 0, 0, 1, 1, 2}, {0, 0, 1, 1, 2, 2}, {"a", "a", "b", "b", "c", "c"}, {"x", "y", "z"}, "loso",
                     {{"codebook", "250"}});
}
}  // namespace

TEST_CASE("reports count the confusion and derive accuracy, precision, recall and F1", "[learn]") {
  const auto r = example();
  CHECK(r.n_videos == 6);
  CHECK(r.accuracy == Approx(4.0 / 6));
  CHECK(r.confusion(0, 0) == 2);
  CHECK(r.confusion(0, 1) == 1);
  CHECK(r.confusion.sum() == 6);
  CHECK(r.per_subject.at(0).second == 1.0);
  CHECK(r.per_subject.at(1).second == 0.5);
  CHECK(r.mean_subject_accuracy == Approx((1 + 0.5 + 0.5) / 3));
  CHECK(r.precision[1] == Approx(0.5));
  CHECK(r.recall[0] == Approx(2.0 / 3));
  CHECK(r.f1[2] == Approx(2 * 0.5 * 1 / 1.5));
  const Eigen::MatrixXd n = r.row_normalised();
  for (Eigen::Index i = 0; i < 3; ++i) CHECK(n.row(i).sum() == Approx(1));
}

TEST_CASE("reports are written as JSON, CSV and a heat map", "[learn]") {
  kintraj::testing_support::temp_dir tmp;
  const auto r = example();
  write_report(tmp / "out", r);
  std::ifstream j(tmp / "out" / "report.json");
  std::stringstream ss;
  ss << j.rdbuf();
  const std::string s = ss.str();
  for (const char* key : {"\"accuracy\": 0.666667", "\"per_subject\": {\"a\": 1, \"b\": 0.5", "\"classes\": [\"x\", \"y\", \"z\"]",
                          "\"confusion\": [[2, 1, 0]", "\"protocol\": \"loso\"", "\"n_videos\": 6", "\"params\": {\"codebook\": 250}"})
    CHECK(s.find(key) != std::string::npos);
  std::ifstream c(tmp / "out" / "per_subject.csv");
  std::string header, first;
  std::getline(c, header);
  std::getline(c, first);
  CHECK(header == "subject,videos,accuracy");
  CHECK(first == "a,2,1");
  const cv::Mat img = cv::imread((tmp / "out" / "confusion.png").string());
  REQUIRE(!img.empty());
  CHECK(img.cols > 3 * 28);
  CHECK(render_confusion(r).size() == img.size());
}

TEST_CASE("reports list the videos that failed, escaped, in JSON and in print", "[learn]") {
  auto r = example();
  CHECK(to_json(r).find("\"failed\": []") != std::string::npos);
  r.failed = {{"data/s1/\"ring\"/r0", "scene flow: no depth"}, {"data/s2/push/r1", "cannot decode"}};
  const std::string j = to_json(r);
  CHECK(j.find("\"failed\": [{\"video\": \"data/s1/\\\"ring\\\"/r0\", \"error\": \"scene flow: no depth\"}, {\"video\": \"data/s2/push/r1\"") !=
        std::string::npos);
  char buf[4096] = {};
  std::FILE* f = fmemopen(buf, sizeof buf - 1, "w");
  REQUIRE(f);
  print_report(f, r);
  std::fclose(f);
  const std::string printed(buf);
  CHECK(printed.find("2 videos failed and were left out") != std::string::npos);
  CHECK(printed.find("data/s2/push/r1: cannot decode") != std::string::npos);
}

TEST_CASE("reports reject inconsistent inputs", "[learn]") {
  CHECK_THROWS_AS(make_report({0}, {0, 1}, {"a"}, {"x"}, "loso"), kintraj::invalid_argument);
  CHECK_THROWS_AS(make_report({0}, {3}, {"a"}, {"x"}, "loso"), kintraj::invalid_argument);
  CHECK(to_json(make_report({0}, {-1}, {"a"}, {"x"}, "loso")).find("\"n_videos\": 0") != std::string::npos);
}
