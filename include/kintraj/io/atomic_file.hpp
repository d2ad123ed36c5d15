#ifndef KINTRAJ_IO_ATOMIC_FILE_HPP
#define KINTRAJ_IO_ATOMIC_FILE_HPP

/// \file
/// The one output layer of kintraj: every file the library and the programs write goes
/// through `output_file` (directly, or through `write_file` / `write_atomically`).
///
/// Guarantees (threat model and tests: docs/reliability.md, "Safe outputs"):
///  - A regular target (or a new one) is written to a temporary created beside it with
///    `open(O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600)` under an unpredictable name
///    (`.<name>.kintraj-tmp-<16 hex digits from getrandom>`, retried on EEXIST), so a link or
///    file planted by another user is never followed nor overwritten.  On `commit` the
///    temporary gets the old file's owner and mode (or 0666 & ~umask for a new file), is
///    `fsync`ed, renamed onto the target, and the folder is `fsync`ed: after a crash or a
///    SIGKILL the target is the old complete file or the new complete file.
///  - A target that is a symbolic link is resolved (the whole chain) and the real file is
///    replaced in its own folder; the link stays.  In a world-writable sticky folder, a link,
///    file, FIFO or device owned by another user (neither us nor the folder's owner) is
///    refused, as Linux's fs.protected_symlinks, protected_regular and protected_fifos do.
///  - A target that exists and is a character device, a FIFO or a socket is written in place
///    (opened without O_CREAT or O_TRUNC, no temporary), and every write error is reported
///    with the path and strerror (so `/dev/full` fails with "No space left on device").
///    Block devices are refused.
///  - `-` (and `/dev/stdout`, `/dev/fd/1`, `/proc/self/fd/1`) is standard output.
///  - Temporaries are hidden, carry `.kintraj-tmp-` and no extension, so no reader takes a
///    leftover for a result (`is_temporary_name`).  Each live temporary is recorded in a
///    fixed process-wide table before it is created; `remove_temporaries_on_signals()`,
///    called by the programs at the start of `main`, installs SIGINT, SIGTERM and SIGHUP
///    handlers that unlink them and `_exit(128 + signal)`.  The library never installs
///    handlers by itself: a process embedding kintraj keeps its own signal policy.

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include "kintraj/core/error.hpp"

