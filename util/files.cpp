// SPDX-License-Identifier: Apache-2.0
// Whole-file reads and crash-safe writes (util/files.hpp): POSIX open/write/fsync/rename, a small
// async-signal-safe registry of live temporaries for SIGINT/SIGTERM, and stale-temporary removal.
#include "util/files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>

#include <fmt/format.h>

#include "util/memory.hpp"

namespace mpg {
namespace {

namespace fs = std::filesystem;

// ---- temporaries that a signal must remove -------------------------------------------------

constexpr std::size_t kSlots = 16;
constexpr std::size_t kPathMax = 4096;

struct TempSlot {
  std::atomic<bool> live{false};
  char path[kPathMax] = {};
};
std::array<TempSlot, kSlots> g_temps;
struct sigaction g_previous[2];  // SIGINT, SIGTERM as found before ours

void unlink_live_temps() {
  for (TempSlot& s : g_temps)
    if (s.live.load()) ::unlink(s.path);
}

extern "C" void on_fatal_signal(int sig) {
  unlink_live_temps();
  const struct sigaction& old = g_previous[sig == SIGINT ? 0 : 1];
  if (old.sa_handler == SIG_IGN) return;
  if (old.sa_handler != SIG_DFL && (old.sa_flags & SA_SIGINFO) == 0) {
    old.sa_handler(sig);  // a host's handler (e.g. Python's KeyboardInterrupt) keeps its say
    return;
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_signal_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction ours {};
    ours.sa_handler = on_fatal_signal;
    sigemptyset(&ours.sa_mask);
    ::sigaction(SIGINT, &ours, &g_previous[0]);
    ::sigaction(SIGTERM, &ours, &g_previous[1]);
  });
}

/// Registers `path` as a live temporary for the signal handler; released on destruction.
/// Slots are claimed under a mutex; the handler only reads `live` and `path`.
class TempGuard {
 public:
  explicit TempGuard(const std::string& path) {
    install_signal_handlers();
    if (path.size() >= kPathMax) return;
    static std::mutex claim;
    const std::lock_guard<std::mutex> lock(claim);
    for (TempSlot& s : g_temps) {
      if (s.live.load()) continue;
      std::memcpy(s.path, path.c_str(), path.size() + 1);
      s.live.store(true);
      slot_ = &s;
      break;
    }
  }
  ~TempGuard() {
    if (slot_ != nullptr) slot_->live.store(false);
  }
  TempGuard(const TempGuard&) = delete;
  TempGuard& operator=(const TempGuard&) = delete;

 private:
  TempSlot* slot_ = nullptr;
};

// ---- POSIX helpers -------------------------------------------------------------------------

std::string reason() {
  return std::strerror(errno);
}

bool write_all(int fd, std::string_view contents) {
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

void fsync_folder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);  // best effort: some file systems refuse fsync on folders
  ::close(fd);
}

/// Removes temporary `path` of process `pid` when it belongs to no running write. A writer
/// holds an flock on its temporary from creation until the rename (replace_by_rename), so a
/// temporary whose lock is free is stale even when its PID now names another process.
void remove_if_stale(const std::string& path, pid_t pid) {
  if (::kill(pid, 0) == -1 && errno == ESRCH) {
    ::unlink(path.c_str());
    return;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return;
  bool stale = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  struct stat held {
  }, now{};
  // Still the file at `path` (its lock is held until the descriptor closes, after the unlink).
  stale = stale && ::fstat(fd, &held) == 0 && ::lstat(path.c_str(), &now) == 0 &&
          held.st_ino == now.st_ino && held.st_dev == now.st_dev;
  if (stale) ::unlink(path.c_str());
  ::close(fd);
}

/// Removes `.NAME.tmpPID` in `dir` for every write that no longer runs (remove_if_stale).
void remove_stale_temps(const fs::path& dir, const std::string& name) {
  const std::string prefix = "." + name + ".tmp";
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view entry(e->d_name);
    if (!entry.starts_with(prefix) || entry.size() == prefix.size()) continue;
    const std::string_view digits = entry.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string_view::npos || digits.size() > 9)
      continue;
    const auto pid = static_cast<pid_t>(std::stol(std::string(digits)));
    if (pid == ::getpid()) continue;
    remove_if_stale((dir / std::string(entry)).string(), pid);
  }
  ::closedir(d);
}

