#include "kintraj/track/cell_grid.hpp"

#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

using kintraj::track::cell_grid;

TEST_CASE("cell_grid covers the image with ceil-sized rows and columns", "[track]") {
  const cell_grid g(23, 11, 5);
  CHECK(g.cols() == 5);
  CHECK(g.rows() == 3);
  CHECK(g.cell_count() == 15u);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 23; ++x) {
      const auto c = g.cell_of(x, y);
      REQUIRE(c >= 0);
      CHECK(c == (y / 5) * 5 + x / 5);
    }
}

TEST_CASE("cell_grid rounds to the nearest pixel and rejects outside or non-finite positions", "[track]") {
  cell_grid g(20, 20, 5);
  CHECK(g.cell_of(4.4, 0.0) == 0);
  CHECK(g.cell_of(4.6, 0.0) == 1);
  CHECK(g.cell_of(-0.6, 3) == -1);
  CHECK(g.cell_of(19.6, 3) == -1);
  CHECK(g.cell_of(std::numeric_limits<double>::quiet_NaN(), 3) == -1);
  CHECK(g.mark(100, 100) == -1);
  CHECK(g.mark(7, 12) == g.cell_of(7, 12));
  CHECK(g.mark(8, 13) == g.cell_of(7, 12));
  CHECK(g.count(1, 2) == 2);
  CHECK(g.occupied(1, 2));
  CHECK_FALSE(g.occupied(2, 1));
  g.clear();
  CHECK_FALSE(g.occupied(1, 2));
}

TEST_CASE("cell_grid rejects a stride below one and negative sizes", "[track]") {
  CHECK_THROWS_AS(cell_grid(10, 10, 0), kintraj::invalid_argument);
  CHECK_THROWS_AS(cell_grid(-1, 10, 5), kintraj::invalid_argument);
}
