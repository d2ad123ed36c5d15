#include "kintraj/io/npy.hpp"

#include <cstring>
#include <random>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::slurp;
using kintraj::testing_support::temp_dir;
using kintraj::testing_support::write_text;
using Catch::Contains;

TEST_CASE(".npy files round trip 2-D float64 arrays with a 64-byte aligned header", "[io]") {
  temp_dir tmp;
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  for (const auto& [r, c] : {std::pair{5, 9}, std::pair{0, 9}, std::pair{1, 1}, std::pair{37, 3}}) {
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
    const auto p = tmp / "a.npy";
    kintraj::io::write_npy(p, m);
    const std::string bytes = slurp(p);
    REQUIRE(bytes.size() > 10);
    CHECK(bytes.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
    const std::size_t header = static_cast<unsigned char>(bytes[8]) | static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8;
    CHECK((10 + header) % 64 == 0);
    CHECK(bytes[9 + header] == '\n');
    CHECK(bytes.size() == 10 + header + static_cast<std::size_t>(r * c) * 8);
    const auto back = kintraj::io::read_npy(p);
    REQUIRE(back.rows() == r);
    REQUIRE(back.cols() == c);
    CHECK(back == m);
  }
}

TEST_CASE(".npy data is row-major (C order), as numpy.load expects it", "[io]") {
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  const std::string bytes = kintraj::io::encode_npy(m);
  const std::size_t data = bytes.size() - 6 * 8;
  double second = 0, fourth = 0;
  std::memcpy(&second, bytes.data() + data + 8, 8);
  std::memcpy(&fourth, bytes.data() + data + 24, 8);
  CHECK(second == 2);  // (0, 1)
  CHECK(fourth == 4);  // (1, 0)
  CHECK(bytes.find("'shape': (2, 3)") != std::string::npos);
}

TEST_CASE("malformed .npy files fail naming the file and the problem", "[io]") {
  temp_dir tmp;
  const auto p = tmp / "bad.npy";
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  const std::string good = kintraj::io::encode_npy(m);
  CHECK_THROWS_WITH(kintraj::io::read_npy(tmp / "none.npy"), Contains("none.npy") && Contains("not found"));
  write_text(p, "PK\x03\x04 not npy");
  CHECK_THROWS_WITH(kintraj::io::read_npy(p), Contains("bad.npy") && Contains("magic"));
  write_text(p, good.substr(0, good.size() - 3));
  CHECK_THROWS_WITH(kintraj::io::read_npy(p), Contains("bad.npy") && Contains("bytes"));
  std::string f4 = good;
  f4.replace(f4.find("<f8"), 3, "<f4");
  write_text(p, f4);
  CHECK_THROWS_WITH(kintraj::io::read_npy(p), Contains("float64"));
  std::string fortran = good;
  fortran.replace(fortran.find("False"), 5, "True ");
  write_text(p, fortran);
  CHECK_THROWS_WITH(kintraj::io::read_npy(p), Contains("order"));
  std::string huge = good;
  huge.replace(huge.find("(2, 2)"), 6, "(999999999999, 999999999999)");
  huge[8] = static_cast<char>(huge[8] + 22);  // the header grew by 22 characters
  write_text(p, huge);
  CHECK_THROWS_AS(kintraj::io::read_npy(p), kintraj::file_error);  // refused, nothing allocated
  std::string three = good;
  three.replace(three.find("(2, 2)"), 6, "(2, 2, 1)");
  write_text(p, three);
  CHECK_THROWS_WITH(kintraj::io::read_npy(p), Contains("2-D"));
}
