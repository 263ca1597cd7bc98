// SPDX-License-Identifier: Apache-2.0
// The generalising moves repeat and factor of the inducer's polish (grammar/induce/).
#include "grammar/induce/generalise.hpp"

#include <algorithm>
#include <cstdint>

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

// `g` without the rules that START no longer reaches, the others renumbered in order.
InductionGrammar without_unreachable(const InductionGrammar& g) {
  const std::size_t n = g.rules.size();
  std::vector<char> seen(n, 0);
  std::vector<std::uint32_t> stack{0};
  seen[0] = 1;
  while (!stack.empty()) {
    const std::uint32_t k = stack.back();
    stack.pop_back();
    for (const Rhs& p : g.rules[k])
      for (Sym s : p)
        if (is_nonterminal_sym(s) && !seen[nonterminal_index(s)]) {
          seen[nonterminal_index(s)] = 1;
          stack.push_back(nonterminal_index(s));
        }
  }
  std::vector<std::uint32_t> index(n, 0);
  std::uint32_t next = 0;
  for (std::uint32_t k = 0; k < n; ++k)
    if (seen[k]) index[k] = next++;
  InductionGrammar out;
  out.rules.reserve(next);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (!seen[k]) continue;
    std::vector<Rhs> rule = g.rules[k];
    for (Rhs& p : rule)
      for (Sym& s : p)
        if (is_nonterminal_sym(s)) s = nonterminal_sym(index[nonterminal_index(s)]);
    out.rules.push_back(std::move(rule));
  }
  return out;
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

