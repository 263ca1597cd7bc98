// SPDX-License-Identifier: Apache-2.0
// Unit tests of the one output writer (util/files.hpp, write_file_atomic) for each kind of path: a
// new and an existing regular file (mode kept), a symlink, a dangling one, a chain of them, a
// FIFO with a reader, /dev/null, `-` and /dev/stdout on a captured standard output, a folder, an
// unwritable folder and a loop of links (errors that name the path, nothing left behind).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include "util/files.hpp"

namespace fs = std::filesystem;

namespace {

/// A fresh empty folder under the system's temporary folder, removed at the end of the test.
struct Scratch {
  fs::path path;
  Scratch() {
    char name[] = "/tmp/mpg_files_kinds.XXXXXX";
    path = ::mkdtemp(name);
  }
  ~Scratch() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, ec);
    fs::remove_all(path, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

std::string contents_of(const fs::path& p) {
  std::string error;
  auto text = mpg::read_file(p.string(), error);
  REQUIRE(text);
  return *text;
}

std::size_t entries_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  REQUIRE(::stat(p.c_str(), &st) == 0);
  return st.st_mode & 07777;
}

/// Everything readable from `fd` until end of file.
std::string drain(int fd) {
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

/// The process's umask, read without changing it for longer than the call.
mode_t current_umask() {
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}

}  // namespace

TEST_CASE("writer: a new regular file gets 0666 & ~umask", "[files]") {
  Scratch d;
  const fs::path out = d.path / "new.mpg";
  std::string error;
  REQUIRE(mpg::write_file_atomic(out.string(), "grammar g\n", error));
  CHECK(contents_of(out) == "grammar g\n");
  CHECK(mode_of(out) == (0666 & ~current_umask()));
  CHECK(entries_in(d.path) == 1);
}

TEST_CASE("writer: an existing file keeps its mode 0640 (and, as root, its owner)", "[files]") {
  Scratch d;
  const fs::path out = d.path / "kept.mpg";
  std::string error;
  REQUIRE(mpg::write_file_atomic(out.string(), "old\n", error));
  REQUIRE(::chmod(out.c_str(), 0640) == 0);
  REQUIRE(mpg::write_file_atomic(out.string(), "new\n", error));
  CHECK(contents_of(out) == "new\n");
  CHECK(mode_of(out) == 0640);
  CHECK(entries_in(d.path) == 1);
  if (::geteuid() == 0) {  // only root may keep another user's file theirs
    REQUIRE(::chown(out.c_str(), 65534, 65534) == 0);
    REQUIRE(mpg::write_file_atomic(out.string(), "theirs\n", error));
    struct stat st {};
    REQUIRE(::stat(out.c_str(), &st) == 0);
    CHECK(st.st_uid == 65534);
    CHECK(st.st_gid == 65534);
    CHECK(mode_of(out) == 0640);
  }
}

TEST_CASE("writer: symlinks are followed to their final target", "[files]") {
  Scratch d;
  const fs::path target = d.path / "target.mpg";
  std::string error;

  SECTION("a link to a file") {
    REQUIRE(mpg::write_file_atomic(target.string(), "old\n", error));
    REQUIRE(::chmod(target.c_str(), 0600) == 0);
    fs::create_symlink("target.mpg", d.path / "link.mpg");  // relative to the link's folder
    REQUIRE(mpg::write_file_atomic((d.path / "link.mpg").string(), "new\n", error));
    CHECK(fs::is_symlink(d.path / "link.mpg"));
    CHECK(contents_of(target) == "new\n");
    CHECK(mode_of(target) == 0600);
    CHECK(entries_in(d.path) == 2);
  }
  SECTION("a dangling link gets its target") {
    fs::create_directory(d.path / "sub");
    fs::create_symlink(d.path / "sub" / "made.mpg", d.path / "dangling.mpg");
    REQUIRE(mpg::write_file_atomic((d.path / "dangling.mpg").string(), "made\n", error));
    CHECK(fs::is_symlink(d.path / "dangling.mpg"));
    CHECK(contents_of(d.path / "sub" / "made.mpg") == "made\n");
    CHECK(entries_in(d.path / "sub") == 1);
  }
  SECTION("a chain of links, relative and absolute") {
    REQUIRE(mpg::write_file_atomic(target.string(), "old\n", error));
    fs::create_directory(d.path / "sub");
    fs::create_symlink(target, d.path / "sub" / "c");  // absolute
    fs::create_symlink("c", d.path / "sub" / "b");     // relative, in sub/
    fs::create_symlink("sub/b", d.path / "a");         // relative, into sub/
    REQUIRE(mpg::write_file_atomic((d.path / "a").string(), "chained\n", error));
    CHECK(contents_of(target) == "chained\n");
    for (const fs::path& link : {d.path / "a", d.path / "sub" / "b", d.path / "sub" / "c"})
      CHECK(fs::is_symlink(link));
  }
  SECTION("a loop of links is an error naming the path") {
    fs::create_symlink("y", d.path / "x");
    fs::create_symlink("x", d.path / "y");
    const std::string x = (d.path / "x").string();
    CHECK_FALSE(mpg::write_file_atomic(x, "never\n", error));
    CHECK_THAT(error, Catch::StartsWith(x) && Catch::Contains("symbolic links"));
    CHECK(entries_in(d.path) == 2);
  }
}

TEST_CASE("writer: a FIFO is written as a stream to its reader", "[files]") {
  Scratch d;
  const fs::path fifo = d.path / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "line " + std::to_string(i) + "\n";  // > a pipe's 64 KiB
  std::string read;
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    read = drain(fd);
    ::close(fd);
  });
  std::string error;
  const bool ok = mpg::write_file_atomic(fifo.string(), text, error);
  if (!ok) {  // release a reader still waiting in open() for a writer, so the test fails, not hangs
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd >= 0) ::close(fd);
  }
  reader.join();
  REQUIRE(ok);
  CHECK(read == text);
  struct stat st {};
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));  // still the FIFO, not a file put in its place
  CHECK(entries_in(d.path) == 1);
}

