// SPDX-License-Identifier: Apache-2.0
// Unit tests of util/files.hpp: atomic replacement leaves no temporary, stale temporaries of dead
// processes and unheld ones are removed (those of live writes kept), in-place rewrites keep hard
// links, and the writer handles every kind of path (files_kinds_test.cpp).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <memory_resource>
#include <string>

#include "util/files.hpp"
#include "util/memory.hpp"

namespace fs = std::filesystem;

namespace {

/// A fresh empty folder under the system's temporary folder, removed at the end of the test.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    char name[] = "/tmp/mpg_files_test.XXXXXX";
    path = ::mkdtemp(name);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string slurp(const fs::path& p) {
  std::string error;
  auto text = mpg::read_file(p.string(), error);
  REQUIRE(text);
  return *text;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

/// The PID of a process that has exited and been reaped (so it no longer runs).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

}  // namespace

TEST_CASE("files: atomic write replaces the file and leaves no temporary", "[files]") {
  ScratchDir d;
  const fs::path out = d.path / "out.txt";
  std::string error;
  REQUIRE(mpg::write_file_atomic(out.string(), "first\n", error));
  REQUIRE(mpg::write_file_atomic(out.string(), "second\n", error));
  CHECK(slurp(out) == "second\n");
  CHECK(entries(d.path) == 1);
  CHECK_FALSE(mpg::write_file_atomic((d.path / "no/such/folder/x").string(), "x", error));
  CHECK_THAT(error, Catch::Contains("cannot write"));
  CHECK_FALSE(mpg::read_file(d.path.string(), error));
  CHECK_THAT(error, Catch::Contains("is a directory"));
}

TEST_CASE("files: temporaries of dead processes are removed, live ones kept", "[files]") {
  ScratchDir d;
  const fs::path out = d.path / "lib.json";
  const fs::path stale = d.path / (".lib.json.tmp" + std::to_string(dead_pid()));
  const fs::path live = d.path / (".lib.json.tmp" + std::to_string(::getppid()));
  const fs::path other = d.path / (".other.json.tmp" + std::to_string(dead_pid()));
  for (const fs::path& p : {stale, live, other}) {
    std::string error;
    REQUIRE(mpg::write_file_atomic(p.string(), "partial", error));
  }
  // The live write holds its temporary's lock, as replace_by_rename does until the rename.
  const int held = ::open(live.c_str(), O_RDONLY | O_CLOEXEC);
  REQUIRE(held >= 0);
  REQUIRE(::flock(held, LOCK_EX) == 0);
  std::string error;
  REQUIRE(mpg::write_file_atomic(out.string(), "{}", error));
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(live));
  CHECK(fs::exists(other));  // another output's temporaries are its own run's business
  ::close(held);
}

TEST_CASE("files: a temporary whose PID runs again but whose lock is free is removed", "[files]") {
  // A write killed at PID P leaves .NAME.tmpP; when P is reused by a process that writes
  // nothing, the next write still removes it: nobody holds its lock.
  ScratchDir d;
  const fs::path out = d.path / "g.mpg";
  const fs::path reused = d.path / (".g.mpg.tmp" + std::to_string(::getppid()));
  std::string error;
  REQUIRE(mpg::write_file_atomic(reused.string(), "partial", error));
  REQUIRE(mpg::write_file_atomic(out.string(), "grammar g\n", error));
  CHECK_FALSE(fs::exists(reused));
  CHECK(slurp(out) == "grammar g\n");
  CHECK(entries(d.path) == 1);
}

TEST_CASE("files: in-place rewrite follows symlinks, keeps the mode and hard links", "[files]") {
  ScratchDir d;
  const fs::path target = d.path / "g.mpg";
  std::string error;
  REQUIRE(mpg::write_file_atomic(target.string(), "old\n", error));

  SECTION("symlink") {
    const fs::path link = d.path / "link.mpg";
    fs::create_symlink(target, link);
    REQUIRE(mpg::write_file_atomic(link.string(), "new\n", error, mpg::Replace::existing));
    CHECK(fs::is_symlink(link));
    CHECK(slurp(target) == "new\n");
  }
  SECTION("mode") {
    fs::permissions(target, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    REQUIRE(mpg::write_file_atomic(target.string(), "new\n", error, mpg::Replace::existing));
    struct stat st {};
    REQUIRE(::stat(target.c_str(), &st) == 0);
    CHECK((st.st_mode & 07777) == 0444);
    CHECK(slurp(target) == "new\n");
  }
  SECTION("hard links") {
    const fs::path second = d.path / "second.mpg";
    fs::create_hard_link(target, second);
    REQUIRE(mpg::write_file_atomic(target.string(), "new\n", error, mpg::Replace::existing));
    CHECK(fs::hard_link_count(target) == 2);
    CHECK(slurp(second) == "new\n");
  }
  SECTION("plain replacement gives a file with hard links new contents under its name only") {
    const fs::path second = d.path / "second.mpg";
    fs::create_hard_link(target, second);
    REQUIRE(mpg::write_file_atomic(target.string(), "new\n", error));
    CHECK(fs::hard_link_count(target) == 1);
    CHECK(slurp(target) == "new\n");
    CHECK(slurp(second) == "old\n");
  }
}

TEST_CASE("files: a file of several huge pages reads back byte for byte", "[files]") {
  ScratchDir dir;
  const std::string path = (dir.path / "large.txt").string();
  // 5 MiB + 3 bytes: huge pages cover the buffer's aligned middle, small pages its ends.
  std::string contents((std::size_t{5} << 20) + 3, '\0');
  for (std::size_t i = 0; i < contents.size(); ++i)
    contents[i] = static_cast<char>('a' + (i * 7919) % 26);
  std::string error;
  REQUIRE(mpg::write_file_atomic(path, contents, error));
  auto back = mpg::read_file(path, error);
  REQUIRE(back);
  CHECK(back->size() == contents.size());
  CHECK(*back == contents);
}

TEST_CASE("files: the huge-page resource gives usable, aligned blocks, large and small",
          "[files]") {
  std::pmr::memory_resource* r = mpg::huge_page_resource();
  CHECK(r->is_equal(*mpg::huge_page_resource()));
  CHECK_FALSE(r->is_equal(*std::pmr::new_delete_resource()));
  for (std::size_t bytes : {std::size_t{64}, std::size_t{9} << 20}) {
    auto* p = static_cast<unsigned char*>(r->allocate(bytes, 64));
    REQUIRE(p != nullptr);
    CHECK(reinterpret_cast<std::uintptr_t>(p) % 64 == 0);
    for (std::size_t i = 0; i < bytes; ++i) p[i] = static_cast<unsigned char>(i % 251);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < bytes; ++i) wrong += p[i] != static_cast<unsigned char>(i % 251);
    CHECK(wrong == 0);
    r->deallocate(p, bytes, 64);
  }
}