namespace kintraj::io {

/// Whether an output may be standard output (`-`): only formats that stream.
enum class standard_output { refused, allowed };

/// True for the file names kintraj gives its temporaries (`.<name>.kintraj-tmp-<hex>` and
/// the private folders `.<name>.kintraj-tmp-<hex>.d`); readers that list folders skip them.
inline bool is_temporary_name(std::string_view filename) noexcept {
  return filename.starts_with('.') && filename.find(".kintraj-tmp-") != std::string_view::npos;
}

/// True when `path` names standard output: `-`, `/dev/stdout`, `/dev/fd/1`, `/proc/self/fd/1`.
inline bool is_standard_output(const std::filesystem::path& path) noexcept {
  const std::string& s = path.native();
  return s == "-" || s == "/dev/stdout" || s == "/dev/fd/1" || s == "/proc/self/fd/1";
}

namespace detail {

// ------------------------------------------------------------ live temporaries (signals)

/// Most temporaries alive at once that the signal handlers can remove; a temporary beyond
/// that is still written safely but is not removed on a signal (kintraj keeps a handful).
inline constexpr std::size_t max_live_temporaries = 64;

/// One slot of the table read by the signal handlers.  state: 0 free, 1 being filled,
/// 2 live, 3 being removed by a handler.  `file` is unlinked, then `folder` (if set) rmdir'ed.
struct live_temporary {
  std::atomic<int> state{0};
  char file[PATH_MAX];
  char folder[PATH_MAX];
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handlers need lock-free atomics");

inline live_temporary live_temporaries[max_live_temporaries];

/// Records a temporary before it is created; returns its slot, or -1 when the table is full
/// or a path is too long.
inline int register_temporary(const std::string& file, const std::string& folder = {}) noexcept {
  if (file.size() >= PATH_MAX || folder.size() >= PATH_MAX) return -1;
  for (std::size_t i = 0; i < max_live_temporaries; ++i) {
    int expected = 0;
    if (!live_temporaries[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;
    std::memcpy(live_temporaries[i].file, file.c_str(), file.size() + 1);
    std::memcpy(live_temporaries[i].folder, folder.c_str(), folder.size() + 1);
    live_temporaries[i].state.store(2, std::memory_order_release);
    return static_cast<int>(i);
  }
  return -1;
}

/// Frees a slot (after the temporary was renamed or removed).  A slot a handler is removing
/// stays taken: the handler ends the process.
inline void unregister_temporary(int slot) noexcept {
  if (slot < 0) return;
  int expected = 2;
  live_temporaries[slot].state.compare_exchange_strong(expected, 0, std::memory_order_acq_rel);
}

/// Async-signal-safe: unlinks every live temporary (unlink and rmdir only).
inline void remove_live_temporaries() noexcept {
  for (auto& t : live_temporaries) {
    int expected = 2;
    if (!t.state.compare_exchange_strong(expected, 3, std::memory_order_acq_rel)) continue;
    ::unlink(t.file);
    if (t.folder[0] != '\0') ::rmdir(t.folder);
  }
}

inline void on_termination_signal(int sig) {
  remove_live_temporaries();
  ::_exit(128 + sig);
}

// ------------------------------------------------------------ names and targets

/// 16 hex digits from getrandom(2) (std::random_device if it fails).
inline std::string random_hex() {
  unsigned char b[8];
  if (::getrandom(b, sizeof b, 0) != static_cast<ssize_t>(sizeof b)) {
    std::random_device rd;
    for (auto& c : b) c = static_cast<unsigned char>(rd());
  }
  static constexpr char digits[] = "0123456789abcdef";
  std::string s;
  for (unsigned char c : b) {
    s.push_back(digits[c >> 4]);
    s.push_back(digits[c & 15]);
  }
  return s;
}

/// A temporary's name for the output `name` (at most 255 bytes, as NAME_MAX allows).
inline std::string temporary_name(const std::string& name) {
  return "." + name.substr(0, 200) + ".kintraj-tmp-" + random_hex();
}

inline std::string errno_text(int e) { return std::strerror(e); }

/// The process's umask, read without changing it (Linux /proc/self/status; 022 if absent).
inline mode_t current_umask() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Umask:", 0) == 0) return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
  return 022;
}

/// Where an output goes, after symbolic links are resolved.
struct output_target {
  enum class kind { standard_output, special, regular };
  kind what = kind::regular;
  std::filesystem::path real;  ///< the file written (links resolved); empty for standard output
  bool exists = false;         ///< a regular file is there now (its owner and mode are kept)
  struct stat old{};           ///< its status when `exists`
};

/// Resolves `path` as an output.  Throws `file_error` naming `path` for: a folder, a block
/// device, a link loop, a link or an existing file owned by another user in a world-writable
/// sticky folder, a missing or unwritable folder; `-` is refused unless `dash` allows it.
inline output_target resolve_output(const std::filesystem::path& path, standard_output dash) {
  namespace fs = std::filesystem;
  output_target t;
  if (path.empty()) throw file_error(path, "empty output file name");
  if (is_standard_output(path)) {
    if (dash == standard_output::refused)
      throw file_error(path, "standard output is not available for this output (its format does not stream or is "
                             "chosen by the file's extension); give a file name");
    t.what = output_target::kind::standard_output;
    return t;
  }
  fs::path p = path;
  for (int hops = 0;; ++hops) {
    if (hops > 40) throw file_error(path, "too many levels of symbolic links");
    struct stat st{};
    if (::lstat(p.c_str(), &st) != 0) {
      if (errno != ENOENT && errno != ENOTDIR) throw file_error(path, "cannot examine '" + p.string() + "': " + errno_text(errno));
      break;  // a new file (a missing folder is reported below)
    }
    if (S_ISLNK(st.st_mode)) {
      const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
      struct stat ds{};
      if (::stat(dir.c_str(), &ds) == 0 && (ds.st_mode & S_ISVTX) && (ds.st_mode & S_IWOTH) &&
          st.st_uid != ::geteuid() && st.st_uid != ds.st_uid)
        throw file_error(path, "'" + p.string() + "' is a symbolic link owned by another user in a world-writable "
                               "sticky folder; refusing to follow it (as Linux's fs.protected_symlinks does)");
      std::vector<char> buf(PATH_MAX + 1);
      const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size() - 1);
      if (n < 0) throw file_error(path, "cannot read the symbolic link '" + p.string() + "': " + errno_text(errno));
      const fs::path to(std::string(buf.data(), static_cast<std::size_t>(n)));
      p = to.is_absolute() ? to : dir / to;
      continue;
    }
    if (S_ISDIR(st.st_mode)) throw file_error(path, "is a folder, expected a file name");
    {
      const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
      struct stat ds{};
      if (::stat(dir.c_str(), &ds) == 0 && (ds.st_mode & S_ISVTX) && (ds.st_mode & S_IWOTH) &&
          st.st_uid != ::geteuid() && st.st_uid != ds.st_uid)
        throw file_error(path, "'" + p.string() + "' belongs to another user in a world-writable sticky folder; "
                               "refusing to write it (as Linux's fs.protected_regular and protected_fifos do)");
    }
    if (S_ISBLK(st.st_mode))
      throw file_error(path, "is a block device; kintraj writes regular files, character devices, FIFOs and standard output");
    if (!S_ISREG(st.st_mode)) {
      t.what = output_target::kind::special;
      t.real = p;
      return t;
    }
    t.exists = true;
    t.old = st;
    break;
  }
  t.real = p;
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw file_error(path, "output folder '" + dir.string() + "' does not exist");
  if (!fs::is_directory(dir, ec)) throw file_error(path, "'" + dir.string() + "' is not a folder");
  if (::access(dir.c_str(), W_OK) != 0) throw file_error(path, "output folder '" + dir.string() + "' is not writable");
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") throw file_error(path, "is a folder, expected a file name");
  return t;
}

}  // namespace detail

/// One output being written.  Opening creates the temporary (or opens the device, FIFO or
/// standard output); `write` appends bytes; `commit` publishes the file.  An output
/// destroyed without `commit` removes its temporary and leaves the target as it was (a
/// device or FIFO has already received what was written).  Not copyable; one thread at a
/// time.  Every error throws `file_error` naming the output's path as given.
class output_file {
 public:
  /// Opens `path` for writing (see the file comment for the rules); `dash` says whether
  /// `-` (standard output) is acceptable for this output's format.
  explicit output_file(const std::filesystem::path& path, standard_output dash = standard_output::allowed)
      : path_(path), target_(detail::resolve_output(path, dash)) {
    using kind = detail::output_target::kind;
    if (target_.what == kind::standard_output) {
      fd_ = STDOUT_FILENO;
      return;
    }
    if (target_.what == kind::special) {
      fd_ = ::open(target_.real.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
      if (fd_ < 0) throw file_error(path_, "cannot open for writing: " + detail::errno_text(errno));
      struct stat st{};
      if (::fstat(fd_, &st) == 0 && !S_ISREG(st.st_mode)) return;
      ::close(fd_);  // replaced by a regular file meanwhile: never write into one in place
      fd_ = -1;
      throw file_error(path_, "changed while being opened; try again");
    }
    const std::filesystem::path dir = target_.real.parent_path().empty() ? "." : target_.real.parent_path();
    dir_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd_ < 0) throw file_error(path_, "cannot open the folder '" + dir.string() + "': " + detail::errno_text(errno));
    const std::string name = target_.real.filename().string();
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
      tmp_name_ = detail::temporary_name(name);
      slot_ = detail::register_temporary((dir / tmp_name_).string());
      fd_ = ::openat(dir_fd_, tmp_name_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
      if (fd_ >= 0) break;
      const int e = errno;
      detail::unregister_temporary(slot_);
      slot_ = -1;
      if (e != EEXIST) {
        ::close(dir_fd_);
        throw file_error(path_, "cannot create a temporary file in '" + dir.string() + "': " + detail::errno_text(e));
      }
    }
    if (fd_ < 0) {
      ::close(dir_fd_);
      throw file_error(path_, "cannot create a temporary file in '" + dir.string() + "': every name tried exists");
    }
  }
  output_file(const output_file&) = delete;
  output_file& operator=(const output_file&) = delete;

