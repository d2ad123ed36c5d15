#include "kintraj/io/input_limits.hpp"

#include <climits>

#include <catch2/catch.hpp>

namespace io = kintraj::io;

TEST_CASE("check_announced_size accepts sizes up to the limit and refuses beyond it, without overflow", "[io]") {
  CHECK(io::default_max_pixels == 8192LL * 8192LL);
  CHECK_NOTHROW(io::check_announced_size("a.png", "PNG", 8192, 8192, io::default_max_pixels));
  CHECK_NOTHROW(io::check_announced_size("a.png", "PNG", 1, 1, 1));
  CHECK_NOTHROW(io::check_announced_size("a.png", "PNG", io::default_max_pixels, 1, io::default_max_pixels));
  CHECK_THROWS_WITH(io::check_announced_size("a.png", "PNG", 8193, 8192, io::default_max_pixels),
                    Catch::StartsWith("a.png: PNG header announces 8193x8192 pixels") && Catch::Contains("67108864"));
  CHECK_THROWS_WITH(io::check_announced_size("b.pfm", "PFM", 100000, 100000, io::default_max_pixels),
                    Catch::Contains("b.pfm") && Catch::Contains("100000x100000") && Catch::Contains("refused before decoding"));
  CHECK_THROWS_WITH(io::check_announced_size("c", "BMP", 0, 5, 100), Catch::Contains("empty size (0x5)"));
  CHECK_THROWS_WITH(io::check_announced_size("c", "BMP", 5, -1, 100), Catch::Contains("empty size"));
  CHECK_THROWS_AS(io::check_announced_size("c", "TIFF", LLONG_MAX, LLONG_MAX, io::default_max_pixels), kintraj::file_error);
  CHECK_THROWS_AS(io::check_announced_size("c", "TIFF", 11, 10, 109), kintraj::file_error);
  CHECK_NOTHROW(io::check_announced_size("c", "TIFF", 11, 10, 110));
}