/// Creates temporary `tmp` (O_EXCL) and takes its flock through a second descriptor, kept
/// until the rename; retries when a stale-temporary sweep removed the file in between. Returns
/// the write descriptor (-1 and errno set on failure) and sets `lock`.
int create_locked_temp(const std::string& tmp, int& lock) {
  constexpr int kAttempts = 4;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    ::unlink(tmp.c_str());  // our own leftover from an earlier write in this process
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) return -1;
    lock = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    struct stat st {};
    if (lock >= 0 && ::flock(lock, LOCK_EX) == 0 && ::fstat(lock, &st) == 0 && st.st_nlink > 0)
      return fd;
    if (lock >= 0) ::close(lock);
    lock = -1;
    ::close(fd);
  }
  errno = EAGAIN;
  return -1;
}

/// `path` as errors name it: with the target it leads to when a link was followed.
std::string shown(const std::string& path, const fs::path& target) {
  if (path == "-") return "- (stdout)";
  return target.empty() || target == fs::path(path)
             ? path
             : fmt::format("{} (-> {})", path, target.string());
}

/// In-place rewrite of an existing file (hard links kept): truncate, write, fsync.
bool rewrite_in_place(const fs::path& target, std::string_view contents, std::string& error) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) {
    error = fmt::format("cannot write: {}", reason());
    return false;
  }
  const bool ok = write_all(fd, contents) && ::fsync(fd) == 0;
  if (!ok) error = fmt::format("write failed: {}", reason());
  ::close(fd);
  return ok;
}

/// Writes a temporary beside `target` and renames it over `target`; `kept` (if set: an existing
/// file's stat) gives the temporary the file's owner, where the process may, and its mode.
bool replace_by_rename(const fs::path& target, std::string_view contents, const struct stat* kept,
                       std::string& error) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string name = target.filename().string();
  remove_stale_temps(dir, name);
  const std::string tmp = (dir / fmt::format(".{}.tmp{}", name, ::getpid())).string();
  TempGuard guard(tmp);
  int lock = -1;
  const int fd = create_locked_temp(tmp, lock);
  if (fd < 0) {
    error = fmt::format("cannot write: {}", reason());
    return false;
  }
  bool ok = write_all(fd, contents);
  if (ok && kept != nullptr) {
    // Best effort: only root may give a file away, so another owner's file becomes ours.
    [[maybe_unused]] const int owned = ::fchown(fd, kept->st_uid, kept->st_gid);
    ok = ::fchmod(fd, kept->st_mode & 07777) == 0;
  }
  if (ok) ok = ::fsync(fd) == 0;
  if (!ok) error = fmt::format("write failed: {}", reason());
  if (::close(fd) != 0 && ok) {
    error = fmt::format("write failed: {}", reason());
    ok = false;
  }
  if (ok && ::rename(tmp.c_str(), target.c_str()) != 0) {
    error = fmt::format("cannot replace: {}", reason());
    ok = false;
  }
  if (!ok) ::unlink(tmp.c_str());
  ::close(lock);  // after the rename or the unlink: until then the temporary is in use
  if (!ok) return false;
  fsync_folder(dir);
  return true;
}

std::atomic<int> g_standard_output{STDOUT_FILENO};

