#include "kintraj/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "kintraj/io/file_storage.hpp"
#include "kintraj/io/flow_io.hpp"
#include "kintraj/io/frame_io.hpp"
#include "kintraj/io/trajectory_io.hpp"
#include "test_support.hpp"

using kintraj::testing_support::temp_dir;
namespace fs = std::filesystem;
namespace io = kintraj::io;

using kintraj::testing_support::slurp;
using kintraj::testing_support::write_text;
namespace {
std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  return v;
}
std::size_t entries(const fs::path& dir) { return names(dir).size(); }
std::size_t temporaries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& s : names(dir)) n += io::is_temporary_name(s);
  return n;
}
mode_t mode_of(const fs::path& p) {
  struct stat st{};
  REQUIRE(::lstat(p.c_str(), &st) == 0);
  return st.st_mode;
}
kintraj::scene_flow_field field(int w, int h, float v) {
  kintraj::scene_flow_field f(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.set(x, y, {v + x, v - y, v * 0.5f});
  return f;
}
/// Waits for a child started by fork; returns its wait status.
int wait_child(pid_t pid) {
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return st;
}
/// Runs `body` in a forked child that exits 0 when it returns and 99 when it throws.
pid_t fork_child(const std::function<void()>& body) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    try {
      body();
    } catch (...) {
      ::_exit(99);
    }
    ::_exit(0);
  }
  return pid;
}
}  // namespace

TEST_CASE("write_atomically gives a path-based writer a private folder beside the target", "[io]") {
  temp_dir tmp;
  io::write_atomically(tmp / "a.txt", [&](const fs::path& t) {
    CHECK(t.parent_path().parent_path() == tmp.path());
    CHECK(io::is_temporary_name(t.parent_path().filename().string()));
    CHECK((mode_of(t.parent_path()) & 0777) == 0700);
    CHECK_FALSE(fs::exists(tmp / "a.txt"));
    CHECK(t.extension() == ".txt");
    std::ofstream(t) << "done";
  });
  CHECK(slurp(tmp / "a.txt") == "done");
  CHECK(entries(tmp.path()) == 1);
}

TEST_CASE("a writer that throws leaves the old file and no temporary", "[io]") {
  temp_dir tmp;
  write_text(tmp / "a.txt", "old");
  CHECK_THROWS_AS(io::write_atomically(tmp / "a.txt",
                                       [](const fs::path& t) {
                                         std::ofstream(t) << "half";
                                         throw std::runtime_error("disk full");
                                       }),
                  std::runtime_error);
  {
    io::output_file out(tmp / "a.txt");
    out.write("half");
  }  // destroyed without commit
  CHECK(slurp(tmp / "a.txt") == "old");
  CHECK(entries(tmp.path()) == 1);
}

TEST_CASE("an output in a missing folder fails naming the file and leaves nothing", "[io]") {
  temp_dir tmp;
  const fs::path target = tmp / "no_dir" / "a.txt";
  CHECK_THROWS_WITH(io::check_output_path(target), Catch::Contains(target.string()) && Catch::Contains("does not exist"));
  CHECK_THROWS_AS(io::write_atomically(target, [](const fs::path&) {}), kintraj::file_error);
  CHECK_THROWS_WITH(io::write_file(target, "x"), Catch::Contains("does not exist"));
  CHECK(entries(tmp.path()) == 0);
}

TEST_CASE("check_output_path accepts a writable folder and rejects files and folders in the way", "[io]") {
  temp_dir tmp;
  CHECK_NOTHROW(io::check_output_path(tmp / "a.pfm"));
  write_text(tmp / "file", "x");
  CHECK_THROWS_WITH(io::check_output_path(tmp / "file" / "a.pfm"), Catch::Contains("is not a folder"));
  fs::create_directories(tmp / "dir");
  CHECK_THROWS_WITH(io::check_output_path(tmp / "dir"), Catch::Contains("is a folder"));
  CHECK_NOTHROW(io::check_output_path("relative_name_in_cwd.pfm"));
  CHECK_THROWS_WITH(io::check_output_path("-"), Catch::Contains("standard output is not available"));
  CHECK_NOTHROW(io::check_output_path("-", io::standard_output::allowed));
}

