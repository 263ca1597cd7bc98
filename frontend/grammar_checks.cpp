// SPDX-License-Identifier: Apache-2.0
// Reachability and productivity of the checked rules, with the root cause first: a production
// that names an undefined symbol counts as written (the symbol as its did-you-mean candidate
// for reachability, as a terminal for productivity), so a rule that is unreachable or
// unproductive only because of the undefined symbol is not reported again; the symbol's error
// says, in a note, which rules it leaves unreachable or without a string of terminals.
#include <fmt/format.h>
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "frontend/checker.hpp"

namespace mpg::frontend {
namespace {

/// The symbols reachable from `start` through the rules' productions and, with `broken`, from
/// the left-hand side of each broken production to its undefined symbols' candidates.
std::vector<bool> reachable(const ir::Grammar& g, std::size_t n,
                            const std::vector<BrokenProduction>* broken) {
  std::vector<std::vector<ir::SymbolId>> next(n);
  for (const ir::Rule& r : g.rules)
    for (const ir::Production& p : r.productions)
      next[r.lhs].insert(next[r.lhs].end(), p.rhs.begin(), p.rhs.end());
  if (broken)
    for (const BrokenProduction& b : *broken) {
      std::vector<ir::SymbolId>& to = next[g.rules[b.rule].lhs];
      to.insert(to.end(), b.guesses.begin(), b.guesses.end());
    }
  std::vector<bool> reached(n, false);
  std::vector<ir::SymbolId> work{g.start};
  reached[g.start] = true;
  while (!work.empty()) {
    ir::SymbolId s = work.back();
    work.pop_back();
    for (ir::SymbolId x : next[s])
      if (!reached[x]) {
        reached[x] = true;
        work.push_back(x);
      }
  }
  return reached;
}

/// Productivity, the least fixpoint of "some production has only productive symbols", by
/// counting each production's not-yet-productive symbols (linear, not one pass per level).
/// The productions of `skipped` (rule, production) do not count.
std::vector<bool> productive(const ir::Program& program, std::size_t n,
                             const std::vector<std::pair<std::size_t, std::size_t>>& skipped) {
  const ir::Grammar& g = program.grammar;
  std::vector<const ir::Production*> productions;
  std::vector<ir::SymbolId> lhs;
  for (std::size_t ri = 0; ri < g.rules.size(); ++ri)
    for (std::size_t k = 0; k < g.rules[ri].productions.size(); ++k)
      if (!std::binary_search(skipped.begin(), skipped.end(), std::pair{ri, k})) {
        productions.push_back(&g.rules[ri].productions[k]);
        lhs.push_back(g.rules[ri].lhs);
      }
  std::vector<bool> done(n, false);
  std::vector<std::vector<std::size_t>> uses(n);
  std::vector<std::size_t> pending(productions.size());
  std::vector<ir::SymbolId> ready;
  auto mark = [&](ir::SymbolId s) {
    if (done[s]) return;
    done[s] = true;
    ready.push_back(s);
  };
  for (ir::SymbolId s = 0; s < n; ++s)
    if (program.symbols.is_terminal(s)) mark(s);
  for (std::size_t k = 0; k < productions.size(); ++k) {
    pending[k] = productions[k]->rhs.size();
    for (ir::SymbolId x : productions[k]->rhs) uses[x].push_back(k);
    if (pending[k] == 0) mark(lhs[k]);
  }
  while (!ready.empty()) {
    ir::SymbolId s = ready.back();
    ready.pop_back();
    for (std::size_t k : uses[s])
      if (--pending[k] == 0) mark(lhs[k]);
  }
  return done;
}

/// "'B', 'A' and 2 more": at most five names.
std::string name_list(const ir::SymbolTable& symbols, const std::vector<ir::SymbolId>& ids) {
  constexpr std::size_t kShown = 5;
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < kShown; ++i) {
    if (i > 0) out += i + 1 == ids.size() ? " and " : ", ";
    out += fmt::format("'{}'", symbols.name(ids[i]));
  }
  if (ids.size() > kShown) out += fmt::format(" and {} more", ids.size() - kShown);
  return out;
}

/// The note on the first stored undefined-symbol error: what stays broken until it is defined.
void add_knock_on_note(const ir::SymbolTable& symbols, const std::vector<BrokenProduction>& broken,
                       const std::vector<ir::SymbolId>& unreachable,
                       const std::vector<ir::SymbolId>& unproductive, Diagnostics& diagnostics) {
  if (unreachable.empty() && unproductive.empty()) return;
  std::vector<std::string> parts;
  if (!unproductive.empty())
    parts.push_back(fmt::format("{} derive{} no string of terminals",
                                name_list(symbols, unproductive),
                                unproductive.size() == 1 ? "s" : ""));
  if (!unreachable.empty())
    parts.push_back(fmt::format("{} {} unreachable", name_list(symbols, unreachable),
                                unreachable.size() == 1 ? "is" : "are"));
  for (const BrokenProduction& b : broken)
    if (Diagnostic* root = diagnostics.stored(b.diagnostic)) {
      root->notes.push_back({{},
                             fmt::format("until {} defined, {}",
                                         broken.size() == 1 ? "it is" : "the undefined symbols are",
                                         fmt::join(parts, ", and "))});
      return;
    }
}

}  // namespace

void check_reachable_productive(const ir::Program& program, const std::vector<bool>& written,
                                const std::vector<BrokenProduction>& broken,
                                Diagnostics& diagnostics) {
  const ir::Grammar& g = program.grammar;
  if (g.start == ir::kNoSymbol) return;
  const std::size_t n = program.symbols.size();
  const ir::SymbolTable& symbols = program.symbols;
  // A generated rule (a group, a repetition) is unreachable or unproductive only when the rule
  // it was written in is, which is reported.
  const std::vector<bool> meant = reachable(g, n, &broken);
  const std::vector<bool> reached = broken.empty() ? meant : reachable(g, n, nullptr);
  std::vector<ir::SymbolId> unreachable, unproductive;  // because of an undefined symbol
  for (std::size_t ri = 0; ri < g.rules.size(); ++ri) {
    const ir::Rule& r = g.rules[ri];
    if (reached[r.lhs] || !written[ri]) continue;
    if (meant[r.lhs]) {
      unreachable.push_back(r.lhs);
      continue;
    }
    diagnostics.warning(Warning::Unreachable, r.range,
                        fmt::format("'{}' is unreachable from the start symbol '{}'",
                                    symbols.name(r.lhs), symbols.name(g.start)));
  }
  std::vector<std::pair<std::size_t, std::size_t>> skipped;
  skipped.reserve(broken.size());
  for (const BrokenProduction& b : broken) skipped.emplace_back(b.rule, b.production);
  std::sort(skipped.begin(), skipped.end());
  const std::vector<bool> as_written = productive(program, n, {});
  const std::vector<bool> as_checked =
      broken.empty() ? as_written : productive(program, n, skipped);
  for (std::size_t ri = 0; ri < g.rules.size(); ++ri) {
    const ir::Rule& r = g.rules[ri];
    if (as_checked[r.lhs] || !written[ri]) continue;
    if (as_written[r.lhs]) {
      unproductive.push_back(r.lhs);
      continue;
    }
    auto& e = diagnostics.error(r.range, fmt::format("'{}' is unproductive: it derives no string "
                                                     "of terminals",
                                                     symbols.name(r.lhs)));
    e.notes.push_back({{}, "every alternative uses a non-terminal that never ends"});
  }
  add_knock_on_note(symbols, broken, unreachable, unproductive, diagnostics);
}

}  // namespace mpg::frontend
