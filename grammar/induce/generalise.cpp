// SPDX-License-Identifier: Apache-2.0
// The generalising moves repeat and factor of the inducer's polish (grammar/induce/).
#include "grammar/induce/generalise.hpp"

#include <algorithm>

namespace mpg::grammar {

namespace {

// Whether production p has a run x x.
bool has_double(const Rhs& p, Sym x) {
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (p[i] == x && p[i + 1] == x) return true;
  return false;
}

}  // namespace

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

}  // namespace mpg::grammar
