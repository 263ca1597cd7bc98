// SPDX-License-Identifier: Apache-2.0
// Huge-page advice (util/memory.hpp): madvise on aligned ranges, malloc's heap grown and
// advised once, and a memory resource that advises its large blocks.
#include "util/memory.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <cstdlib>

#ifndef MADV_COLLAPSE
#define MADV_COLLAPSE 25  // Linux 6.1 (asm-generic/mman-common.h); glibc 2.36 lacks the name
#endif

namespace mpg {
namespace {
constexpr std::size_t kHugePage = kHugePageBytes;
}  // namespace

void advise_huge_pages(void* p, std::size_t bytes) noexcept {
#ifdef MADV_HUGEPAGE
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~std::uintptr_t{kHugePage - 1};
  const std::uintptr_t last = (begin + bytes) & ~std::uintptr_t{kHugePage - 1};
  // Advice only: a kernel without transparent huge pages refuses it and nothing changes.
  if (last > first)
    (void)::madvise(static_cast<char*>(p) + (first - begin), last - first, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

std::size_t huge_page_capacity(std::size_t bytes) noexcept {
  constexpr std::size_t kSlack = 64;  // malloc's header and a string's terminating zero
  return (bytes + kSlack + kHugePage - 1) / kHugePage * kHugePage - kSlack;
}

void advise_reserved_huge_pages(void* data, std::size_t capacity) noexcept {
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t base = begin & ~std::uintptr_t{kHugePage - 1};
  if (begin - base >= 4096) {
    advise_huge_pages(data, capacity);
    return;
  }
#ifdef MADV_HUGEPAGE
  // Advice only: a kernel without THP or without MADV_COLLAPSE refuses it and nothing changes.
  char* const start = static_cast<char*>(data) - (begin - base);  // the huge page holding data
  const std::size_t pages = (begin - base + capacity + kHugePage - 1) / kHugePage;
  (void)::madvise(start, pages * kHugePage, MADV_HUGEPAGE);
  (void)::madvise(start, kHugePage, MADV_COLLAPSE);
#endif
}

void advise_huge_heap(std::size_t bytes) noexcept {
#if defined(__GLIBC__) && defined(M_TOP_PAD) && defined(MADV_HUGEPAGE)
  bytes = std::min<std::size_t>(bytes, INT_MAX / 2);  // mallopt takes an int
  if (bytes < kHugePage) return;
  // One arena: threads started later (readers, TBB's workers) allocate from this heap too.
  if (mallopt(M_TOP_PAD, static_cast<int>(bytes)) != 1 ||
      mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * bytes)) != 1 || mallopt(M_ARENA_MAX, 1) != 1)
    return;
  // Blocks of 64 KiB (below the mmap threshold) come from the top of the heap until it has to
  // grow, which it now does by `bytes`; they are freed again at once and nothing is touched.
  constexpr std::size_t kBlock = std::size_t{64} << 10, kMaxBlocks = 64;
  void* const old_end = ::sbrk(0);
  std::array<void*, kMaxBlocks> blocks{};
  std::size_t n = 0;
  while (n < kMaxBlocks && ::sbrk(0) == old_end) blocks[n++] = std::malloc(kBlock);
  void* const new_end = ::sbrk(0);
  for (std::size_t i = 0; i < n; ++i) std::free(blocks[i]);
  // sbrk's failure value is (void*) -1 by definition.
  if (new_end == old_end ||
      new_end == reinterpret_cast<void*>(-1))  // NOLINT(performance-no-int-to-ptr)
    return;                                    // not glibc's heap
  // The grown part, [old_end, new_end), is the heap's new top.
  advise_huge_pages(
      old_end, static_cast<std::size_t>(static_cast<char*>(new_end) - static_cast<char*>(old_end)));
#else
  (void)bytes;
#endif
}

namespace {
class HugePageResource final : public std::pmr::memory_resource {
  void* do_allocate(std::size_t bytes, std::size_t alignment) override {
    void* p = std::pmr::new_delete_resource()->allocate(bytes, alignment);
    if (bytes >= 2 * kHugePage) advise_huge_pages(p, bytes);
    return p;
  }
  void do_deallocate(void* p, std::size_t bytes, std::size_t alignment) override {
    std::pmr::new_delete_resource()->deallocate(p, bytes, alignment);
  }
  bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override {
    return this == &other;
  }
};
}  // namespace

std::pmr::memory_resource* huge_page_resource() noexcept {
  static HugePageResource resource;
  return &resource;
}

}  // namespace mpg