TEST_CASE("a temporary is hidden, unpredictable, private and never named like an output", "[io]") {
  temp_dir tmp;
  std::vector<std::string> seen;
  for (int i = 0; i < 3; ++i) {
    io::output_file out(tmp / "flow.pfm");
    out.write("PF");
    const auto n = names(tmp.path());
    REQUIRE(n.size() == 1);
    const std::string& t = n.front();
    CHECK(io::is_temporary_name(t));
    CHECK(t.rfind(".flow.pfm.kintraj-tmp-", 0) == 0);
    CHECK(fs::path(t).extension() != ".pfm");
    CHECK((mode_of(tmp / t) & 0777) == 0600);
    for (const auto& s : seen) CHECK(s != t);
    seen.push_back(t);
  }
  CHECK(entries(tmp.path()) == 0);
  CHECK_FALSE(io::is_temporary_name("flow.pfm"));
  CHECK_FALSE(io::is_temporary_name(".hidden.pfm"));
}

TEST_CASE("links planted at the temporary names of a sticky folder are never followed", "[io]") {
  // The attack of issue 20: in a world-writable sticky folder, links at every name the old
  // scheme (.<stem>.tmp<pid>_<counter><ext>) would use, and at random names of the new one,
  // all pointing at files elsewhere.  No file outside the target may change.
  temp_dir tmp;
  const fs::path shared = tmp / "shared", elsewhere = tmp / "elsewhere";
  fs::create_directories(shared);
  fs::create_directories(elsewhere);
  REQUIRE(::chmod(shared.c_str(), 01777) == 0);
  std::vector<fs::path> victims;
  std::mt19937 rng(20);
  auto plant = [&](const std::string& name) {
    const fs::path v = elsewhere / ("victim" + std::to_string(victims.size()));
    write_text(v, "precious " + std::to_string(victims.size()));
    victims.push_back(v);
    fs::create_symlink(v, shared / name);
  };
  const std::string pid = std::to_string(::getpid());
  for (const std::string stem : {"flow", "of", "panel", "tracks", "model", "report"})
    for (const std::string ext : {".pfm", ".flo", ".png", ".csv", ".yml", ".json"})
      for (int k = 0; k < 8; ++k) plant("." + stem + ".tmp" + pid + "_" + std::to_string(k) + ext);
  for (int k = 0; k < 8; ++k) plant(".flow.pfm.kintraj-tmp-" + io::detail::random_hex());
  std::vector<std::string> before;
  for (const auto& v : victims) before.push_back(slurp(v));

  io::write_pfm(shared / "flow.pfm", field(6, 5, 1));
  io::write_flo(shared / "of.flo", kintraj::optical_flow_field{kintraj::image<float>(4, 3, 1.f), kintraj::image<float>(4, 3, 2.f)});
  io::write_image_file(shared / "panel.png", cv::Mat(4, 5, CV_8UC3, cv::Scalar(1, 2, 3)));
  io::write_trajectories(shared / "tracks.csv", {});
  io::write_file_storage(shared / "model.yml", [](cv::FileStorage& f) { f << "kintraj_model" << 1; });
  io::write_file(shared / "report.json", "{}\n");
  io::write_atomically(shared / "video.avi", [](const fs::path& t) { write_text(t, "video"); });

  for (std::size_t i = 0; i < victims.size(); ++i) CHECK(slurp(victims[i]) == before[i]);
  for (const char* out : {"flow.pfm", "of.flo", "panel.png", "tracks.csv", "model.yml", "report.json", "video.avi"}) {
    CHECK(S_ISREG(mode_of(shared / out)));
    CHECK(fs::file_size(shared / out) > 0);
  }
  CHECK(io::read_pfm(shared / "flow.pfm").width() == 6);
  CHECK(entries(shared) == victims.size() + 7);  // the planted links and the outputs, nothing else
}

TEST_CASE("a link or file another user planted at the output name of a sticky folder is refused", "[io]") {
  if (::geteuid() != 0) {
    WARN("SKIPPED: needs root to give a link another owner");
    return;
  }
  temp_dir tmp;
  const fs::path shared = tmp / "shared";
  fs::create_directories(shared);
  REQUIRE(::chmod(shared.c_str(), 01777) == 0);
  write_text(tmp / "victim", "precious");
  fs::create_symlink(tmp / "victim", shared / "flow.pfm");
  REQUIRE(::lchown((shared / "flow.pfm").c_str(), 12345, 12345) == 0);
  CHECK_THROWS_WITH(io::check_output_path(shared / "flow.pfm"), Catch::Contains("protected_symlinks"));
  CHECK_THROWS_WITH(io::write_pfm(shared / "flow.pfm", field(3, 3, 1)), Catch::Contains("owned by another user"));
  CHECK(slurp(tmp / "victim") == "precious");
  // A file or FIFO another user put at the output name is refused too (it would receive, or
  // keep the ownership of, our output).
  write_text(shared / "tracks.csv", "theirs");
  REQUIRE(::chown((shared / "tracks.csv").c_str(), 12345, 12345) == 0);
  REQUIRE(::mkfifo((shared / "flow.flo").c_str(), 0666) == 0);
  REQUIRE(::chown((shared / "flow.flo").c_str(), 12345, 12345) == 0);
  CHECK_THROWS_WITH(io::write_file(shared / "tracks.csv", "ours"), Catch::Contains("belongs to another user"));
  CHECK_THROWS_WITH(io::check_output_path(shared / "flow.flo"), Catch::Contains("protected_fifos"));
  CHECK(slurp(shared / "tracks.csv") == "theirs");
  // Our own files there are rewritten as usual.
  write_text(shared / "mine.csv", "old");
  CHECK_NOTHROW(io::write_file(shared / "mine.csv", "new"));
  CHECK(slurp(shared / "mine.csv") == "new");
}

