#include "kintraj/learn/protocol.hpp"

#include <algorithm>
#include <map>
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

TEST_CASE("train K makes one fold per K-subset of the subjects, in lexicographic order", "[learn]") {
  // five subjects, unsorted and with uneven numbers of videos
  const std::vector<std::string> s{"s03", "s01", "s05", "s02", "s04", "s01", "s03", "s05", "s02", "s04", "s01"};
  const std::vector<int> y(s.size(), 0);
  const std::vector<std::string> names{"s01", "s02", "s03", "s04", "s05"};
  for (int k = 1; k <= 4; ++k) {
    const auto folds = make_folds(protocol::parse("train:" + std::to_string(k)), s, y);
    const std::size_t expected = binomial_capped(5, static_cast<std::size_t>(k), 1000);
    REQUIRE(folds.size() == expected);
    CHECK(expected == std::vector<std::size_t>{5, 10, 10, 5}[static_cast<std::size_t>(k - 1)]);
    std::set<std::set<std::string>> seen;
    std::map<std::size_t, int> tested;
    std::string previous;
    for (const auto& f : folds) {
      check_partition(f, s.size());
      std::set<std::string> train, test;
      for (std::size_t i : f.train) train.insert(s[i]);
      for (std::size_t i : f.test) test.insert(s[i]), ++tested[i];
      CHECK(train.size() == static_cast<std::size_t>(k));
      CHECK(test.size() == 5 - static_cast<std::size_t>(k));
      for (const auto& t : test) CHECK_FALSE(train.count(t));  // disjoint by subject, not only by video
      std::string name;
      for (const auto& t : train) name += (name.empty() ? "" : "+") + t;
      CHECK(f.name == name);
      CHECK(name > previous);  // lexicographic (equal-length names)
      previous = name;
      CHECK(seen.insert(train).second);  // every K-subset once
    }
    // each video is tested by the folds that do not train on its subject: C(4, K) of them
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(tested[i] == static_cast<int>(binomial_capped(4, static_cast<std::size_t>(k), 1000)));
    CHECK(tests_overlap(folds) == (k < 4));
  }
  CHECK(make_folds(protocol::parse("train:2"), s, y).front().name == "s01+s02");
  CHECK(make_folds(protocol::parse("train:2"), s, y).back().name == "s04+s05");
}

TEST_CASE("train n-1 is leave one subject out fold by fold", "[learn]") {
  const std::vector<std::string> s{"a", "b", "a", "c", "b", "c", "d", "d"};
  const std::vector<int> y{0, 1, 1, 0, 0, 1, 0, 1};
  const auto loso = make_folds(protocol::parse("loso"), s, y), train = make_folds(protocol::parse("train:3"), s, y);
  REQUIRE(train.size() == loso.size());
  std::map<std::vector<std::size_t>, std::vector<std::size_t>> by_test;
  for (const auto& f : loso) by_test[f.test] = f.train;
  for (const auto& f : train) {
    REQUIRE(by_test.count(f.test));
    CHECK(by_test[f.test] == f.train);
  }
  CHECK_FALSE(tests_overlap(train));
  CHECK_FALSE(tests_overlap(loso));
}

TEST_CASE("binomial coefficients are exact and capped", "[learn]") {
  for (std::size_t n = 0; n <= 20; ++n)
    for (std::size_t k = 0; k <= n; ++k) {
      const std::size_t c = binomial_capped(n, k, 1u << 30);
      if (k > 0) CHECK(c == binomial_capped(n - 1, k - 1, 1u << 30) + (k < n ? binomial_capped(n - 1, k, 1u << 30) : 0));  // Pascal
      CHECK(c == binomial_capped(n, n - k, 1u << 30));
    }
  CHECK(binomial_capped(4, 5, 10) == 0);
  CHECK(binomial_capped(99, 49, 1000) == 1001);
}

TEST_CASE("bad train K protocols are rejected", "[learn]") {
  const std::vector<std::string> s{"a", "b", "c"};
  const std::vector<int> y{0, 1, 0};
  for (const char* bad : {"train:", "train:0", "train:-1", "train:1.5", "train:x", "train:2x"})
    CHECK_THROWS_AS(protocol::parse(bad), kintraj::invalid_argument);
  CHECK_THROWS_WITH(protocol::parse("train:1.5"), Catch::Contains("integer"));
  CHECK_THROWS_WITH(make_folds(protocol::parse("train:3"), s, y), Catch::Contains("K must lie in [1, 3 - 1]"));
  CHECK_THROWS_AS(make_folds(protocol::parse("train:5"), s, y), kintraj::invalid_argument);
  CHECK_NOTHROW(make_folds(protocol::parse("train:2"), s, y));
  std::vector<std::string> many;  // 16 subjects: C(16, 8) = 12870 folds are too many
  for (int i = 0; i < 16; ++i) many.push_back("p" + std::to_string(100 + i));
  const std::vector<int> ym(many.size(), 0);
  CHECK_THROWS_WITH(make_folds(protocol::parse("train:8"), many, ym), Catch::Contains("exceed the limit of 1000"));
  CHECK(make_folds(protocol::parse("train:2"), many, ym).size() == 120);
  CHECK_THROWS_WITH(protocol::parse("leave-two-out"), Catch::Contains("train:K"));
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
