// SPDX-License-Identifier: Apache-2.0
// Languages and structure checks of the inducer (grammar/induce/); the names are names.cpp.
#include "grammar/induce/induce_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace mpg::induce {

std::vector<std::optional<std::set<Rhs>>> finite_languages(const InductionGrammar& grammar,
                                                           std::size_t max_strings,
                                                           std::size_t max_length) {
  const std::size_t n = grammar.rules.size();
  std::vector<std::optional<std::set<Rhs>>> lang(n);
  std::vector<int> state(n, 0);
  std::function<const std::optional<std::set<Rhs>>&(std::uint32_t)> get =
      [&](std::uint32_t k) -> const std::optional<std::set<Rhs>>& {
    if (state[k] != 0) return lang[k];  // done, or recursive (stays nullopt: infinite)
    state[k] = 1;
    std::set<Rhs> out;
    bool ok = true;
    for (const Rhs& p : grammar.rules[k]) {
      std::set<Rhs> acc{Rhs{}};
      for (Sym s : p) {
        std::set<Rhs> next;
        if (!is_nonterminal_sym(s)) {
          for (Rhs r : acc) {
            r.push_back(s);
            next.insert(std::move(r));
          }
        } else {
          const auto& sub = get(nonterminal_index(s));
          if (!sub) {
            ok = false;
            break;
          }
          for (const Rhs& a : acc)
            for (const Rhs& b : *sub) {
              if (a.size() + b.size() > max_length || next.size() > max_strings) {
                ok = false;
                break;
              }
              Rhs r = a;
              r.insert(r.end(), b.begin(), b.end());
              next.insert(std::move(r));
            }
        }
        if (!ok || next.size() > max_strings) {
          ok = false;
          break;
        }
        acc = std::move(next);
      }
      if (!ok) break;
      out.insert(acc.begin(), acc.end());
      if (out.size() > max_strings) {
        ok = false;
        break;
      }
    }
    if (ok) lang[k] = std::move(out);
    state[k] = 2;
    return lang[k];
  };
  for (std::uint32_t k = 0; k < n; ++k) get(k);
  return lang;
}

bool has_nonterminal_for(const InductionGrammar& grammar, const std::set<Rhs>& language) {
  const auto langs = finite_languages(grammar);
  for (std::size_t k = 1; k < langs.size(); ++k)
    if (langs[k] && *langs[k] == language) return true;
  return false;
}

bool is_complete_action(std::span<const Sym> yield, const ConnectivityRelation& relation) {
  if (relation.category_names.empty() || yield.size() < 2) return false;
  const Sym first = yield.front(), last = yield.back();
  if (is_nonterminal_sym(first) || is_nonterminal_sym(last)) return false;
  if (!relation.connectible[last][first]) return false;
  for (std::uint32_t c : relation.categories[first]) {
    if (!relation.in_category(last, c)) continue;
    bool minimal = true;  // no interior primitive of c returns to the first one already
    for (std::size_t i = 1; i + 1 < yield.size() && minimal; ++i)
      if (relation.in_category(yield[i], c) && relation.connectible[yield[i]][first])
        minimal = false;
    if (minimal) return true;
  }
  return false;
}

int complete_actions(const InductionGrammar& grammar, const ConnectivityRelation& relation) {
  if (relation.category_names.empty()) return 0;
  const auto langs = finite_languages(grammar, 64, 256);
  int n = 0;
  for (std::size_t k = 1; k < langs.size(); ++k) {
    if (!langs[k] || langs[k]->empty()) continue;
    bool all = true;
    for (const Rhs& y : *langs[k]) all = all && is_complete_action(y, relation);
    n += all ? 1 : 0;
  }
  return n;
}

std::size_t longest_production(const InductionGrammar& grammar) {
  std::size_t m = 0;
  for (const auto& rule : grammar.rules)
    for (const Rhs& p : rule) m = std::max(m, p.size());
  return m;
}

}  // namespace mpg::induce
