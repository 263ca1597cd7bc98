// SPDX-License-Identifier: Apache-2.0
// The inducer's compact grammar (grammar/): canonical labelling by colour refinement, hashing,
// duplicate merging, structural validity, the initial grammar of Table 3 and conversion to ir.
#include "grammar/induce/induce_grammar.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_set>

#include "util/mix.hpp"

namespace mpg::induce {

namespace {

/// splitmix64, the portable mixer shared by every stage.
constexpr std::uint64_t mix(std::uint64_t x) {
  return mix64(x);
}

std::uint64_t combine(std::uint64_t h, std::uint64_t v) {
  return mix(h ^ (v + 0x632be59bd9b4e019ull));
}

// Hash of one production under the colours `colour` of the non-terminals.
std::uint64_t production_colour(const Rhs& rhs, const std::vector<std::uint64_t>& colour) {
  std::uint64_t h = 0x51ed270b27ull;
  for (Sym s : rhs)
    h = combine(h, is_nonterminal_sym(s) ? colour[nonterminal_index(s)] ^ 0xa5a5a5a5a5a5ull
                                         : std::uint64_t{s});
  return h;
}

}  // namespace

std::size_t InductionGrammar::production_count() const {
  std::size_t n = 0;
  for (const auto& r : rules) n += r.size();
  return n;
}

std::size_t InductionGrammar::symbol_count() const {
  std::size_t n = 0;
  for (const auto& r : rules)
    for (const Rhs& p : r) n += p.size();
  return n;
}

std::uint64_t hash_grammar(const InductionGrammar& grammar) {
  std::uint64_t h = mix(grammar.rules.size());
  for (const auto& rule : grammar.rules) {
    h = combine(h, 0xfeedull + rule.size());
    for (const Rhs& p : rule) {
      h = combine(h, 0xbeefull + p.size());
      for (Sym s : p) h = combine(h, s);
    }
  }
  return h;
}

CanonicalGrammar canonicalize(const InductionGrammar& grammar) {
  const std::size_t n = grammar.rules.size();
  // Colour refinement: a colour summarises the multiset of productions seen through the
  // colours of the non-terminals they use; START starts with its own colour.
  std::vector<std::uint64_t> colour(n, 0x1234ull), next(n);
  if (n > 0) colour[0] = 0x5678ull;
  std::size_t classes = 0;
  std::vector<std::uint64_t> prods;
  for (std::size_t round = 0; round <= n; ++round) {
    for (std::size_t k = 0; k < n; ++k) {
      prods.clear();
      for (const Rhs& p : grammar.rules[k]) prods.push_back(production_colour(p, colour));
      std::sort(prods.begin(), prods.end());
      std::uint64_t h = combine(colour[k], prods.size());
      for (std::uint64_t v : prods) h = combine(h, v);
      next[k] = h;
    }
    colour.swap(next);
    std::vector<std::uint64_t> sorted = colour;
    std::sort(sorted.begin(), sorted.end());
    const auto distinct =
        static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (distinct == classes && round > 0) break;
    classes = distinct;
  }
  // Breadth-first numbering from START, productions visited in colour order.
  constexpr std::uint32_t kUnset = UINT32_MAX;
  std::vector<std::uint32_t> new_id(n, kUnset);
  std::vector<std::uint32_t> order;
  if (n > 0) {
    new_id[0] = 0;
    order.push_back(0);
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  for (std::size_t head = 0; head < order.size(); ++head) {
    const auto& rule = grammar.rules[order[head]];
    keyed.clear();
    for (std::uint32_t i = 0; i < rule.size(); ++i)
      keyed.emplace_back(production_colour(rule[i], colour), i);
    std::sort(keyed.begin(), keyed.end());
    for (const auto& [key, i] : keyed)
      for (Sym s : rule[i]) {
        if (!is_nonterminal_sym(s)) continue;
        const std::uint32_t k = nonterminal_index(s);
        if (k < n && new_id[k] == kUnset) {
          new_id[k] = static_cast<std::uint32_t>(order.size());
          order.push_back(k);
        }
      }
  }
  CanonicalGrammar out;
  out.grammar.rules.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    auto& rule = out.grammar.rules[i];
    rule = grammar.rules[order[i]];
    for (Rhs& p : rule)
      for (Sym& s : p)
        if (is_nonterminal_sym(s)) s = nonterminal_sym(new_id[nonterminal_index(s)]);
    std::sort(rule.begin(), rule.end());
  }
  out.hash = hash_grammar(out.grammar);
  out.relabel = std::move(new_id);
  return out;
}

Deduplicated dedup(const InductionGrammar& grammar) {
  Deduplicated d;
  d.grammar.rules.resize(grammar.rules.size());
  std::uint32_t base = 0;
  for (std::size_t k = 0; k < grammar.rules.size(); ++k) {
    const auto& rule = grammar.rules[k];
    auto& out = d.grammar.rules[k];
    for (const Rhs& p : rule) {
      const auto it = std::find(out.begin(), out.end(), p);
      if (it == out.end()) {
        d.production_map.push_back(base + static_cast<std::uint32_t>(out.size()));
        out.push_back(p);
      } else {
        d.production_map.push_back(base + static_cast<std::uint32_t>(it - out.begin()));
      }
      d.multiplicity.push_back(static_cast<std::uint32_t>(std::count(rule.begin(), rule.end(), p)));
    }
    base += static_cast<std::uint32_t>(out.size());
  }
  return d;
}

bool is_valid(const InductionGrammar& grammar, std::size_t alphabet_size) {
  const std::size_t n = grammar.rules.size();
  if (n == 0 || grammar.rules[0].empty()) return false;
  for (const auto& rule : grammar.rules) {
    if (rule.empty()) return false;
    for (const Rhs& p : rule) {
      if (p.empty()) return false;
      for (Sym s : p)
        if (is_nonterminal_sym(s) ? nonterminal_index(s) >= n : s >= alphabet_size) return false;
    }
  }
  // Reachable from START.
  std::vector<char> reached(n, 0);
  std::vector<std::uint32_t> stack{0};
  reached[0] = 1;
  while (!stack.empty()) {
    const std::uint32_t k = stack.back();
    stack.pop_back();
    for (const Rhs& p : grammar.rules[k])
      for (Sym s : p)
        if (is_nonterminal_sym(s) && !reached[nonterminal_index(s)]) {
          reached[nonterminal_index(s)] = 1;
          stack.push_back(nonterminal_index(s));
        }
  }
  if (std::find(reached.begin(), reached.end(), 0) != reached.end()) return false;
  // Productive: least fixpoint.
  std::vector<char> productive(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (productive[k]) continue;
      for (const Rhs& p : grammar.rules[k]) {
        const bool ok = std::all_of(p.begin(), p.end(), [&](Sym s) {
          return !is_nonterminal_sym(s) || productive[nonterminal_index(s)];
        });
        if (ok) {
          productive[k] = 1;
          changed = true;
          break;
        }
      }
    }
  }
  if (std::find(productive.begin(), productive.end(), 0) != productive.end()) return false;
  // No unit cycle: the unit graph A → B (A has production exactly B) must be acyclic.
  std::vector<std::vector<std::uint32_t>> unit(n);
  for (std::size_t k = 0; k < n; ++k)
    for (const Rhs& p : grammar.rules[k])
      if (p.size() == 1 && is_nonterminal_sym(p[0])) unit[k].push_back(nonterminal_index(p[0]));
  std::vector<char> state(n, 0);  // 0 new, 1 on stack, 2 done
  for (std::uint32_t root = 0; root < n; ++root) {
    if (state[root]) continue;
    std::vector<std::pair<std::uint32_t, std::size_t>> dfs{{root, 0}};
    state[root] = 1;
    while (!dfs.empty()) {
      auto& [k, i] = dfs.back();
      if (i < unit[k].size()) {
        const std::uint32_t m = unit[k][i++];
        if (state[m] == 1) return false;
        if (state[m] == 0) {
          state[m] = 1;
          dfs.emplace_back(m, 0);
        }
      } else {
        state[k] = 2;
        dfs.pop_back();
      }
    }
  }
  return true;
}