TEST_CASE("a character device target is written in place and its errors are reported", "[io]") {
  // Never the real /dev: our own nodes, with the numbers of /dev/full (1:7) and /dev/null (1:3).
  temp_dir tmp;
  const fs::path full = tmp / "full", null = tmp / "null.png";
  if (::mknod(full.c_str(), S_IFCHR | 0666, ::makedev(1, 7)) != 0 || ::mknod(null.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0) {
    WARN("SKIPPED: cannot create device nodes here (mknod: " << std::strerror(errno) << ")");
    return;
  }
  CHECK_NOTHROW(io::check_output_path(full));
  CHECK_THROWS_WITH(io::write_pfm(full, field(64, 64, 1)),
                    Catch::Contains(full.string()) && Catch::Contains("write failed (disk full?)") &&
                        Catch::Contains("No space left on device"));
  CHECK_THROWS_WITH(io::write_atomically(full, [](const fs::path& t) { write_text(t, "video"); }),
                    Catch::Contains("No space left on device"));
  CHECK_NOTHROW(io::write_pfm(null, field(64, 64, 1)));
  CHECK_NOTHROW(io::write_image_file(null, cv::Mat(4, 4, CV_8UC1, cv::Scalar(7))));
  for (const auto& p : {full, null}) {
    struct stat st{};
    REQUIRE(::lstat(p.c_str(), &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
    CHECK(::major(st.st_rdev) == 1);
  }
  CHECK(entries(tmp.path()) == 2);  // no temporary beside the devices
  REQUIRE(::mknod((tmp / "blk").c_str(), S_IFBLK | 0600, ::makedev(7, 200)) == 0);
  CHECK_THROWS_WITH(io::write_file(tmp / "blk", "x"), Catch::Contains("is a block device"));
}

TEST_CASE("a FIFO target is written in place for its reader", "[io]") {
  temp_dir tmp;
  const fs::path fifo = tmp / "pipe.pfm";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto f = field(7, 4, 2);
  io::write_pfm(tmp / "ref.pfm", f);
  std::string received;
  std::thread reader([&] {
    std::ifstream in(fifo, std::ios::binary);
    received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  });
  io::write_pfm(fifo, f);
  reader.join();
  CHECK(received == slurp(tmp / "ref.pfm"));
  CHECK(S_ISFIFO(mode_of(fifo)));
  CHECK(entries(tmp.path()) == 2);
}

TEST_CASE("a symlinked target keeps the link and replaces the file it names", "[io]") {
  temp_dir tmp;
  fs::create_directories(tmp / "real");
  fs::create_directories(tmp / "links");
  write_text(tmp / "real" / "flow.pfm", "old");
  REQUIRE(::chmod((tmp / "real" / "flow.pfm").c_str(), 0640) == 0);
  fs::create_symlink("../real/flow.pfm", tmp / "links" / "hop.pfm");  // relative
  fs::create_symlink(tmp / "links" / "hop.pfm", tmp / "links" / "flow.pfm");  // a chain of two
  io::write_pfm(tmp / "links" / "flow.pfm", field(5, 5, 3));
  CHECK(fs::is_symlink(tmp / "links" / "flow.pfm"));
  CHECK(fs::read_symlink(tmp / "links" / "flow.pfm") == tmp / "links" / "hop.pfm");
  CHECK(fs::is_symlink(tmp / "links" / "hop.pfm"));
  CHECK(io::read_pfm(tmp / "real" / "flow.pfm").width() == 5);
  CHECK((mode_of(tmp / "real" / "flow.pfm") & 07777) == 0640);
  CHECK(entries(tmp / "real") == 1);
  CHECK(entries(tmp / "links") == 2);
  // A dangling link: the file is created where it points.
  fs::create_symlink("new.csv", tmp / "links" / "dangling.csv");
  io::write_file(tmp / "links" / "dangling.csv", "a,b\n");
  CHECK(slurp(tmp / "links" / "new.csv") == "a,b\n");
  CHECK(fs::is_symlink(tmp / "links" / "dangling.csv"));
}

TEST_CASE("dash writes the streaming formats to standard output and is refused for images", "[io]") {
  temp_dir tmp;
  const auto f = field(9, 6, 4);
  io::write_pfm(tmp / "ref.pfm", f);
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = fork_child([&] {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    io::write_pfm("-", f);
    io::write_file("/dev/stdout", "END");
  });
  ::close(fds[1]);
  std::string got;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  const int st = wait_child(pid);
  CHECK(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
  CHECK(got == slurp(tmp / "ref.pfm") + "END");
  CHECK_FALSE(fs::exists("-"));
  CHECK_THROWS_WITH(io::write_image_file("-", cv::Mat(2, 2, CV_8UC1)), Catch::Contains("standard output is not available"));
  CHECK_THROWS_WITH(io::write_file_storage("-", [](cv::FileStorage&) {}), Catch::Contains("standard output is not available"));
  CHECK_THROWS_WITH(io::write_atomically("-", [](const fs::path&) {}), Catch::Contains("standard output is not available"));
}

TEST_CASE("an output that is an input of the run is refused", "[io]") {
  temp_dir tmp;
  write_text(tmp / "rgb1.png", "input");
  fs::create_symlink(tmp / "rgb1.png", tmp / "alias.png");
  fs::create_hard_link(tmp / "rgb1.png", tmp / "hard.png");
  const std::vector<fs::path> inputs = {tmp / "depth1.png", tmp / "rgb1.png"};
  for (const auto& out : {tmp / "rgb1.png", tmp / "alias.png", tmp / "hard.png"})
    CHECK_THROWS_WITH(io::refuse_output_equal_to_inputs({out}, inputs),
                      Catch::StartsWith(out.string()) && Catch::Contains("same file as the input") && Catch::Contains("rgb1.png"));
  CHECK_NOTHROW(io::refuse_output_equal_to_inputs({tmp / "flow.pfm", {}}, inputs));
  write_text(tmp / "flow.pfm", "old result");
  CHECK_NOTHROW(io::refuse_output_equal_to_inputs({tmp / "flow.pfm"}, inputs));
  CHECK_THROWS_WITH(io::refuse_output_equal_to_inputs({tmp / "flow.pfm", tmp / "flow.pfm"}, inputs),
                    Catch::Contains("same file as the output"));
  CHECK_THROWS_WITH(io::refuse_output_equal_to_inputs({"-", "-"}, {}), Catch::Contains("same file as the output"));
  CHECK(slurp(tmp / "rgb1.png") == "input");
}

TEST_CASE("a rewritten file keeps its mode and owner, a new one gets the umask default", "[io]") {
  temp_dir tmp;
  write_text(tmp / "a.csv", "old");
  REQUIRE(::chmod((tmp / "a.csv").c_str(), 0640) == 0);
  io::write_file(tmp / "a.csv", "new");
  CHECK((mode_of(tmp / "a.csv") & 07777) == 0640);
  const mode_t old_mask = ::umask(027);
  io::write_file(tmp / "b.csv", "new");
  ::umask(old_mask);
  CHECK((mode_of(tmp / "b.csv") & 07777) == 0640);
  if (::geteuid() == 0) {
    REQUIRE(::chown((tmp / "a.csv").c_str(), 12345, 12346) == 0);
    io::write_file(tmp / "a.csv", "newer");
    struct stat st{};
    REQUIRE(::stat((tmp / "a.csv").c_str(), &st) == 0);
    CHECK(st.st_uid == 12345u);
    CHECK(st.st_gid == 12346u);
    CHECK((st.st_mode & 07777) == 0640);
  }
  CHECK(slurp(tmp / "a.csv") == (::geteuid() == 0 ? "newer" : "new"));
}

TEST_CASE("SIGINT and SIGTERM during a write remove the temporaries and exit 130 and 143", "[io]") {
  for (const int sig : {SIGINT, SIGTERM}) {
    for (const bool path_based : {false, true}) {
      temp_dir tmp;
      write_text(tmp / "flow.pfm", "old");
      int ready[2];
      REQUIRE(::pipe(ready) == 0);
      const pid_t pid = fork_child([&] {
        ::close(ready[0]);
        io::remove_temporaries_on_signals();
        auto wait_forever = [&] {
          if (::write(ready[1], "r", 1) != 1) ::_exit(98);
          for (;;) ::pause();
        };
        if (path_based) {
          io::write_atomically(tmp / "flow.pfm", [&](const fs::path& t) {
            write_text(t, "half");
            wait_forever();
          });
        } else {
          io::output_file out(tmp / "flow.pfm");
          out.write("PF\nhalf");
          wait_forever();
        }
      });
      ::close(ready[1]);
      char c = 0;
      REQUIRE(::read(ready[0], &c, 1) == 1);
      ::close(ready[0]);
      CHECK(temporaries(tmp.path()) == (path_based ? 2u : 1u));  // write_atomically: the output's and the private folder
      ::kill(pid, sig);
      const int st = wait_child(pid);
      REQUIRE(WIFEXITED(st));
      CHECK(WEXITSTATUS(st) == 128 + sig);
      CHECK(names(tmp.path()) == std::vector<std::string>{"flow.pfm"});
      CHECK(slurp(tmp / "flow.pfm") == "old");
    }
  }
}

TEST_CASE("SIGKILL in the middle leaves the old or the new complete file, for every output kind", "[io]") {
  // A child rewrites the target in a loop, alternating two versions of different sizes; it is
  // killed at seeded random moments; the target must then be one of the two, byte for byte.
  struct kind {
    const char* name;
    std::function<void(const fs::path&, int)> write;  // version 0 or 1
  };
  const std::vector<kind> kinds = {
      {"flow.pfm", [](const fs::path& p, int v) { io::write_pfm(p, field(v ? 160 : 120, v ? 120 : 90, float(v))); }},
      {"flow.flo",
       [](const fs::path& p, int v) {
         const int w = v ? 200 : 150;
         io::write_flo(p, {kintraj::image<float>(w, w, 1.f + v), kintraj::image<float>(w, w, 2.f)});
       }},
      {"panel.png",
       [](const fs::path& p, int v) {
         cv::Mat m(v ? 300 : 200, 300, CV_8UC3);
         std::mt19937 bytes(static_cast<unsigned>(v));
         for (auto it = m.begin<cv::Vec3b>(); it != m.end<cv::Vec3b>(); ++it)
           *it = cv::Vec3b(static_cast<uchar>(bytes()), static_cast<uchar>(bytes()), static_cast<uchar>(bytes()));
         io::write_image_file(p, m);
       }},
      {"tracks.csv",
       [](const fs::path& p, int v) {
         kintraj::trajectory t;
         for (int i = 0; i < (v ? 4000 : 2500); ++i) t.points.emplace_back(0.1 * i, 0.2, 1.5 + v);
         io::write_trajectories(p, {t});
       }},
      {"model.yml",
       [](const fs::path& p, int v) {
         io::write_file_storage(p, [&](cv::FileStorage& f) {
           f << "kintraj_model" << 1 << "words" << cv::Mat(v ? 80 : 60, 64, CV_64F, cv::Scalar(0.125 + v));
         });
       }},
      {"report.json",
       [](const fs::path& p, int v) {
         std::string s = "{\"accuracy\": [";
         for (int i = 0; i < (v ? 60000 : 40000); ++i) s += (i ? ", " : "") + std::to_string(i % 97);
         io::write_file(p, s + "]}\n");
       }},
  };
  std::mt19937 rng(20261218);
  for (const auto& k : kinds) {
    temp_dir tmp;
    const fs::path target = tmp / k.name;
    std::string version[2];
    for (int v = 0; v < 2; ++v) {
      const fs::path ref = tmp / ("ref" + std::to_string(v) + fs::path(k.name).extension().string());
      k.write(ref, v);
      version[v] = slurp(ref);
      fs::remove(ref);
    }
    REQUIRE(version[0] != version[1]);
    k.write(target, 0);
    int old_or_new = 0;
    for (int kill = 0; kill < 12; ++kill) {
      const pid_t pid = fork_child([&] {
        for (int i = 1;; ++i) k.write(target, i % 2);
      });
      std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(500, 30000)(rng)));
      ::kill(pid, SIGKILL);
      const int st = wait_child(pid);
      CHECK(WIFSIGNALED(st));
      const std::string now = slurp(target);
      INFO(k.name << " after kill " << kill << ": " << now.size() << " bytes");
      CHECK((now == version[0] || now == version[1]));
      old_or_new += now == version[0] || now == version[1];
    }
    CHECK(old_or_new == 12);
    for (const auto& n : names(tmp.path()))  // what a SIGKILL leaves: only temporaries, recognisable as such
      if (n != k.name) CHECK(io::is_temporary_name(n));
  }
}
