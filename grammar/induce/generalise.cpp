// SPDX-License-Identifier: Apache-2.0
// The generalising moves repeat and factor of the inducer's polish (grammar/induce/).
#include "grammar/induce/generalise.hpp"

#include <algorithm>

namespace mpg::induce {

namespace {

// Whether production p has a run x x.
bool has_double(const Rhs& p, Sym x) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (p[i] == x && p[i + 1] == x) return true;
  return false;
}

// Whether rule k is S⁺ written right-recursively: its productions are exactly {s P, s : s ∈ S}.
bool is_plus_rule(const std::vector<Rhs>& rule, Sym p) {
  std::vector<Sym> once, looped;
  for (const Rhs& r : rule) {
    if (r.size() == 1 && r[0] != p)
      once.push_back(r[0]);
    else if (r.size() == 2 && r[1] == p && r[0] != p)
      looped.push_back(r[0]);
    else
      return false;
  }
  std::sort(once.begin(), once.end());
  std::sort(looped.begin(), looped.end());
  return !once.empty() && once == looped;
}

}  // namespace

std::optional<InductionGrammar> absorb_repetitions(const InductionGrammar& grammar) {
  InductionGrammar g = grammar;
  bool changed = false;
  for (std::uint32_t k = 1; k < g.rules.size(); ++k) {
    const Sym p = nonterminal_sym(k);
    std::vector<Sym> units;
    if (!is_plus_rule(g.rules[k], p)) continue;
    for (const Rhs& r : g.rules[k])
      if (r.size() == 1) units.push_back(r[0]);
    for (std::uint32_t a = 0; a < g.rules.size(); ++a) {
      if (a == k) continue;
      for (Rhs& r : g.rules[a]) {
        Rhs out;
        for (Sym s : r) {
          const bool unit = std::find(units.begin(), units.end(), s) != units.end();
          if (!out.empty() && out.back() == p && (s == p || unit)) continue;  // P P, P s
          if (s == p && !out.empty() &&
              std::find(units.begin(), units.end(), out.back()) != units.end())
            out.back() = p;  // s P
          else
            out.push_back(s);
        }
        changed = changed || out.size() != r.size();
        r = std::move(out);
      }
      std::sort(g.rules[a].begin(), g.rules[a].end());
      g.rules[a].erase(std::unique(g.rules[a].begin(), g.rules[a].end()), g.rules[a].end());
    }
  }
  if (!changed) return std::nullopt;
  return g;
}

std::vector<Sym> repeat_domain(const InductionGrammar& grammar) {
  std::vector<Sym> out;
  for (const auto& rule : grammar.rules)
    for (const Rhs& p : rule)
      for (std::size_t i = 0; i + 1 < p.size(); ++i)
        if (p[i] == p[i + 1] && std::find(out.begin(), out.end(), p[i]) == out.end())
          out.push_back(p[i]);
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<InductionGrammar> apply_repeat(const InductionGrammar& grammar, Sym x,
                                             bool all_runs) {
  InductionGrammar g = grammar;
  const Sym p_sym = nonterminal_sym(static_cast<std::uint32_t>(g.rules.size()));
  bool any = false;
  for (auto& rule : g.rules) {
    const bool rule_has =
        std::any_of(rule.begin(), rule.end(), [&](const Rhs& p) { return has_double(p, x); });
    if (!rule_has) continue;
    for (Rhs& p : rule) {
      Rhs out;
      for (std::size_t i = 0; i < p.size();) {
        std::size_t j = i;
        while (j < p.size() && p[j] == x) ++j;
        const std::size_t run = j - i;
        if (run >= 2 || (run == 1 && all_runs)) {
          out.push_back(p_sym);
          any = any || run >= 2;
          i = j;
        } else {
          out.push_back(p[i++]);
        }
      }
      p = std::move(out);
    }
  }
  if (!any) return std::nullopt;
  g.rules.push_back({Rhs{x, p_sym}, Rhs{x}});  // P -> x P | x
  return g;
}

std::optional<InductionGrammar> apply_factor(const InductionGrammar& grammar, std::uint32_t a) {
  if (a >= grammar.rules.size()) return std::nullopt;
  std::vector<Rhs> prods = grammar.rules[a];
  std::sort(prods.begin(), prods.end());
  prods.erase(std::unique(prods.begin(), prods.end()), prods.end());
  if (prods.size() < 2) return std::nullopt;
  const std::size_t n = prods[0].size();
  if (n < 2) return std::nullopt;
  for (const Rhs& p : prods)
    if (p.size() != n) return std::nullopt;
  InductionGrammar g = grammar;
  Rhs product;
  std::size_t varying = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Sym> choices;
    for (const Rhs& p : prods)
      if (std::find(choices.begin(), choices.end(), p[i]) == choices.end()) choices.push_back(p[i]);
    if (choices.size() == 1) {
      product.push_back(choices[0]);
      continue;
    }
    ++varying;
    std::sort(choices.begin(), choices.end());
    const auto y = static_cast<std::uint32_t>(g.rules.size());
    product.push_back(nonterminal_sym(y));
    std::vector<Rhs> rule;
    rule.reserve(choices.size());
    for (Sym s : choices) rule.push_back(Rhs{s});
    g.rules.push_back(std::move(rule));
  }
  if (varying < 2) return std::nullopt;  // one varying position: a plain merge of the choices
  g.rules[a] = {product};
  return g;
}

}  // namespace mpg::induce
