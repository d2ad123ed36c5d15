#include "kintraj/track/grid_sampling.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include <catch2/catch.hpp>

#include "track/render.hpp"

using namespace kintraj;
using namespace kintraj::track;

namespace {
rgbd_frame textured_frame() {
  testing_support::layered_scene sc;
  sc.width = 97;
  sc.height = 61;
  sc.layers.push_back(testing_support::background_wall(1.8));
  auto f = sc.frame(0);
  for (int y = 0; y < 20; ++y)  // a hole in the depth: top-left corner
    for (int x = 0; x < 30; ++x) f.depth_m(x, y) = std::numeric_limits<float>::quiet_NaN();
  return f;
}

// The SamplingPolicy laws of concepts.hpp for one (frame, grid).
template <SamplingPolicy S>
void check_sampling_laws(const S& s, const rgbd_frame& f, const cell_grid& g) {
  const auto seeds = s.seed(f, g);
  std::set<std::ptrdiff_t> cells;
  for (const auto& p : seeds) {
    REQUIRE(p.x() >= 0);
    REQUIRE(p.y() >= 0);
    REQUIRE(p.x() <= f.width() - 1);
    REQUIRE(p.y() <= f.height() - 1);
    const float z = f.depth_m(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
    REQUIRE(std::isfinite(z));
    REQUIRE(z > 0);
    const auto c = g.cell_of(p.x(), p.y());
    REQUIRE(c >= 0);
    REQUIRE(g.count(c) == 0);
    REQUIRE(cells.insert(c).second);
  }
  CHECK(seeds.size() <= g.cell_count());
  CHECK(s.seed(f, g) == seeds);
}
}  // namespace

TEST_CASE("grid_sampling obeys the sampling laws on free and partly occupied grids", "[track]") {
  const auto f = textured_frame();
  for (const int stride : {1, 3, 5, 8}) {
    grid_sampling s;
    s.stride_px = stride;
    cell_grid g(f.width(), f.height(), stride);
    check_sampling_laws(s, f, g);
    for (int y = 0; y < f.height(); y += 2) g.mark(0.7 * y + 20, y);
    check_sampling_laws(s, f, g);
  }
}

TEST_CASE("grid_sampling seeds every free cell centre with depth when the structure test is off", "[track]") {
  const auto f = textured_frame();
  grid_sampling s;
  s.min_eigen_quality = 0;
  const cell_grid g(f.width(), f.height(), 5);
  const auto seeds = s.seed(f, g);
  std::size_t expected = 0;
  for (int j = 0; j < g.rows(); ++j)
    for (int i = 0; i < g.cols(); ++i) {
      const int x = std::min(i * 5 + 2, f.width() - 1), y = std::min(j * 5 + 2, f.height() - 1);
      expected += std::isfinite(f.depth_m(x, y)) ? 1 : 0;
    }
  CHECK(seeds.size() == expected);
  CHECK(expected < g.cell_count());  // the hole removed some
}

TEST_CASE("grid_sampling leaves textureless regions unseeded when the structure test is on", "[track]") {
  auto f = textured_frame();
  for (int y = 0; y < f.height(); ++y)
    for (int x = 50; x < f.width(); ++x) f.intensity(x, y) = 0.4f;  // flat right part
  grid_sampling s;
  const auto seeds = s.seed(f, cell_grid(f.width(), f.height(), 5));
  REQUIRE_FALSE(seeds.empty());
  for (const auto& p : seeds) CHECK(p.x() < 50 + 1);
  s.min_eigen_quality = 0;
  const auto all = s.seed(f, cell_grid(f.width(), f.height(), 5));
  CHECK(all.size() > seeds.size());
}

TEST_CASE("grid_sampling rejects a grid of the wrong size or stride and bad parameters", "[track]") {
  const auto f = textured_frame();
  grid_sampling s;
  CHECK_THROWS_AS(s.seed(f, cell_grid(f.width() + 1, f.height(), 5)), invalid_argument);
  CHECK_THROWS_AS(s.seed(f, cell_grid(f.width(), f.height(), 4)), invalid_argument);
  s.min_eigen_quality = -1;
  CHECK_THROWS_AS(s.seed(f, cell_grid(f.width(), f.height(), 5)), invalid_argument);
  s.min_eigen_quality = 0.001;
  s.stride_px = 0;
  CHECK_THROWS_AS(s.seed(f, cell_grid(f.width(), f.height(), 1)), invalid_argument);
}
