// SPDX-License-Identifier: Apache-2.0
// Repetitions read off the demonstrations: tandem runs of units folded innermost first
// (grammar/induce/run_folding.hpp).
#include "grammar/induce/run_folding.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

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
void fold_unit(std::vector<Rhs>& seqs, const Rhs& unit, Sym x, Sym p, bool every_copy,
               FoldedUnit& record) {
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
      if (r >= 2 || (r == 1 && (every_copy || (lefts.contains(left) && rights.contains(right))))) {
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

// The longest two demonstrations' differing middles may be, in symbols.
constexpr std::size_t kMaxMiddle = 32;

// The middles u and v of every two distinct demonstrations p u s and p v s (p and s their
// longest common prefix and suffix, u and v non-empty), grouped by their context: the symbols
// just before and after (kRunBoundary at an end). Middles of one context are substitutable.
std::map<std::pair<Sym, Sym>, std::set<Rhs>> substitutable_middles(const std::vector<Rhs>& seqs) {
  std::map<std::pair<Sym, Sym>, std::set<Rhs>> out;
  for (std::size_t i = 0; i < seqs.size(); ++i)
    for (std::size_t j = i + 1; j < seqs.size(); ++j) {
      const Rhs& a = seqs[i];
      const Rhs& b = seqs[j];
      const std::size_t n = std::min(a.size(), b.size());
      std::size_t pre = 0;
      while (pre < n && a[pre] == b[pre]) ++pre;
      std::size_t suf = 0;
      while (suf < n - pre && a[a.size() - 1 - suf] == b[b.size() - 1 - suf]) ++suf;
      const std::size_t lu = a.size() - pre - suf, lv = b.size() - pre - suf;
      if (lu == 0 || lv == 0 || lu > kMaxMiddle || lv > kMaxMiddle) continue;
      const Sym left = pre == 0 ? kRunBoundary : a[pre - 1];
      const Sym right = suf == 0 ? kRunBoundary : a[a.size() - suf];
      auto& middles = out[{left, right}];
      const auto at = [&](const Rhs& s) { return s.begin() + static_cast<std::ptrdiff_t>(pre); };
      middles.emplace(at(a), at(a) + static_cast<std::ptrdiff_t>(lu));
      middles.emplace(at(b), at(b) + static_cast<std::ptrdiff_t>(lv));
    }
  return out;
}

// The atoms of s's segmentation into `atoms` (indices, in order), empty when there is none.
std::vector<std::size_t> segmentation(const Rhs& s, const std::vector<Rhs>& atoms) {
  constexpr std::size_t kUnreached = static_cast<std::size_t>(-1);
  std::vector<std::size_t> last(s.size() + 1, kUnreached);  // the atom that ends at i
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && last[i] == kUnreached) continue;
    for (std::size_t k = 0; k < atoms.size(); ++k)
      if (unit_at(s, i, atoms[k]) && last[i + atoms[k].size()] == kUnreached)
        last[i + atoms[k].size()] = k;
  }
  std::vector<std::size_t> out;
  for (std::size_t i = s.size(); i > 0 && last[i] != kUnreached; i -= atoms[last[i]].size())
    out.push_back(last[i]);
  std::size_t covered = 0;
  for (std::size_t k : out) covered += atoms[k].size();
  if (covered != s.size()) return {};
  std::reverse(out.begin(), out.end());
  return out;
}

// The atoms of one context's middles, shortest first: a middle that is a concatenation of
// atoms found so far is a run of them, any other (of at most max_unit symbols) an atom. Empty
// unless some middle is a run of two distinct atoms and no atom is a prefix of another.
std::vector<Rhs> choice_atoms(const std::set<Rhs>& middles, std::size_t max_unit) {
  std::vector<Rhs> members(middles.begin(), middles.end());
  std::stable_sort(members.begin(), members.end(),
                   [](const Rhs& a, const Rhs& b) { return a.size() < b.size(); });
  std::vector<Rhs> atoms;
  bool mixed_run = false;
  for (const Rhs& m : members) {
    const std::vector<std::size_t> seg = segmentation(m, atoms);
    if (seg.size() >= 2) {
      mixed_run = mixed_run || std::set<std::size_t>(seg.begin(), seg.end()).size() >= 2;
    } else if (seg.empty() && m.size() <= max_unit) {
      atoms.push_back(m);
    }
  }
  for (const Rhs& a : atoms)
    for (const Rhs& b : atoms)
      if (&a != &b && a.size() <= b.size() && std::equal(a.begin(), a.end(), b.begin())) return {};
  if (!mixed_run || atoms.size() < 2) return {};
  return atoms;
}

// The atom that occurs at s[i] (at most one: no atom is a prefix of another), or atoms.size().
std::size_t atom_at(const Rhs& s, std::size_t i, const std::vector<Rhs>& atoms) {
  for (std::size_t k = 0; k < atoms.size(); ++k)
    if (unit_at(s, i, atoms[k])) return k;
  return atoms.size();
}

// The maximal run of atoms from s[i] (their indices; empty when no atom occurs there), and in
// `end` the position after it.
std::vector<std::size_t> atom_run(const Rhs& s, std::size_t i, const std::vector<Rhs>& atoms,
                                  std::size_t& end) {
  std::vector<std::size_t> run;
  for (std::size_t k = atom_at(s, i, atoms); k < atoms.size(); k = atom_at(s, i, atoms)) {
    run.push_back(k);
    i += atoms[k].size();
  }
  end = i;
  return run;
}

// A unit that is a choice of atoms, and the symbols its runs of two or more cover.
struct ChoiceUnit {
  std::vector<Rhs> atoms;
  std::size_t coverage = 0;
};