InductionGrammar initial_grammar(const grammar::Corpus& corpus) {
  InductionGrammar g;
  g.rules.resize(1 + corpus.sequences.size());
  for (std::size_t i = 0; i < corpus.sequences.size(); ++i) {
    g.rules[0].push_back(Rhs{nonterminal_sym(static_cast<std::uint32_t>(i + 1))});
    g.rules[i + 1].push_back(Rhs(corpus.sequences[i].begin(), corpus.sequences[i].end()));
  }
  return g;
}

std::size_t occurrences(const InductionGrammar& grammar, std::uint32_t k) {
  const Sym target = nonterminal_sym(k);
  std::size_t n = 0;
  for (const auto& rule : grammar.rules)
    for (const Rhs& p : rule) n += static_cast<std::size_t>(std::count(p.begin(), p.end(), target));
  return n;
}

ir::Grammar to_ir(const InductionGrammar& grammar, std::span<const ir::SymbolId> nonterminal_ids,
                  std::span<const double> log_probs) {
  ir::Grammar g;
  g.start = nonterminal_ids[0];
  std::size_t flat = 0;
  for (std::size_t k = 0; k < grammar.rules.size(); ++k) {
    ir::Rule rule;
    rule.lhs = nonterminal_ids[k];
    const double uniform = -std::log(static_cast<double>(grammar.rules[k].size()));
    for (const Rhs& p : grammar.rules[k]) {
      ir::Production prod;
      prod.rhs.reserve(p.size());
      for (Sym s : p)
        prod.rhs.push_back(is_nonterminal_sym(s) ? nonterminal_ids[nonterminal_index(s)] : s);
      prod.log_prob = log_probs.empty() ? uniform : log_probs[flat];
      ++flat;
      rule.productions.push_back(std::move(prod));
    }
    g.rules.push_back(std::move(rule));
  }
  return g;
}

