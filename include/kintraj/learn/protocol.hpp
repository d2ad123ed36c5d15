#ifndef KINTRAJ_LEARN_PROTOCOL_HPP
#define KINTRAJ_LEARN_PROTOCOL_HPP

/// \file
/// Evaluation protocols: leave-one-subject-out, stratified k-fold, explicit
/// subject splits and every K-subject training combination (Castillo et al.,
/// Table 4: every 3 of 4 subjects); each turns a labelled dataset into train/test folds.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "kintraj/core/error.hpp"

namespace kintraj::learn {

/// One train/test split (indices into the dataset); train and test are disjoint.
struct fold {
  std::string name;  ///< e.g. the held-out subject
  std::vector<std::size_t> train, test;
};

/// A protocol as written on command lines:
///   "loso"               leave one subject out (one fold per subject);
///   "kfold:K"            stratified K-fold over videos (seeded shuffle within each class);
///   "subjects:a+b+c"     one fold testing on the listed subjects, training on the others;
///   "train:K"            one fold per K-subset of the subjects (all C(n, K), in
///                        lexicographic order of the sorted subject names), training on
///                        those K and testing on all the others; the fold is named after
///                        its training subjects, "s01+s02+s03".  Folds overlap in their
///                        test videos unless K = n - 1 (which is LOSO, fold by fold).
struct protocol {
  enum class kind { loso, kfold, subjects, train } type = kind::loso;
  int k = 0;  ///< K of kfold:K and train:K
  std::vector<std::string> test_subjects;
  std::string spec = "loso";

  /// The largest number of folds `train:K` may make (C(n, K) grows fast).
  static constexpr std::size_t max_combinations = 1000;

