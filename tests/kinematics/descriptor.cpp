#include "kintraj/kinematics/descriptor.hpp"

#include <catch2/catch.hpp>

#include "kinematics/shapes.hpp"

using namespace kintraj::kinematics;
using namespace kintraj::testing_support;

TEST_CASE("the paper descriptor has 8 finite entries and ignores rigid motion", "[kinematics]") {
  const auto f = make_paper_descriptor();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto w = wiggle(seed, 90);
    const Eigen::VectorXd a = f(w), b = f(rigidly_moved(w, seed + 100));
    REQUIRE(a.size() == 8);
    CHECK(a.allFinite());
    CHECK((a - b).cwiseAbs().maxCoeff() < 1e-7);
  }
}

TEST_CASE("the descriptor puts each feature's statistics in its documented slot", "[kinematics]") {
  const auto f = make_paper_descriptor({30, 0.0, 0.002, 0.0, 1e-6, false});
  const auto h = helix(0.1, 0.03, 0.0005, 3000);
  const Eigen::VectorXd d = f(h);
  CHECK(d(0) == Approx(30 * 0.0005).epsilon(1e-3));  // speed: one arc step per frame
  CHECK(d(1) == Approx(0).margin(1e-6));
  CHECK(d(4) == Approx(0.1 / (0.01 + 0.0009)).epsilon(1e-3));
  CHECK(d(6) == Approx(0.03 / (0.01 + 0.0009)).epsilon(5e-3));
  CHECK(d(7) == Approx(0).margin(0.05));
}

TEST_CASE("windows cut a trajectory into overlapping pieces and descriptor rows follow them", "[kinematics]") {
  const auto w = wiggle(3, 50);
  const auto parts = split_windows(w, 15, 5);
  REQUIRE(parts.size() == 8);  // starts 0, 5, ..., 35
  CHECK(parts[1].start_frame == w.start_frame + 5);
  CHECK(parts[1].points.front() == w.points[5]);
  CHECK(split_windows(w, 0, 1).size() == 1);
  CHECK(split_windows(w, 100, 1).front().size() == 50);
  CHECK_THROWS_AS(split_windows(w, 10, 0), kintraj::invalid_argument);
  kintraj::trajectory tiny;
  tiny.points = {{0, 0, 1}, {0, 0, 1.1}};
  const auto X = descriptor_matrix(make_paper_descriptor(), {w, tiny, wiggle(4, 30)}, 15, 5);
  CHECK(X.rows() == 8 + 4);
  CHECK(X.cols() == 8);
}

TEST_CASE("a temporal pyramid puts each window in the cell of its centre frame", "[kinematics]") {
  const auto f = make_paper_descriptor();
  std::vector<kintraj::trajectory> ts{wiggle(1, 61), wiggle(2, 61)};
  ts[0].start_frame = ts[1].start_frame = 100;
  const auto cells = pyramid_descriptor_matrices(f, ts, 15, 5, 2);
  REQUIRE(cells.size() == 3);
  const Eigen::MatrixXd whole = descriptor_matrix(f, ts, 15, 5);
  CHECK(cells[0].rows() == whole.rows());
  CHECK((cells[0] - whole).cwiseAbs().maxCoeff() == 0);
  // Window starts 0, 5, ..., 45 (10 per track); centres start + 7 fall before frame 30.5
  // of the 61-frame span for starts 0-20 (5 windows), after it for 25-45 (5 windows).
  CHECK(cells[1].rows() == 10);
  CHECK(cells[2].rows() == 10);
  CHECK((cells[1].row(0) - whole.row(0)).cwiseAbs().maxCoeff() == 0);
  CHECK((cells[2].row(0) - whole.row(5)).cwiseAbs().maxCoeff() == 0);
  const auto one = pyramid_descriptor_matrices(f, ts, 15, 5, 1);
  REQUIRE(one.size() == 1);
  CHECK(one[0].rows() == whole.rows());
  CHECK(pyramid_descriptor_matrices(f, ts, 15, 5, 3).size() == 7);
  CHECK_THROWS_AS(pyramid_descriptor_matrices(f, ts, 15, 5, 0), kintraj::invalid_argument);
}