  ~output_file() {
    if (!tmp_name_.empty() && !committed_) ::unlinkat(dir_fd_, tmp_name_.c_str(), 0);
    detail::unregister_temporary(slot_);
    if (fd_ >= 0 && fd_ != STDOUT_FILENO) ::close(fd_);
    if (dir_fd_ >= 0) ::close(dir_fd_);
  }

  /// Appends `n` bytes; throws `file_error` ("write failed (disk full?): ..." for ENOSPC and
  /// EDQUOT, "write failed: <strerror>" otherwise).
  void write(const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        fail("write failed", errno);
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  void write(std::string_view s) { write(s.data(), s.size()); }

  /// Publishes the output: for a regular target, owner and mode, fsync, rename, fsync of the
  /// folder; for a device or FIFO, an fsync where the device supports it.
  void commit() {
    if (committed_) return;
    if (tmp_name_.empty()) {  // written in place
      if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP) fail("write failed", errno);
      committed_ = true;
      return;
    }
    mode_t mode = 0666 & ~detail::current_umask();
    if (target_.exists) {
      mode = target_.old.st_mode & 07777;
      if ((target_.old.st_uid != ::geteuid() || target_.old.st_gid != ::getegid()) &&
          ::fchown(fd_, target_.old.st_uid, target_.old.st_gid) != 0)
        mode &= ~static_cast<mode_t>(S_ISUID | S_ISGID);  // owner not kept: never hand out set-id bits
    }
    if (::fchmod(fd_, mode) != 0) fail("cannot set the file's permissions", errno);
    if (::fsync(fd_) != 0) fail("write failed", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("write failed", errno);
    const std::string name = target_.real.filename().string();
    if (::renameat(dir_fd_, tmp_name_.c_str(), dir_fd_, name.c_str()) != 0)
      throw file_error(path_, "cannot move the finished file into place: " + detail::errno_text(errno));
    committed_ = true;
    detail::unregister_temporary(slot_);
    slot_ = -1;
    if (::fsync(dir_fd_) != 0 && errno != EINVAL)
      throw file_error(path_, "written, but its folder could not be synced: " + detail::errno_text(errno));
  }

  /// The path as given.
  const std::filesystem::path& path() const noexcept { return path_; }
  /// The file written: links resolved; empty for standard output.
  const std::filesystem::path& target() const noexcept { return target_.real; }
  /// True for a device, FIFO, socket or standard output, written in place.
  bool in_place() const noexcept { return tmp_name_.empty(); }

 private:
  [[noreturn]] void fail(const char* what, int e) const {
    const bool full = e == ENOSPC || e == EDQUOT;
    throw file_error(path_, std::string(what) + (full ? " (disk full?): " : ": ") + detail::errno_text(e));
  }

  std::filesystem::path path_;
  detail::output_target target_;
  int fd_ = -1, dir_fd_ = -1, slot_ = -1;
  std::string tmp_name_;
  bool committed_ = false;
};

/// Writes `bytes` to `path` through `output_file` (atomically for a regular file).
inline void write_file(const std::filesystem::path& path, std::string_view bytes,
                       standard_output dash = standard_output::allowed) {
  output_file out(path, dash);
  out.write(bytes);
  out.commit();
}

/// For writers that only take a path (cv::VideoWriter): calls `write(tmp)` with a path
/// inside a private folder (mode 0700, created exclusively under an unpredictable name)
/// that keeps the target's extension, then copies the result through `output_file` onto
/// `path`.  The private folder is beside the target, or in the system's temporary folder
/// for a device or FIFO.  If `write` throws, everything it made is removed and the target
/// is left as it was.  Writers that can encode to memory use `write_file` instead.
inline void write_atomically(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  output_file out(path, standard_output::refused);
  const fs::path dir = out.in_place() ? fs::temp_directory_path()
                                      : (out.target().parent_path().empty() ? fs::path(".") : out.target().parent_path());
  fs::path folder;
  int slot = -1;
  const fs::path ext = out.target().extension();
  for (int attempt = 0; attempt < 100; ++attempt) {
    folder = dir / (detail::temporary_name(out.target().filename().string()) + ".d");
    slot = detail::register_temporary((folder / ("out" + ext.string())).string(), folder.string());
    if (::mkdir(folder.c_str(), 0700) == 0) break;
    const int e = errno;
    detail::unregister_temporary(slot);
    slot = -1;
    if (e != EEXIST) throw file_error(path, "cannot create a private folder in '" + dir.string() + "': " + detail::errno_text(e));
    folder.clear();
  }
  if (folder.empty()) throw file_error(path, "cannot create a private folder in '" + dir.string() + "'");
  struct cleanup {
    fs::path folder;
    int slot;
    ~cleanup() {
      std::error_code ec;
      fs::remove_all(folder, ec);
      detail::unregister_temporary(slot);
    }
  } guard{folder, slot};
  const fs::path tmp = folder / ("out" + ext.string());
  write(tmp);
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw file_error(path, "the writer produced no file: " + detail::errno_text(errno));
  std::vector<char> buf(1 << 20);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw file_error(path, "cannot read back the written file: " + detail::errno_text(e));
    }
    if (n == 0) break;
    try {
      out.write(buf.data(), static_cast<std::size_t>(n));
    } catch (...) {
      ::close(fd);
      throw;
    }
  }
  ::close(fd);
  out.commit();
}

/// Throws `file_error` naming `path` unless it can be written: see `output_file` for the
/// rules (a folder, a block device, a missing or unwritable folder, `-` where the format
/// does not stream, a link another user planted in a sticky folder).  Programs call it for
/// every output before the long work, so a bad output fails at once and leaves nothing.
inline void check_output_path(const std::filesystem::path& path, standard_output dash = standard_output::refused) {
  const detail::output_target t = detail::resolve_output(path, dash);
  if (t.what == detail::output_target::kind::special && ::access(t.real.c_str(), W_OK) != 0)
    throw file_error(path, "cannot open for writing: " + detail::errno_text(errno));
}

/// Throws `file_error` naming the output when an output of a run is the same file as one of
/// its inputs (same st_dev and st_ino, links followed; standard output compared by its
/// descriptor), or two outputs are the same file.  Empty paths and inputs that do not exist
/// are skipped.  Programs call it after parsing their arguments, before the work.
inline void refuse_output_equal_to_inputs(const std::vector<std::filesystem::path>& outputs,
                                          const std::vector<std::filesystem::path>& inputs) {
  auto identify = [](const std::filesystem::path& p, struct stat& st) {
    if (p.empty()) return false;
    if (is_standard_output(p)) return ::fstat(STDOUT_FILENO, &st) == 0;
    return ::stat(p.c_str(), &st) == 0;
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    struct stat o{};
    if (!identify(outputs[i], o)) continue;
    for (const auto& in : inputs) {
      struct stat s{};
      if (!in.empty() && !is_standard_output(in) && ::stat(in.c_str(), &s) == 0 && s.st_dev == o.st_dev && s.st_ino == o.st_ino)
        throw file_error(outputs[i], "is the same file as the input '" + in.string() + "'; refusing to overwrite an input");
    }
    for (std::size_t j = 0; j < i; ++j) {
      struct stat s{};
      const bool both_stdout = is_standard_output(outputs[i]) && is_standard_output(outputs[j]);
      if (both_stdout || (identify(outputs[j], s) && s.st_dev == o.st_dev && s.st_ino == o.st_ino && S_ISREG(o.st_mode)))
        throw file_error(outputs[i], "is the same file as the output '" + outputs[j].string() + "'");
    }
  }
}

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the process's live
/// temporaries and `_exit(128 + signal)` (130, 143, 129).  A signal ignored at the start
/// (nohup, a background job) stays ignored.  Call once, at the start of `main`, from
/// programs; the library never calls it (an embedding application keeps its own policy and
/// may call `detail::remove_live_temporaries()` from its own handler).
inline void remove_temporaries_on_signals() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old{};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    struct sigaction sa{};
    sa.sa_handler = detail::on_termination_signal;
    ::sigfillset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace kintraj::io

#endif  // KINTRAJ_IO_ATOMIC_FILE_HPP
