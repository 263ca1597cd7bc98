// SPDX-License-Identifier: Apache-2.0
// A set of distinct symbol strings stored end to end with an open-addressing hash index: the
// chunk domain Ω_chunk (Sec. 7.2.3) of a grammar, which holds every distinct subsequence of
// length ≥ 2 of its productions (tens of thousands for a memorised corpus), without a heap
// allocation per string. grammar/induce/, inducer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <utility>
#include <vector>

#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// Distinct strings in insertion order; entry i is a span of its symbols.
class ChunkTable {
 public:
  ChunkTable() = default;
  ChunkTable(std::initializer_list<Rhs> strings);

  /// Adds `r` when absent. Returns its index and whether it was added.
  std::pair<std::size_t, bool> insert(std::span<const Sym> r);
  /// The index of `r`, or SIZE_MAX.
  [[nodiscard]] std::size_t find(std::span<const Sym> r) const;

  [[nodiscard]] std::span<const Sym> operator[](std::size_t i) const {
    return {syms_.data() + begin_[i], begin_[i + 1] - begin_[i]};
  }
  [[nodiscard]] std::size_t size() const { return begin_.size() - 1; }
  [[nodiscard]] bool empty() const { return size() == 0; }
  /// Heap bytes held (capacities), for the posterior cache's budget.
  [[nodiscard]] std::size_t bytes() const;

 private:
  /// The slot of `r` (hash `h`) in slots_: the one holding it, or the empty one to fill.
  [[nodiscard]] std::size_t probe(std::span<const Sym> r, std::uint64_t h) const;
  void grow();

  std::vector<Sym> syms_;                ///< all strings, end to end
  std::vector<std::uint32_t> begin_{0};  ///< entry i is syms_[begin_[i], begin_[i + 1])
  std::vector<std::uint64_t> hashes_;    ///< per entry
  std::vector<std::uint32_t> slots_;     ///< entry + 1, or 0 when empty; a power of two
};

}  // namespace mpg::induce