Expected<InductionGrammar> from_ir(const ir::SymbolTable& symbols, const ir::Grammar& grammar,
                                   std::span<const std::string> alphabet,
                                   std::vector<double>* log_probs) {
  std::vector<std::uint32_t> index(symbols.size(), UINT32_MAX);
  std::vector<const ir::Rule*> order;
  const ir::Rule* start = grammar.find_rule(grammar.start);
  if (!start) return Error{"the start symbol has no productions"};
  order.push_back(start);
  for (const ir::Rule& r : grammar.rules)
    if (&r != start) order.push_back(&r);
  for (std::uint32_t k = 0; k < order.size(); ++k) index[order[k]->lhs] = k;
  InductionGrammar g;
  g.rules.resize(order.size());
  if (log_probs) log_probs->clear();
  for (std::uint32_t k = 0; k < order.size(); ++k)
    for (const ir::Production& p : order[k]->productions) {
      Rhs rhs;
      for (ir::SymbolId s : p.rhs) {
        if (symbols.is_terminal(s)) {
          const auto it = std::find(alphabet.begin(), alphabet.end(), symbols.name(s));
          if (it == alphabet.end())
            return Error{"terminal '" + symbols.name(s) +
                         "' is not in the demonstrations' alphabet"};
          rhs.push_back(static_cast<Sym>(it - alphabet.begin()));
        } else {
          if (index[s] == UINT32_MAX)
            return Error{"non-terminal '" + symbols.name(s) + "' has no productions"};
          rhs.push_back(nonterminal_sym(index[s]));
        }
      }
      g.rules[k].push_back(std::move(rhs));
      if (log_probs) log_probs->push_back(p.log_prob);
    }
  return g;
}

std::optional<grammar::CompiledGrammar> compile_induction_grammar(
    const InductionGrammar& grammar, std::size_t alphabet, std::span<const double> log_probs) {
  ir::SymbolTable symbols;
  for (std::size_t t = 0; t < alphabet; ++t)
    symbols.intern(fmt::format("t{}", t), ir::SymbolKind::Terminal);
  std::vector<ir::SymbolId> ids;
  for (std::size_t k = 0; k < grammar.rules.size(); ++k)
    ids.push_back(symbols.intern(fmt::format("N{}", k), ir::SymbolKind::NonTerminal));
  auto c = grammar::CompiledGrammar::compile(symbols, to_ir(grammar, ids, log_probs));
  if (!c) return std::nullopt;
  return std::move(*c);
}

std::vector<bool> name_rules(const InductionGrammar& grammar) {
  std::vector<std::uint32_t> uses(grammar.rules.size(), 0);
  std::vector<std::uint32_t> user(grammar.rules.size(), 0);
  for (std::uint32_t a = 0; a < grammar.rules.size(); ++a)
    for (const Rhs& p : grammar.rules[a])
      for (Sym s : p)
        if (is_nonterminal_sym(s) && nonterminal_index(s) < uses.size()) {
          ++uses[nonterminal_index(s)];
          user[nonterminal_index(s)] = a;
        }
  std::vector<bool> names(grammar.rules.size(), false);
  for (std::uint32_t b = 1; b < grammar.rules.size(); ++b)
    names[b] = grammar.rules[b].size() == 1 && uses[b] == 1 && user[b] != b;
  return names;
}

}  // namespace mpg::induce
