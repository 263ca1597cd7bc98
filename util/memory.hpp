// SPDX-License-Identifier: Apache-2.0
// Memory on transparent huge pages (util/): advice to the kernel and to glibc's malloc for the
// large buffers of reading a file, building a program and parsing many demonstrations.
#pragma once

#include <cstddef>
#include <memory_resource>

namespace mpg {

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

}  // namespace mpg
