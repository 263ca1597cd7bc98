// SPDX-License-Identifier: Apache-2.0
// Reading and writing whole files like a good Unix tool (ir/, below every stage): outputs follow
// symlinks to their targets, files are replaced atomically through a temporary in the target's
// folder (fsync of the file and of its folder, mode kept, temporaries removed on every error
// path and on SIGINT/SIGTERM, stale temporaries of a killed run removed by the next one), and
// FIFOs, character devices and `-` are written as streams. The driver, the Python module and
// the tools all write through this one writer.
#pragma once

#include <cstddef>
#include <memory_resource>
#include <optional>
#include <string>
#include <string_view>

namespace mpg {

/// Reads a whole file; returns nullopt and sets `error` ("PATH: cannot open: REASON") when it
/// cannot be read (missing, a directory, unreadable).
std::optional<std::string> read_file(const std::string& path, std::string& error);

/// Asks the kernel to back the 2 MiB-aligned part of [p, p + bytes) with transparent huge pages
/// (Linux with THP in "madvise" mode; elsewhere nothing). Call it on a large buffer before its
/// first touch: filling 6 MB then costs a few page faults instead of about 1,500, which on a
/// virtual machine is most of the time of reading a large file or building a large program.
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

/// Bytes of a transparent huge page on x86-64.
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// A capacity in bytes of at least `bytes` for which malloc maps a whole number of huge pages,
/// and which Linux (6.7 on) therefore places at a 2 MiB boundary.
std::size_t huge_page_capacity(std::size_t bytes) noexcept;

/// Advises a buffer of `capacity` bytes reserved with huge_page_capacity, before its first
/// touch: the mapping is advised, and its first huge page, of which malloc has already touched
/// 4 KiB (its header), is collapsed into one (MADV_COLLAPSE). Where the buffer is not at a huge
/// page's start, its aligned part is advised (advise_huge_pages).
void advise_reserved_huge_pages(void* data, std::size_t capacity) noexcept;

/// Reserves room for `count` elements in `buffer` (a std::string or std::vector), on huge pages
/// from its first byte on when that is at least one huge page. Filling 6 MB then takes about
/// 20 page faults instead of 200 to 500, depending on where the buffer began (measured).
template <class Buffer>
void reserve_on_huge_pages(Buffer& buffer, std::size_t count) {
  using Element = typename Buffer::value_type;
  if (count * sizeof(Element) < kHugePageBytes) {
    buffer.reserve(count);
    return;
  }
  buffer.reserve(huge_page_capacity(count * sizeof(Element)) / sizeof(Element));
  advise_reserved_huge_pages(buffer.data(), buffer.capacity() * sizeof(Element));
}

/// Asks that the next `bytes` of small allocations (malloc below its mmap threshold: vectors of a
/// few hundred bytes, one per demonstration) land on transparent huge pages too. glibc's malloc
/// is told to grow its heap by `bytes` at a time, keep its top and serve threads started later
/// from it too (mallopt M_TOP_PAD, M_TRIM_THRESHOLD, M_ARENA_MAX), the heap is grown once, and
/// the grown part is advised as by advise_huge_pages. Pages never touched cost no memory.
/// Advice only: with another allocator (the sanitizers'), another C library or without THP
/// nothing changes. Call it once, early, in a process that is about to fill many megabytes
/// with small blocks.
void advise_huge_heap(std::size_t bytes) noexcept;

/// The heap as a memory resource that gives huge pages (advise_huge_pages) to every block of
/// 4 MiB or more: the upstream of arenas that grow large, such as the parser's tree pool.
std::pmr::memory_resource* huge_page_resource() noexcept;

/// What write_file_atomic does with a regular file that has several hard links.
enum class Replace {
  /// Replace it by rename like any other file: the other links keep the old contents.
  file,
  /// Rewrite it in place, as `fmt -i` does: truncate and write, then fsync, so that every link
  /// sees the new text (not atomic; a file with one link is still replaced by rename).
  existing,
};

/// The one writer of output files, for every command and binding. Where `path` leads decides
/// how it is written:
///  - `-`, `/dev/stdout`, `/dev/stderr`, `/dev/fd/N` or `/proc/self/fd/N`: the open descriptor
///    (`-` and descriptor 1 are the standard output of set_standard_output), as a stream;
///  - a symlink: followed, link by link, to its final target, which is written as below (the
///    links stay; a dangling link gets its target created);
///  - a regular file, or nothing yet: atomically, through `.NAME.tmpPID` in the target's folder,
///    fsynced, renamed over the target, and the folder fsynced. Readers see the old or the new
///    contents, never a mix. An existing file keeps its mode (and, where the process may, its
///    owner); a new one gets 0666 & ~umask. The temporary is removed on any failure and when
///    the process gets SIGINT or SIGTERM during the write; temporaries `.NAME.tmpPID` of
///    processes that no longer run (a kill -9) are removed first;
///  - a FIFO or a character device (/dev/null, a terminal): opened and written as a stream;
///  - anything else (a folder, a socket, a block device): refused.
/// Returns false and sets `error` ("PATH: cannot write: REASON", with " (-> TARGET)" after a
/// followed link) on failure; a file is then unchanged and no temporary is left.
bool write_file_atomic(const std::string& path, std::string_view contents, std::string& error,
                       Replace mode = Replace::file);

/// Whether `path` names the standard output for write_file_atomic: `-`, `/dev/stdout`,
/// `/dev/fd/1` or `/proc/self/fd/1`.
bool is_standard_output(std::string_view path) noexcept;

/// The descriptor write_file_atomic writes `-` and descriptor 1 to (STDOUT_FILENO unless set):
/// a driver that sends its own printout to stderr while an output goes to stdout moves the
/// original standard output here.
void set_standard_output(int fd) noexcept;

}  // namespace mpg
