#include "kintraj/learn/descriptor_cache.hpp"

#include <fstream>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using namespace kintraj::learn;

TEST_CASE("cached descriptors round trip exactly and corrupt entries read as misses", "[learn]") {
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