// The runs of two or more atoms in `seqs`, and whether they show no fixed order: two distinct
// atoms occur in both orders (d before e in one run, e before d in one). Runs that fit one order
// of the atoms (a b then c d, never c d then a b; f f then g h i) are read as a sequence of
// optional steps or repetitions of one atom each (fold_runs), not as a repetition of the choice.
ChoiceUnit choice_unit(const std::vector<Rhs>& seqs, std::vector<Rhs> atoms, bool& unordered) {
  ChoiceUnit out{std::move(atoms), 0};
  std::set<std::pair<std::size_t, std::size_t>> before;  // (x, y): x shown before y in a run
  unordered = false;
  for (const Rhs& s : seqs)
    for (std::size_t i = 0; i < s.size();) {
      std::size_t end = i;
      const std::vector<std::size_t> run = atom_run(s, i, out.atoms, end);
      if (run.size() < 2) {
        i = run.empty() ? i + 1 : end;
        continue;
      }
      out.coverage += end - i;
      for (std::size_t a = 0; a < run.size(); ++a)
        for (std::size_t b = a + 1; b < run.size(); ++b) {
          if (run[a] == run[b]) continue;
          unordered = unordered || before.contains({run[b], run[a]});
          before.emplace(run[a], run[b]);
        }
      i = end;
    }
  return out;
}

// The choice unit whose runs cover most symbols (ties: the first context), among the contexts
// whose middles hold a run of two distinct atoms shown in no fixed order.
std::optional<ChoiceUnit> best_choice_unit(const std::vector<Rhs>& seqs, std::size_t max_unit) {
  std::optional<ChoiceUnit> best;
  for (const auto& [context, middles] : substitutable_middles(seqs)) {
    std::vector<Rhs> atoms = choice_atoms(middles, max_unit);
    if (atoms.empty()) continue;
    bool unordered = false;
    ChoiceUnit c = choice_unit(seqs, std::move(atoms), unordered);
    if (unordered && (!best || c.coverage > best->coverage)) best = std::move(c);
  }
  return best;
}

// Replaces the runs of the atoms by `p` as fold_unit does for one unit: every run of two or
// more, and a single atom whose neighbours each occur beside such a run; records the counts.
void fold_choice(std::vector<Rhs>& seqs, const std::vector<Rhs>& atoms, Sym p, FoldedUnit& record) {
  std::set<Sym> lefts, rights;
  for (const Rhs& s : seqs)
    for (std::size_t i = 0, end = 0; i < s.size(); i = std::max(i + 1, end))
      if (atom_run(s, i, atoms, end).size() >= 2) {
        lefts.insert(i == 0 ? kRunBoundary : s[i - 1]);
        rights.insert(end == s.size() ? kRunBoundary : s[end]);
      }
  for (Rhs& s : seqs) {
    Rhs out;
    for (std::size_t i = 0; i < s.size();) {
      std::size_t end = i;
      const std::size_t r = atom_run(s, i, atoms, end).size();
      const Sym left = i == 0 ? kRunBoundary : s[i - 1];
      const Sym right = end >= s.size() ? kRunBoundary : s[end];
      if (r >= 2 || (r == 1 && lefts.contains(left) && rights.contains(right))) {
        out.push_back(p);
        record.counts.push_back(r);
        i = end;
      } else if (r == 1) {
        out.insert(out.end(), s.begin() + static_cast<std::ptrdiff_t>(i),
                   s.begin() + static_cast<std::ptrdiff_t>(end));
        i = end;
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

namespace {

// Folds exact tandem units of `seqs` into `out` until none repeats (see fold_runs).
void fold_tandems(std::vector<Rhs>& seqs, RunFolding& out, std::size_t max_unit, int max_folds,
                  bool every_copy) {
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
    fold_unit(seqs, unit, x, p, every_copy, out.units.back());
  }
}

// START → the distinct folded strings; nullopt when nothing was folded.
std::optional<RunFolding> finish_folding(std::vector<Rhs> seqs, RunFolding out) {
  if (out.units.empty()) return std::nullopt;
  std::sort(seqs.begin(), seqs.end());
  seqs.erase(std::unique(seqs.begin(), seqs.end()), seqs.end());
  out.grammar.rules[0] = std::move(seqs);
  return out;
}

}  // namespace

std::optional<RunFolding> fold_runs(const grammar::Corpus& corpus, std::size_t max_unit,
                                    int max_folds, bool every_copy) {
  std::vector<Rhs> seqs(corpus.sequences.begin(), corpus.sequences.end());
  RunFolding out;
  out.grammar.rules.emplace_back();  // START
  fold_tandems(seqs, out, max_unit, max_folds, every_copy);
  return finish_folding(std::move(seqs), std::move(out));
}

std::optional<RunFolding> fold_choice_runs(const grammar::Corpus& corpus, std::size_t max_unit,
                                           int max_folds) {
  std::vector<Rhs> seqs(corpus.sequences.begin(), corpus.sequences.end());
  const std::optional<ChoiceUnit> choice = best_choice_unit(seqs, max_unit);
  if (!choice) return std::nullopt;
  RunFolding out;
  out.grammar.rules.emplace_back();  // START
  const Sym c = nonterminal_sym(1);
  out.grammar.rules.push_back(choice->atoms);  // C -> u_1 | … | u_k
  const Sym p = nonterminal_sym(2);
  out.grammar.rules.push_back({Rhs{c, p}, Rhs{c}});  // P -> C P | C
  out.units.push_back({Rhs{c}, {}});
  fold_choice(seqs, choice->atoms, p, out.units.back());
  fold_tandems(seqs, out, max_unit, max_folds - 1, false);
  return finish_folding(std::move(seqs), std::move(out));
}

}  // namespace mpg::induce
