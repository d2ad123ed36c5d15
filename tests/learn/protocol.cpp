#include "kintraj/learn/protocol.hpp"

#include <algorithm>
#include <set>

#include <catch2/catch.hpp>

using namespace kintraj::learn;

namespace {
void check_partition(const fold& f, std::size_t n) {
  std::set<std::size_t> tr(f.train.begin(), f.train.end()), te(f.test.begin(), f.test.end());
  for (std::size_t i : te) CHECK_FALSE(tr.count(i));
  CHECK(tr.size() + te.size() == n);
}
}  // namespace

TEST_CASE("leave one subject out tests every subject once, on its own videos only", "[learn]") {
  const std::vector<std::string> s{"a", "b", "a", "c", "b", "c", "a"};
  const std::vector<int> y{0, 1, 1, 0, 0, 1, 0};
  const auto folds = make_folds(protocol::parse("loso"), s, y);
  REQUIRE(folds.size() == 3);
  std::vector<int> tested(s.size(), 0);
  for (const auto& f : folds) {
    check_partition(f, s.size());
    for (std::size_t i : f.test) {
      CHECK(s[i] == f.name);
      ++tested[i];
    }
    for (std::size_t i : f.train) CHECK(s[i] != f.name);
  }
  CHECK(std::all_of(tested.begin(), tested.end(), [](int t) { return t == 1; }));
}

TEST_CASE("stratified k-fold keeps class proportions and covers every video once", "[learn]") {
  std::vector<std::string> s(60, "x");
  std::vector<int> y;
  for (int i = 0; i < 60; ++i) y.push_back(i < 30 ? 0 : i < 50 ? 1 : 2);
  const auto folds = make_folds(protocol::parse("kfold:5"), s, y, 3);
  REQUIRE(folds.size() == 5);
  std::vector<int> tested(60, 0);
  for (const auto& f : folds) {
    check_partition(f, 60);
    CHECK(f.test.size() == 12);
    int c0 = 0, c1 = 0;
    for (std::size_t i : f.test) c0 += y[i] == 0, c1 += y[i] == 1, ++tested[i];
    CHECK(c0 == 6);
    CHECK(c1 == 4);
  }
  CHECK(std::all_of(tested.begin(), tested.end(), [](int t) { return t == 1; }));
  CHECK(make_folds(protocol::parse("kfold:5"), s, y, 3)[2].test == folds[2].test);
}

TEST_CASE("explicit subject splits train on the other subjects", "[learn]") {
  const std::vector<std::string> s{"a", "b", "c", "a", "b", "c"};
  const std::vector<int> y{0, 1, 0, 1, 0, 1};
  const auto f = make_folds(protocol::parse("subjects:a+c"), s, y);
  REQUIRE(f.size() == 1);
  CHECK(f[0].train == std::vector<std::size_t>{1, 4});
  CHECK(f[0].test == std::vector<std::size_t>{0, 2, 3, 5});
}

TEST_CASE("bad protocols and subjects missing from the data are rejected", "[learn]") {
  const std::vector<std::string> s{"a", "b"};
  const std::vector<int> y{0, 1};
  CHECK_THROWS_WITH(make_folds(protocol::parse("subjects:zz"), s, y), Catch::Contains("subject 'zz' is not in the dataset"));
  CHECK_THROWS_AS(make_folds(protocol::parse("subjects:a+b"), s, y), kintraj::invalid_argument);
  CHECK_THROWS_AS(make_folds(protocol::parse("kfold:3"), s, y), kintraj::invalid_argument);
  CHECK_THROWS_AS(make_folds(protocol::parse("loso"), {"a", "a"}, y), kintraj::invalid_argument);
  for (const char* bad : {"kfold:", "kfold:x", "kfold:1", "subjects:", "lopo", "kfold:3x"})
    CHECK_THROWS_AS(protocol::parse(bad), kintraj::invalid_argument);
}
