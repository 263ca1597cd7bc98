// SPDX-License-Identifier: Apache-2.0
// Repetitions read off the demonstrations: tandem runs of units folded innermost first
// (grammar/induce/run_folding.hpp).
#include "grammar/induce/run_folding.hpp"

#include <algorithm>
#include <set>

namespace mpg::induce {

namespace {

// The neighbour of a demonstration's first and last symbol.
constexpr Sym kRunBoundary = grammar::kNone;

bool unit_at(const Rhs& s, std::size_t i, const Rhs& unit) {
  return i + unit.size() <= s.size() &&
         std::equal(unit.begin(), unit.end(), s.begin() + static_cast<std::ptrdiff_t>(i));
}

// The number of copies of `unit` in a row from position i.
std::size_t copies_at(const Rhs& s, std::size_t i, const Rhs& unit) {
  std::size_t r = 0;
  while (unit_at(s, i + r * unit.size(), unit)) ++r;
  return r;
}

// Symbols covered by maximal runs of two or more copies of `unit` in `seqs`.
std::size_t run_coverage(const std::vector<Rhs>& seqs, const Rhs& unit) {
  std::size_t covered = 0;
  for (const Rhs& s : seqs)
    for (std::size_t i = 0; i < s.size();) {
      const std::size_t r = copies_at(s, i, unit);
      if (r >= 2) {
        covered += r * unit.size();
        i += r * unit.size();
      } else {
        ++i;
      }
    }
  return covered;
}

// The shortest unit shown twice in a row, covering the most symbols, then the least; empty when
// there is none.
Rhs shortest_tandem_unit(const std::vector<Rhs>& seqs, std::size_t max_unit) {
  for (std::size_t len = 1; len <= max_unit; ++len) {
    std::set<Rhs> units;
    for (const Rhs& s : seqs)
      for (std::size_t i = 0; i + 2 * len <= s.size(); ++i)
        if (std::equal(s.begin() + static_cast<std::ptrdiff_t>(i),
                       s.begin() + static_cast<std::ptrdiff_t>(i + len),
                       s.begin() + static_cast<std::ptrdiff_t>(i + len)))
          units.emplace(s.begin() + static_cast<std::ptrdiff_t>(i),
                        s.begin() + static_cast<std::ptrdiff_t>(i + len));
    Rhs best;
    std::size_t best_cover = 0;
    for (const Rhs& u : units)  // std::set: ties go to the least unit
      if (const std::size_t c = run_coverage(seqs, u); c > best_cover) {
        best_cover = c;
        best = u;
      }
    if (!best.empty()) return best;
  }
  return {};
}

// Replaces the runs of `unit` by `p` (see fold_runs), recording the counts folded; an
// occurrence that is not folded becomes `x` (the unit's own symbol).
void fold_unit(std::vector<Rhs>& seqs, const Rhs& unit, Sym x, Sym p, FoldedUnit& record) {
  const std::size_t n = unit.size();
  std::set<Sym> lefts, rights;
  for (const Rhs& s : seqs)
    for (std::size_t i = 0; i < s.size(); ++i)
      if (const std::size_t r = copies_at(s, i, unit); r >= 2) {
        lefts.insert(i == 0 ? kRunBoundary : s[i - 1]);
        rights.insert(i + r * n == s.size() ? kRunBoundary : s[i + r * n]);
        i += r * n - 1;
      }
  for (Rhs& s : seqs) {
    Rhs out;
    for (std::size_t i = 0; i < s.size();) {
      const std::size_t r = copies_at(s, i, unit);
      const Sym left = i == 0 ? kRunBoundary : s[i - 1];
      const Sym right = i + r * n >= s.size() ? kRunBoundary : s[i + r * n];
      if (r >= 2 || (r == 1 && lefts.contains(left) && rights.contains(right))) {
        out.push_back(p);
        record.counts.push_back(r);
        i += r * n;
      } else if (r == 1) {
        out.push_back(x);
        i += n;
      } else {
        out.push_back(s[i++]);
      }
    }
    s = std::move(out);
  }
}

}  // namespace

bool RunFolding::consecutive_counts() const {
  for (const FoldedUnit& u : units)
    for (std::size_t c : u.counts)
      if (std::find(u.counts.begin(), u.counts.end(), c + 1) != u.counts.end()) return true;
  return false;
}

std::optional<RunFolding> fold_runs(const grammar::Corpus& corpus, std::size_t max_unit,
                                    int max_folds) {
  std::vector<Rhs> seqs(corpus.sequences.begin(), corpus.sequences.end());
  RunFolding out;
  out.grammar.rules.emplace_back();  // START
  for (int f = 0; f < max_folds; ++f) {
    const Rhs unit = shortest_tandem_unit(seqs, max_unit);
    if (unit.empty()) break;
    Sym x = unit[0];
    if (unit.size() > 1) {
      x = nonterminal_sym(static_cast<std::uint32_t>(out.grammar.rules.size()));
      out.grammar.rules.push_back({unit});
    }
    const Sym p = nonterminal_sym(static_cast<std::uint32_t>(out.grammar.rules.size()));
    out.grammar.rules.push_back({Rhs{x, p}, Rhs{x}});  // P -> X P | X
    out.units.push_back({unit, {}});
    fold_unit(seqs, unit, x, p, out.units.back());
  }
  if (out.units.empty()) return std::nullopt;
  std::sort(seqs.begin(), seqs.end());
  seqs.erase(std::unique(seqs.begin(), seqs.end()), seqs.end());
  out.grammar.rules[0] = std::move(seqs);
  return out;
}

}  // namespace mpg::induce
