// SPDX-License-Identifier: Apache-2.0
// ChunkTable: FNV-1a hashes over the symbols, linear probing at a load factor of at most 1/2.
#include "grammar/induce/chunk_table.hpp"

#include <algorithm>

namespace mpg::induce {

namespace {

std::uint64_t hash_symbols(std::span<const Sym> r) {
  std::uint64_t h = 1469598103934665603ull;
  for (Sym s : r) h = (h ^ s) * 1099511628211ull;
  return h ^ (h >> 29);
}

}  // namespace

ChunkTable::ChunkTable(std::initializer_list<Rhs> strings) {
  for (const Rhs& r : strings) insert(r);
}

std::size_t ChunkTable::probe(std::span<const Sym> r, std::uint64_t h) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t s = h & mask;; s = (s + 1) & mask) {
    const std::uint32_t e = slots_[s];
    if (e == 0) return s;
    if (hashes_[e - 1] == h && std::ranges::equal((*this)[e - 1], r)) return s;
  }
}

void ChunkTable::grow() {
  std::vector<std::uint32_t> old = std::move(slots_);
  slots_.assign(std::max<std::size_t>(16, 2 * old.size()), 0);
  const std::size_t mask = slots_.size() - 1;
  for (std::uint32_t e : old) {
    if (e == 0) continue;
    std::size_t s = hashes_[e - 1] & mask;
    while (slots_[s] != 0) s = (s + 1) & mask;
    slots_[s] = e;
  }
}

std::pair<std::size_t, bool> ChunkTable::insert(std::span<const Sym> r) {
  if (2 * (size() + 1) > slots_.size()) grow();
  const std::uint64_t h = hash_symbols(r);
  const std::size_t s = probe(r, h);
  if (slots_[s] != 0) return {slots_[s] - 1, false};
  syms_.insert(syms_.end(), r.begin(), r.end());
  begin_.push_back(static_cast<std::uint32_t>(syms_.size()));
  hashes_.push_back(h);
  slots_[s] = static_cast<std::uint32_t>(size());
  return {size() - 1, true};
}

std::size_t ChunkTable::find(std::span<const Sym> r) const {
  if (slots_.empty()) return SIZE_MAX;
  const std::size_t s = probe(r, hash_symbols(r));
  return slots_[s] == 0 ? SIZE_MAX : slots_[s] - 1;
}

std::size_t ChunkTable::bytes() const {
  return syms_.capacity() * sizeof(Sym) + begin_.capacity() * sizeof(std::uint32_t) +
         hashes_.capacity() * sizeof(std::uint64_t) + slots_.capacity() * sizeof(std::uint32_t);
}

}  // namespace mpg::induce
