#include "kintraj/io/atomic_file.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "test_support.hpp"

using kintraj::testing_support::temp_dir;
namespace fs = std::filesystem;

using kintraj::testing_support::slurp;
namespace {
std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++n;
  return n;
}
}  // namespace

TEST_CASE("write_atomically publishes the finished file under its name", "[io]") {
  temp_dir tmp;
  kintraj::io::write_atomically(tmp / "a.txt", [&](const fs::path& t) {
    CHECK(t.parent_path() == tmp.path());
    CHECK_FALSE(fs::exists(tmp / "a.txt"));
    CHECK(t.extension() == ".txt");
    CHECK(t.filename().string().front() == '.');
    std::ofstream(t) << "done";
  });
  CHECK(slurp(tmp / "a.txt") == "done");
  CHECK(entries(tmp.path()) == 1);
}

TEST_CASE("a writer that throws leaves the old file and no temporary", "[io]") {
  temp_dir tmp;
  std::ofstream(tmp / "a.txt") << "old";
  CHECK_THROWS_AS(kintraj::io::write_atomically(tmp / "a.txt",
                                                [](const fs::path& t) {
                                                  std::ofstream(t) << "half";
                                                  throw std::runtime_error("disk full");
                                                }),
                  std::runtime_error);
  CHECK(slurp(tmp / "a.txt") == "old");
  CHECK(entries(tmp.path()) == 1);
}

TEST_CASE("an output in a missing folder fails naming the file and leaves nothing", "[io]") {
  temp_dir tmp;
  const fs::path target = tmp / "no_dir" / "a.txt";
  CHECK_THROWS_WITH(kintraj::io::check_output_path(target),
                    Catch::Contains(target.string()) && Catch::Contains("does not exist"));
  CHECK_THROWS_AS(kintraj::io::write_atomically(target, [](const fs::path& t) {
                    std::ofstream out(t);
                    if (!out) throw kintraj::file_error(t, "cannot open for writing");
                  }),
                  kintraj::file_error);
  CHECK(entries(tmp.path()) == 0);
}

TEST_CASE("check_output_path accepts a writable folder and rejects files and folders in the way", "[io]") {
  temp_dir tmp;
  CHECK_NOTHROW(kintraj::io::check_output_path(tmp / "a.pfm"));
  std::ofstream(tmp / "file") << "x";
  CHECK_THROWS_WITH(kintraj::io::check_output_path(tmp / "file" / "a.pfm"), Catch::Contains("is not a folder"));
  fs::create_directories(tmp / "dir");
  CHECK_THROWS_WITH(kintraj::io::check_output_path(tmp / "dir"), Catch::Contains("is a folder"));
  CHECK_NOTHROW(kintraj::io::check_output_path("relative_name_in_cwd.pfm"));
}