TEST_CASE("writer: /dev/null is a character device, written and left alone", "[files]") {
  std::string error;
  REQUIRE(mpg::write_file_atomic("/dev/null", "discarded\n", error));
  struct stat st {};
  REQUIRE(::lstat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
}

TEST_CASE("writer: - and /dev/stdout write to the standard output", "[files]") {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  std::string error;
  SECTION("descriptor 1 redirected with dup2") {
    std::cout.flush();  // what the test runner has printed so far stays on its own stdout
    std::fflush(stdout);
    const int saved = ::dup(STDOUT_FILENO);
    REQUIRE(saved >= 0);
    REQUIRE(::dup2(fds[1], STDOUT_FILENO) == STDOUT_FILENO);
    const bool dash = mpg::write_file_atomic("-", "to stdout\n", error);
    const bool dev = mpg::write_file_atomic("/dev/stdout", "and again\n", error);
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
    ::close(fds[1]);
    CHECK(dash);
    CHECK(dev);
    CHECK(drain(fds[0]) == "to stdout\nand again\n");
  }
  SECTION("a standard output moved by set_standard_output") {
    mpg::set_standard_output(fds[1]);
    const bool dash = mpg::write_file_atomic("-", "moved\n", error);
    const bool fd1 = mpg::write_file_atomic("/dev/fd/1", "too\n", error);
    mpg::set_standard_output(STDOUT_FILENO);
    ::close(fds[1]);
    CHECK(dash);
    CHECK(fd1);
    CHECK(drain(fds[0]) == "moved\ntoo\n");
  }
  ::close(fds[0]);
  CHECK(mpg::is_standard_output("-"));
  CHECK(mpg::is_standard_output("/dev/stdout"));
  CHECK_FALSE(mpg::is_standard_output("./-"));
}

TEST_CASE("writer: a folder is refused with its name", "[files]") {
  Scratch d;
  std::string error;
  CHECK_FALSE(mpg::write_file_atomic(d.path.string(), "x", error));
  CHECK(error == d.path.string() + ": cannot write: is a directory");
  CHECK(entries_in(d.path) == 0);
  fs::create_symlink(d.path, d.path / "to_self");
  CHECK_FALSE(mpg::write_file_atomic((d.path / "to_self").string(), "x", error));
  CHECK_THAT(error, Catch::Contains("(-> ") && Catch::EndsWith("is a directory"));
}

TEST_CASE("writer: a folder it may not write to gives an error and leaves nothing", "[files]") {
  Scratch d;
  const fs::path locked = d.path / "locked";
  fs::create_directory(locked);
  const fs::path out = locked / "out.mpg";
  // As root the permission bits do not stop a write: the check then runs as `nobody`.
  REQUIRE(::chmod(locked.c_str(), 0555) == 0);
  const pid_t child = ::fork();
  if (child == 0) {
    if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) ::_exit(2);
    std::string error;
    const bool ok = mpg::write_file_atomic(out.string(), "never\n", error);
    const bool named = error == out.string() + ": cannot write: Permission denied";
    ::_exit(!ok && named ? 0 : 1);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(entries_in(locked) == 0);
}
