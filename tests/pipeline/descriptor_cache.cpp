#include "kintraj/pipeline/descriptor_cache.hpp"

#include "kintraj/detail/hash.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using namespace kintraj::learn;
using namespace kintraj::pipeline;

TEST_CASE("cached descriptors round trip exactly and corrupt entries read as misses", "[pipeline]") {
  kintraj::testing_support::temp_dir tmp;
  descriptor_cache cache(tmp / "cache");
  video_features v{{Eigen::MatrixXd::Random(7, 8), Eigen::MatrixXd(0, 8), Eigen::MatrixXd::Random(2, 3)}};
  CHECK_FALSE(cache.load("k1").has_value());
  cache.store("k1", v);
  const auto r = cache.load("k1");
  REQUIRE(r.has_value());
  REQUIRE(r->channels.size() == 3);
  for (std::size_t c = 0; c < 3; ++c) CHECK(r->channels[c] == v.channels[c]);
  CHECK_FALSE(cache.load("k2").has_value());
  const auto path = cache.entry("k1");
  const auto size = std::filesystem::file_size(path);
  {  // flip one payload byte
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 5));
    f.put('\x7f');
  }
  CHECK_FALSE(cache.load("k1").has_value());
  cache.store("k1", v);
  REQUIRE(cache.load("k1").has_value());
  std::filesystem::resize_file(path, size - 1);  // truncated
  CHECK_FALSE(cache.load("k1").has_value());
  std::ofstream(path, std::ios::binary | std::ios::app) << "xyz";  // trailing junk
  CHECK_FALSE(cache.load("k1").has_value());
}

TEST_CASE("a cache entry truncated at any length reads as a miss", "[pipeline]") {
  kintraj::testing_support::temp_dir tmp;
  descriptor_cache cache(tmp / "cache");
  const video_features v{{Eigen::MatrixXd::Constant(3, 4, 0.25), Eigen::MatrixXd::Constant(1, 2, -1.0)}};
  cache.store("k", v);
  const auto path = cache.entry("k");
  std::ifstream in(path, std::ios::binary);
  const std::string full{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  for (std::size_t n = 0; n < full.size(); ++n) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << full.substr(0, n);
    INFO("truncated to " << n << " of " << full.size() << " bytes");
    CHECK_FALSE(cache.load("k").has_value());
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << full;
  CHECK(cache.load("k").has_value());
}

TEST_CASE("a cache header claiming absurd sizes reads as a miss without allocating them", "[pipeline]") {
  kintraj::testing_support::temp_dir tmp;
  descriptor_cache cache(tmp / "cache");
  auto write_entry = [&](const std::string& payload, std::uint64_t claimed) {
    std::ofstream out(cache.entry("k"), std::ios::binary | std::ios::trunc);
    const std::uint32_t version = 1;
    const std::uint64_t sum = kintraj::detail::fnv1a(payload.data(), payload.size());
    out.write("KTDC", 4);
    out.write(reinterpret_cast<const char*>(&version), 4);
    out.write(reinterpret_cast<const char*>(&claimed), 8);
    out.write(reinterpret_cast<const char*>(&sum), 8);
    out << payload;
  };
  write_entry("", std::uint64_t(1) << 40);  // 1 TiB payload in a 24-byte file
  CHECK_FALSE(cache.load("k").has_value());
  // One channel of 2^63 x 2^63 doubles: r * k * 8 wraps to 0 in 64 bits.
  std::string payload(4 + 16, '\0');
  const std::uint32_t nc = 1;
  const std::uint64_t big = std::uint64_t(1) << 63;
  std::memcpy(payload.data(), &nc, 4);
  std::memcpy(payload.data() + 4, &big, 8);
  std::memcpy(payload.data() + 12, &big, 8);
  write_entry(payload, payload.size());
  CHECK_FALSE(cache.load("k").has_value());
}