std::optional<InductionGrammar> apply_unit_choice(const InductionGrammar& grammar,
                                                  std::uint32_t k) {
  if (k == 0 || k >= grammar.rules.size()) return std::nullopt;
  const Sym p = nonterminal_sym(k);
  const std::vector<Rhs>& rule = grammar.rules[k];
  for (const bool right : {true, false}) {
    // The productions must be exactly {s P, s : s ∈ S} (P s with `right` false), |S| ≥ 2.
    std::vector<Rhs> once, looped;
    bool shaped = true;
    for (const Rhs& r : rule) {
      const auto own = std::count(r.begin(), r.end(), p);
      if (own == 0) {
        once.push_back(r);
      } else if (own == 1 && r.size() >= 2 && (right ? r.back() == p : r.front() == p)) {
        looped.emplace_back(right ? r.begin() : r.begin() + 1, right ? r.end() - 1 : r.end());
      } else {
        shaped = false;
        break;
      }
    }
    std::sort(once.begin(), once.end());
    std::sort(looped.begin(), looped.end());
    if (!shaped || once.size() < 2 || once != looped) continue;
    InductionGrammar g = grammar;
    const Sym u = nonterminal_sym(static_cast<std::uint32_t>(g.rules.size()));
    g.rules[k] = {right ? Rhs{u, p} : Rhs{p, u}, Rhs{u}};
    g.rules.push_back(once);
    return g;
  }
  return std::nullopt;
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

namespace {

// Whether u is a proper prefix (with `right`, suffix) of p.
bool has_affix(const Rhs& p, const Rhs& u, bool right) {
  if (u.empty() || p.size() <= u.size()) return false;
  return right ? std::equal(u.rbegin(), u.rend(), p.rbegin())
               : std::equal(u.begin(), u.end(), p.begin());
}

// p without its affix of n symbols.
Rhs without_affix(const Rhs& p, std::size_t n, bool right) {
  return right ? Rhs(p.begin(), p.end() - static_cast<std::ptrdiff_t>(n))
               : Rhs(p.begin() + static_cast<std::ptrdiff_t>(n), p.end());
}

// u Y (with `right`, Y u).
Rhs with_affix(const Rhs& u, Sym y, bool right) {
  Rhs p;
  if (right) p.push_back(y);
  p.insert(p.end(), u.begin(), u.end());
  if (!right) p.push_back(y);
  return p;
}

// The distinct elements of v, in order of first appearance.
std::vector<Rhs> distinct(std::vector<Rhs> v) {
  std::vector<Rhs> out;
  for (Rhs& p : v)
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(std::move(p));
  return out;
}

}  // namespace

std::optional<InductionGrammar> apply_prefix(const InductionGrammar& grammar, std::uint32_t a,
                                             const Rhs& u, bool right) {
  if (a >= grammar.rules.size()) return std::nullopt;
  std::vector<Rhs> rest, kept;
  for (const Rhs& p : grammar.rules[a]) {
    if (has_affix(p, u, right))
      rest.push_back(without_affix(p, u.size(), right));
    else
      kept.push_back(p);
  }
  rest = distinct(std::move(rest));
  if (rest.size() < 2) return std::nullopt;
  InductionGrammar g = grammar;
  const auto y = static_cast<std::uint32_t>(g.rules.size());
  kept.push_back(with_affix(u, nonterminal_sym(y), right));
  g.rules[a] = std::move(kept);
  g.rules.push_back(std::move(rest));
  return g;
}

std::optional<InductionGrammar> apply_optional(const InductionGrammar& grammar, std::uint32_t a,
                                               const Rhs& r, bool right) {
  if (a >= grammar.rules.size() || r.empty()) return std::nullopt;
  std::vector<Rhs> with, without;
  for (const Rhs& p : grammar.rules[a]) {
    if (has_affix(p, r, right))
      with.push_back(without_affix(p, r.size(), right));
    else if (p == r)
      return std::nullopt;  // r alone: Y would derive ε
    else
      without.push_back(p);
  }
  bool shared = false;
  for (const Rhs& v : with)
    shared = shared || std::find(without.begin(), without.end(), v) != without.end();
  if (!shared) return std::nullopt;
  with.insert(with.end(), without.begin(), without.end());
  InductionGrammar g = grammar;
  const auto y = static_cast<std::uint32_t>(g.rules.size());
  g.rules[a] = {with_affix(r, nonterminal_sym(y), right), Rhs{nonterminal_sym(y)}};
  g.rules.push_back(distinct(std::move(with)));
  return g;
}

std::optional<InductionGrammar> apply_drop(const InductionGrammar& grammar, std::uint32_t a,
                                           std::size_t i) {
  if (a >= grammar.rules.size() || grammar.rules[a].size() < 2 || i >= grammar.rules[a].size())
    return std::nullopt;
  InductionGrammar g = grammar;
  g.rules[a].erase(g.rules[a].begin() + static_cast<std::ptrdiff_t>(i));
  return without_unreachable(g);
}

std::vector<Rhs> affix_domain(const InductionGrammar& grammar, std::uint32_t a, bool right) {
  std::vector<Rhs> out;
  if (a >= grammar.rules.size()) return out;
  for (const Rhs& p : grammar.rules[a])
    for (std::size_t n = 1; n < p.size(); ++n) {
      Rhs u = right ? Rhs(p.end() - static_cast<std::ptrdiff_t>(n), p.end())
                    : Rhs(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n));
      if (std::find(out.begin(), out.end(), u) == out.end()) out.push_back(std::move(u));
    }
  return out;
}

std::optional<InductionGrammar> apply_subsume(const InductionGrammar& grammar, std::uint32_t a,
                                              std::uint32_t b) {
  const std::size_t n = grammar.rules.size();
  if (a == 0 || a == b || a >= n || b >= n) return std::nullopt;
  const Sym sa = nonterminal_sym(a), sb = nonterminal_sym(b);
  InductionGrammar g;
  g.rules.reserve(n - 1);
  bool any = false;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (k == a) continue;
    std::vector<Rhs> rule = grammar.rules[k];
    for (Rhs& p : rule)
      for (Sym& s : p) {
        if (s == sa) {
          s = sb;
          any = true;
        }
        if (is_nonterminal_sym(s) && nonterminal_index(s) > a)
          s = nonterminal_sym(nonterminal_index(s) - 1);
      }
    g.rules.push_back(std::move(rule));
  }
  if (!any) return std::nullopt;
  return without_unreachable(g);
}

std::vector<std::uint32_t> subsume_targets(const InductionGrammar& grammar) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t k = 1; k < grammar.rules.size(); ++k) {
    const Sym sk = nonterminal_sym(k);
    const bool recursive =
        std::any_of(grammar.rules[k].begin(), grammar.rules[k].end(),
                    [&](const Rhs& p) { return std::find(p.begin(), p.end(), sk) != p.end(); });
    if (recursive) out.push_back(k);
  }
  return out;
}

}  // namespace mpg::induce
