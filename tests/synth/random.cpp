#include <kintraj/synth/random.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace kintraj::synth;

TEST_CASE("random draws are pure functions of their key", "[synth]") {
  CHECK(mix({1, 2, 3}) == mix({1, 2, 3}));
  CHECK(mix({1, 2}) != mix({2, 1}));
  CHECK(uniform01(42) == uniform01(42));
  CHECK(gaussian_approx(7) == gaussian_approx(7));
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 1000; ++i) seen.insert(splitmix64(counter_key(99, i)));
  CHECK(seen.size() == 1000);
}

TEST_CASE("uniform01 is uniform on the unit interval", "[synth]") {
  const int n = 200000;
  double s = 0, s2 = 0;
  int below_quarter = 0;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(counter_key(5, static_cast<std::uint64_t>(i)));
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    s += u;
    s2 += u * u;
    below_quarter += u < 0.25;
  }
  CHECK(s / n == Approx(0.5).margin(0.005));
  CHECK(s2 / n - (s / n) * (s / n) == Approx(1.0 / 12).epsilon(0.02));
  CHECK(below_quarter / double(n) == Approx(0.25).margin(0.005));
}

TEST_CASE("gaussian_approx has zero mean, unit variance and bounded tails", "[synth]") {
  const int n = 200000;
  double s = 0, s2 = 0, s4 = 0, worst = 0;
  for (int i = 0; i < n; ++i) {
    const double g = gaussian_approx(counter_key(11, static_cast<std::uint64_t>(i)));
    s += g;
    s2 += g * g;
    s4 += g * g * g * g;
    worst = std::max(worst, std::abs(g));
  }
  CHECK(s / n == Approx(0).margin(0.01));
  CHECK(s2 / n == Approx(1).epsilon(0.015));
  // Irwin-Hall with 4 terms: kurtosis 3 - 6/(5*4) = 2.7 (a Gaussian has 3).
  CHECK(s4 / n == Approx(2.7).epsilon(0.03));
  CHECK(worst <= 2 * std::sqrt(3.0));
}