/// The descriptor a path names without opening anything: `-`, /dev/stdout, /dev/stderr,
/// /dev/fd/N, /proc/self/fd/N and /proc/PID/fd/N of this process (descriptor 1 is the
/// standard output of set_standard_output). Nullopt for any other path.
std::optional<int> descriptor_of(const std::string& path) {
  if (path == "-" || path == "/dev/stdout") return g_standard_output.load();
  if (path == "/dev/stderr") return STDERR_FILENO;
  const std::string own = fmt::format("/proc/{}/fd/", ::getpid());
  std::string_view digits;
  for (const std::string_view folder :
       {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/"), std::string_view(own)})
    if (path.starts_with(folder)) digits = std::string_view(path).substr(folder.size());
  if (digits.empty() || digits.size() > 6 ||
      digits.find_first_not_of("0123456789") != std::string_view::npos)
    return std::nullopt;
  const int fd = std::stoi(std::string(digits));
  return fd == STDOUT_FILENO ? g_standard_output.load() : fd;
}

/// Where an output path finally leads: an open descriptor, or the path at the end of its chain
/// of symlinks (which may not exist yet) with its lstat.
struct Destination {
  std::optional<int> fd;
  fs::path target;
  bool exists = false;
  struct stat st {};
};

/// Follows `path` link by link (a relative link is relative to its own folder). False with
/// `error` set on a loop, or on a path that cannot be examined (a component not a folder, no
/// permission).
bool resolve(const std::string& path, Destination& out, std::string& error) {
  constexpr int kMaxLinks = 40;  // Linux's own limit on a path's symlinks
  fs::path p = path;
  for (int hop = 0; hop <= kMaxLinks; ++hop) {
    out.target = p;
    if ((out.fd = descriptor_of(p.string()))) return true;
    if (::lstat(p.c_str(), &out.st) != 0) {
      if (errno == ENOENT) return true;  // a new file (its folder is checked by the write)
      error = fmt::format("cannot write: {}", reason());
      return false;
    }
    out.exists = true;
    if (!S_ISLNK(out.st.st_mode)) return true;
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) {
      error = fmt::format("cannot follow the link: {}", ec.message());
      return false;
    }
    p = link.is_absolute() ? link : p.parent_path() / link;
    out.exists = false;
  }
  error = fmt::format("cannot write: {}", std::strerror(ELOOP));
  return false;
}

/// Writes `contents` to an open descriptor (after the C library's buffered output, so that a
/// command's own printout and the file keep their order on a shared stream).
bool write_descriptor(int fd, std::string_view contents, std::string& error) {
  std::fflush(nullptr);
  if (!write_all(fd, contents)) {
    error = fmt::format("write failed: {}", reason());
    return false;
  }
  return true;
}

/// Opens a FIFO or character device and writes `contents` to it (a FIFO waits for its reader).
bool write_stream(const fs::path& target, std::string_view contents, std::string& error) {
  int fd = -1;
  do {
    fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    error = fmt::format("cannot write: {}", reason());
    return false;
  }
  bool ok = write_all(fd, contents);
  if (!ok) error = fmt::format("write failed: {}", reason());
  if (::close(fd) != 0 && ok) {
    error = fmt::format("write failed: {}", reason());
    ok = false;
  }
  return ok;
}

}  // namespace

std::optional<std::string> read_file(const std::string& path, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = fmt::format("{}: cannot open: {}", path, reason());
    return std::nullopt;
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    error = fmt::format("{}: is a directory", path);
    return std::nullopt;
  }
  std::string text;
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    const auto size = static_cast<std::size_t>(st.st_size);
    reserve_on_huge_pages(text, size);
  }
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = fmt::format("{}: read error: {}", path, reason());
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

bool write_file_atomic(const std::string& path, std::string_view contents, std::string& error,
                       Replace mode) {
  Destination d;
  bool ok = false;
  if (!resolve(path, d, error)) {
    ok = false;
  } else if (d.fd) {
    ok = write_descriptor(*d.fd, contents, error);
  } else if (!d.exists) {
    ok = replace_by_rename(d.target, contents, nullptr, error);
  } else if (S_ISREG(d.st.st_mode)) {
    ok = mode == Replace::existing && d.st.st_nlink > 1
             ? rewrite_in_place(d.target, contents, error)
             : replace_by_rename(d.target, contents, &d.st, error);
  } else if (S_ISFIFO(d.st.st_mode) || S_ISCHR(d.st.st_mode)) {
    ok = write_stream(d.target, contents, error);
  } else {
    error = S_ISDIR(d.st.st_mode) ? "cannot write: is a directory"
                                  : "cannot write: not a file, FIFO or character device";
  }
  if (!ok) error = fmt::format("{}: {}", shown(path, d.target), error);
  return ok;
}

bool is_standard_output(std::string_view path) noexcept {
  return path == "-" || path == "/dev/stdout" || path == "/dev/fd/1" || path == "/proc/self/fd/1";
}

void set_standard_output(int fd) noexcept {
  g_standard_output.store(fd);
}

}  // namespace mpg
