#include "kintraj/detail/hash.hpp"

#include <string_view>

#include <catch2/catch.hpp>

using kintraj::detail::fnv1a;

namespace {
std::uint64_t of(std::string_view s, std::uint64_t h = kintraj::detail::fnv1a_offset) { return fnv1a(s.data(), s.size(), h); }
}  // namespace

TEST_CASE("fnv1a gives the published FNV-1a 64 test vectors", "[detail]") {
  // Fowler, Noll, Vo, "FNV hash" reference test vectors (64-bit FNV-1a).
  CHECK(of("") == 0xcbf29ce484222325ull);
  CHECK(of("a") == 0xaf63dc4c8601ec8cull);
  CHECK(of("foobar") == 0x85944171f73967e8ull);
}

TEST_CASE("fnv1a continues a hash: pieces hash as their concatenation", "[detail]") {
  CHECK(of("bar", of("foo")) == of("foobar"));
  CHECK(of("", of("foobar")) == of("foobar"));
  CHECK(of("foobar") != of("foobaz"));
}
