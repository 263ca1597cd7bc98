// SPDX-License-Identifier: Apache-2.0
// Unit tests of ChunkTable (grammar/induce/chunk_table.hpp) against std::map on random strings:
// the same distinct set, first-insertion order, lookups of present and absent strings.
#include <catch2/catch.hpp>
#include <map>
#include <random>

#include "grammar/induce/chunk_table.hpp"

using namespace mpg::grammar;
using namespace mpg::induce;

TEST_CASE("ChunkTable holds the distinct strings in first-insertion order", "[chunk]") {
  std::mt19937 rng(7);
  ChunkTable table;
  std::map<Rhs, std::size_t> reference;  // string -> its index by first insertion
  std::vector<Rhs> order;
  for (int t = 0; t < 20000; ++t) {
    // Short strings over a small alphabet, so that most of them repeat.
    Rhs r(2 + rng() % 4);
    for (Sym& s : r) s = rng() % 3 == 0 ? nonterminal_sym(rng() % 3) : rng() % 4;
    const auto [it, fresh] = reference.try_emplace(r, order.size());
    if (fresh) order.push_back(r);
    const auto [at, added] = table.insert(r);
    CHECK(added == fresh);
    CHECK(at == it->second);
  }
  REQUIRE(table.size() == order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    CHECK(std::ranges::equal(table[i], order[i]));
    CHECK(table.find(order[i]) == i);
  }
  // Absent: longer than any inserted, and the empty string.
  CHECK(table.find(Rhs{0, 1, 2, 3, 0, 1, 2}) == SIZE_MAX);
  CHECK(table.find(Rhs{}) == SIZE_MAX);
  CHECK(ChunkTable{}.find(Rhs{0, 1}) == SIZE_MAX);
  CHECK(ChunkTable{Rhs{0, 1}, Rhs{1, 2}, Rhs{0, 1}}.size() == 2);
}