  static protocol parse(const std::string& s) {
    protocol p;
    p.spec = s;
    if (s == "loso") return p;
    auto integer_after = [&](std::size_t prefix) {
      try {
        std::size_t used = 0;
        const int k = std::stoi(s.substr(prefix), &used);
        if (used != s.size() - prefix) throw std::exception();
        return k;
      } catch (...) {
        throw invalid_argument("protocol '" + s + "': K must be an integer");
      }
    };
    if (s.rfind("kfold:", 0) == 0) {
      p.type = kind::kfold;
      p.k = integer_after(6);
      if (p.k < 2) throw invalid_argument("protocol '" + s + "': K must be at least 2");
      return p;
    }
    if (s.rfind("train:", 0) == 0) {
      p.type = kind::train;
      p.k = integer_after(6);
      if (p.k < 1) throw invalid_argument("protocol '" + s + "': K must be at least 1");
      return p;
    }
    if (s.rfind("subjects:", 0) == 0) {
      p.type = kind::subjects;
      std::string rest = s.substr(9);
      std::size_t at = 0;
      while (at <= rest.size()) {
        const std::size_t plus = std::min(rest.find('+', at), rest.size());
        if (plus > at) p.test_subjects.push_back(rest.substr(at, plus - at));
        at = plus + 1;
      }
      if (p.test_subjects.empty()) throw invalid_argument("protocol '" + s + "': no test subjects listed");
      return p;
    }
    throw invalid_argument("unknown protocol '" + s + "' (expected loso, kfold:K, subjects:a+b or train:K)");
  }
};

/// C(n, k), or `cap` + 1 as soon as it exceeds `cap` (no overflow).
inline std::size_t binomial_capped(std::size_t n, std::size_t k, std::size_t cap) {
  if (k > n) return 0;
  k = std::min(k, n - k);
  std::size_t c = 1;
  for (std::size_t i = 1; i <= k; ++i) {
    c = c * (n - k + i) / i;  // exact: C(n - k + i, i) after step i
    if (c > cap) return cap + 1;
  }
  return c;
}

/// The folds of `p` over videos with the given subjects and labels.  Throws
/// `invalid_argument` for a subject named by the protocol but absent from the
/// data, K larger than the number of videos, fewer than two subjects for LOSO,
/// and for train:K a K not below the number of subjects or more than
/// `protocol::max_combinations` folds.
inline std::vector<fold> make_folds(const protocol& p, const std::vector<std::string>& subjects, const std::vector<int>& labels,
                                    std::uint64_t seed = 1) {
  const std::size_t n = subjects.size();
  if (labels.size() != n) throw invalid_argument("make_folds: subjects and labels differ in length");
  std::vector<fold> out;
  const std::set<std::string> all(subjects.begin(), subjects.end());
  auto split_by = [&](const std::set<std::string>& test, std::string name) {
    fold f;
    f.name = std::move(name);
    for (std::size_t i = 0; i < n; ++i) (test.count(subjects[i]) ? f.test : f.train).push_back(i);
    return f;
  };
  switch (p.type) {
    case protocol::kind::loso:
      if (all.size() < 2) throw invalid_argument("protocol loso: needs at least two subjects, the data has " + std::to_string(all.size()));
      for (const auto& s : all) out.push_back(split_by({s}, s));
      break;
    case protocol::kind::subjects: {
      for (const auto& s : p.test_subjects)
        if (!all.count(s)) throw invalid_argument("protocol '" + p.spec + "': subject '" + s + "' is not in the dataset");
      const std::set<std::string> test(p.test_subjects.begin(), p.test_subjects.end());
      if (test.size() == all.size()) throw invalid_argument("protocol '" + p.spec + "': no subject is left for training");
      out.push_back(split_by(test, p.spec.substr(9)));
      break;
    }
    case protocol::kind::train: {
      const std::vector<std::string> names(all.begin(), all.end());  // sorted
      const std::size_t m = names.size(), k = static_cast<std::size_t>(p.k);
      if (p.k < 1 || k >= m)
        throw invalid_argument("protocol '" + p.spec + "': K must lie in [1, " + std::to_string(m) + " - 1] for the " + std::to_string(m) +
                               " subjects of the data (something must be left to test)");
      const std::size_t count = binomial_capped(m, k, protocol::max_combinations);
      if (count > protocol::max_combinations)
        throw invalid_argument("protocol '" + p.spec + "': C(" + std::to_string(m) + ", " + std::to_string(k) + ") combinations exceed the limit of " +
                               std::to_string(protocol::max_combinations) + " folds");
      std::vector<std::size_t> pick(k);  // the current K-subset, lexicographic order
      std::iota(pick.begin(), pick.end(), std::size_t{0});
      while (true) {
        std::set<std::string> train_set, test;
        std::string name;
        for (std::size_t j : pick) train_set.insert(names[j]), name += (name.empty() ? "" : "+") + names[j];
        for (const auto& s : all)
          if (!train_set.count(s)) test.insert(s);
        out.push_back(split_by(test, name));
        std::size_t j = k;  // advance: the rightmost index that can still move
        while (j > 0 && pick[j - 1] == m - k + (j - 1)) --j;
        if (j == 0) break;
        ++pick[j - 1];
        for (std::size_t t = j; t < k; ++t) pick[t] = pick[t - 1] + 1;
      }
      break;
    }
    case protocol::kind::kfold: {
      if (static_cast<std::size_t>(p.k) > n)
        throw invalid_argument("protocol '" + p.spec + "': K = " + std::to_string(p.k) + " exceeds the " + std::to_string(n) + " videos");
      std::map<int, std::vector<std::size_t>> by_class;
      for (std::size_t i = 0; i < n; ++i) by_class[labels[i]].push_back(i);
      std::mt19937_64 rng(seed);
      std::vector<int> which(n);
      std::size_t dealt = 0;  // continue the round-robin across classes so fold sizes stay balanced
      for (auto& [c, idx] : by_class) {
        std::shuffle(idx.begin(), idx.end(), rng);
        for (std::size_t i : idx) which[i] = static_cast<int>(dealt++ % static_cast<std::size_t>(p.k));
      }
      for (int f = 0; f < p.k; ++f) {
        fold fo;
        fo.name = "fold" + std::to_string(f + 1);
        for (std::size_t i = 0; i < n; ++i) (which[i] == f ? fo.test : fo.train).push_back(i);
        out.push_back(std::move(fo));
      }
      break;
    }
  }
  return out;
}

/// True if some video is in the test set of more than one fold (train:K with
/// K < n - 1): then per-video results pool several models and folds should be
/// reported one by one.
inline bool tests_overlap(const std::vector<fold>& folds) {
  std::set<std::size_t> seen;
  for (const auto& f : folds)
    for (std::size_t i : f.test)
      if (!seen.insert(i).second) return true;
  return false;
}

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_PROTOCOL_HPP
