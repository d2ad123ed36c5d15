#ifndef KINTRAJ_LEARN_PROTOCOL_HPP
#define KINTRAJ_LEARN_PROTOCOL_HPP

/// \file
/// Evaluation protocols: leave-one-subject-out, stratified k-fold, explicit
/// subject splits; each turns a labelled dataset into train/test folds.

#include <algorithm>
#include <cstddef>
#include <cstdint>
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
///   "subjects:a+b+c"     one fold testing on the listed subjects, training on the others.
struct protocol {
  enum class kind { loso, kfold, subjects } type = kind::loso;
  int k = 0;
  std::vector<std::string> test_subjects;
  std::string spec = "loso";

  static protocol parse(const std::string& s) {
    protocol p;
    p.spec = s;
    if (s == "loso") return p;
    if (s.rfind("kfold:", 0) == 0) {
      p.type = kind::kfold;
      try {
        std::size_t used = 0;
        p.k = std::stoi(s.substr(6), &used);
        if (used != s.size() - 6) throw std::exception();
      } catch (...) {
        throw invalid_argument("protocol '" + s + "': K must be an integer");
      }
      if (p.k < 2) throw invalid_argument("protocol '" + s + "': K must be at least 2");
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
    throw invalid_argument("unknown protocol '" + s + "' (expected loso, kfold:K or subjects:a+b)");
  }
};

/// The folds of `p` over videos with the given subjects and labels.  Throws
/// `invalid_argument` for a subject named by the protocol but absent from the
/// data, K larger than the number of videos, or fewer than two subjects for LOSO.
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

}  // namespace kintraj::learn

#endif  // KINTRAJ_LEARN_PROTOCOL_HPP
