// SPDX-License-Identifier: Apache-2.0
// First/last sets per category and the merge signatures of Sec. 7.2.2 (grammar/), computed over
// the inducer's compact grammar with terminal bitsets.
#include "grammar/induce/connectivity_relation.hpp"

#include <algorithm>

namespace mpg::induce {

ConnectivityRelation ConnectivityRelation::everything(std::size_t alphabet_size) {
  ConnectivityRelation r;
  r.alphabet_size = alphabet_size;
  r.categories.assign(alphabet_size, std::vector<std::uint32_t>{0});
  r.connectible.assign(alphabet_size, std::vector<char>(alphabet_size, 1));
  return r;
}

bool ConnectivityRelation::in_category(std::uint32_t t, std::uint32_t c) const {
  const auto& cs = categories[t];
  return std::find(cs.begin(), cs.end(), c) != cs.end();
}

BoundarySets boundary_sets(const InductionGrammar& grammar, const ConnectivityRelation& relation) {
  const std::size_t n = grammar.rules.size();
  const std::size_t nc = relation.category_count();
  BoundarySets b;
  b.words = (relation.alphabet_size + 63) / 64;
  if (b.words == 0) b.words = 1;
  const std::vector<std::uint64_t> empty(b.words, 0);
  b.first.assign(n, std::vector<std::vector<std::uint64_t>>(nc, empty));
  b.last = b.first;
  b.transparent.assign(n, std::vector<char>(nc, 0));
  auto or_into = [&](std::vector<std::uint64_t>& dst, const std::vector<std::uint64_t>& src) {
    bool changed = false;
    for (std::size_t w = 0; w < b.words; ++w) {
      const std::uint64_t v = dst[w] | src[w];
      changed |= v != dst[w];
      dst[w] = v;
    }
    return changed;
  };
  // Adds symbol s's first (or last) set for category c; returns whether s is transparent.
  auto add_symbol = [&](Sym s, std::uint32_t c, bool front, std::vector<std::uint64_t>& dst,
                        bool& changed) {
    if (is_nonterminal_sym(s)) {
      const std::uint32_t k = nonterminal_index(s);
      changed |= or_into(dst, front ? b.first[k][c] : b.last[k][c]);
      return b.transparent[k][c] != 0;
    }
    if (!relation.in_category(s, c)) return true;
    const std::uint64_t bit = std::uint64_t{1} << (s % 64);
    if (!(dst[s / 64] & bit)) {
      dst[s / 64] |= bit;
      changed = true;
    }
    return false;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < n; ++k)
      for (const Rhs& p : grammar.rules[k])
        for (std::uint32_t c = 0; c < nc; ++c) {
          bool all = true;
          for (Sym s : p)
            if (!add_symbol(s, c, true, b.first[k][c], changed)) {
              all = false;
              break;
            }
          for (auto it = p.rbegin(); it != p.rend(); ++it)
            if (!add_symbol(*it, c, false, b.last[k][c], changed)) break;
          if (all && !b.transparent[k][c]) {
            b.transparent[k][c] = 1;
            changed = true;
          }
        }
  }
  return b;
}

std::vector<std::vector<std::uint64_t>> merge_signatures(const InductionGrammar& grammar,
                                                         const ConnectivityRelation& relation) {
  const BoundarySets b = boundary_sets(grammar, relation);
  const std::size_t nc = relation.category_count();
  const std::size_t na = relation.alphabet_size;
  std::vector<std::vector<std::uint64_t>> sig(grammar.rules.size());
  std::vector<std::uint64_t> back(b.words), fwd(b.words);
  for (std::size_t k = 0; k < grammar.rules.size(); ++k) {
    auto& s = sig[k];
    for (std::uint32_t c = 0; c < nc; ++c) {
      std::fill(back.begin(), back.end(), 0);
      std::fill(fwd.begin(), fwd.end(), 0);
      for (std::uint32_t t = 0; t < na; ++t) {
        const bool in_first = (b.first[k][c][t / 64] >> (t % 64)) & 1;
        const bool in_last = (b.last[k][c][t / 64] >> (t % 64)) & 1;
        if (!in_first && !in_last) continue;
        for (std::uint32_t u = 0; u < na; ++u) {
          if (!relation.in_category(u, c)) continue;
          if (in_first && relation.connectible[u][t]) back[u / 64] |= std::uint64_t{1} << (u % 64);
          if (in_last && relation.connectible[t][u]) fwd[u / 64] |= std::uint64_t{1} << (u % 64);
        }
      }
      s.push_back(b.transparent[k][c] ? 1 : 0);
      s.insert(s.end(), back.begin(), back.end());
      s.insert(s.end(), fwd.begin(), fwd.end());
    }
  }
  return sig;
}

}  // namespace mpg::induce
