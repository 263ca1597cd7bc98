// SPDX-License-Identifier: Apache-2.0
// Demonstrated recursion: the successions of a recursive rule's iterations in the parse trees of
// the demonstrations, and whether they go round one loop (docs/induction.md, "Demonstrated
// recursion").
#include "grammar/induce/recursion_support.hpp"

#include <algorithm>
#include <map>

#include "grammar/earley.hpp"
#include "grammar/induce/induce.hpp"

namespace mpg::induce {

std::vector<std::uint32_t> recursive_rules(const InductionGrammar& grammar) {
  const std::size_t n = grammar.rules.size();
  std::vector<std::uint32_t> out;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::vector<char> seen(n, 0);
    std::vector<std::uint32_t> stack{k};
    bool found = false;
    while (!stack.empty() && !found) {
      const std::uint32_t a = stack.back();
      stack.pop_back();
      for (const Rhs& r : grammar.rules[a])
        for (Sym s : r) {
          if (!is_nonterminal_sym(s)) continue;
          const std::uint32_t b = nonterminal_index(s);
          found = found || b == k;
          if (b < n && !seen[b]) {
            seen[b] = 1;
            stack.push_back(b);
          }
        }
    }
    if (found) out.push_back(k);
  }
  return out;
}

namespace {

// The nearest p-nodes strictly below node `i` of `tree` (none of p between), appended to `out`.
void nearest_below(const DerivationTree& tree, std::uint32_t i, std::uint32_t p,
                   std::vector<std::uint32_t>& out) {
  std::vector<std::uint32_t> stack(tree[i].children.rbegin(), tree[i].children.rend());
  while (!stack.empty()) {
    const std::uint32_t c = stack.back();
    stack.pop_back();
    if (c & kTerminalChild) continue;
    if (tree[c].rule == p) {
      out.push_back(c);
      continue;
    }
    stack.insert(stack.end(), tree[c].children.rbegin(), tree[c].children.rend());
  }
}

}  // namespace

bool recursion_demonstrated(const InductionGrammar& grammar, std::uint32_t p,
                            std::span<const DerivationTree> trees) {
  const Sym self = nonterminal_sym(p);
  // The unit of each production of p: the production without p's own occurrences.
  std::map<Rhs, std::size_t> unit_ids;
  std::vector<std::size_t> unit_of;
  for (const Rhs& r : grammar.rules[p]) {
    Rhs u;
    std::copy_if(r.begin(), r.end(), std::back_inserter(u), [&](Sym s) { return s != self; });
    unit_of.push_back(unit_ids.try_emplace(std::move(u), unit_ids.size()).first->second);
  }
  const std::size_t n = unit_ids.size();
  // reach[a][b]: unit b follows unit a, directly (the successions of the trees) or through
  // other units (closed below by Warshall's algorithm).
  std::vector<std::vector<char>> reach(n, std::vector<char>(n, 0));
  std::vector<char> continuing(n, 0);
  std::vector<std::uint32_t> below;
  for (const DerivationTree& tree : trees)
    for (std::uint32_t i = 0; i < tree.size(); ++i) {
      if (tree[i].rule != p) continue;
      below.clear();
      nearest_below(tree, i, p, below);
      const std::size_t from = unit_of[tree[i].production];
      for (std::uint32_t j : below) {
        reach[from][unit_of[tree[j].production]] = 1;
        continuing[from] = 1;
      }
    }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t a = 0; a < n; ++a)
      if (reach[a][k])
        for (std::size_t b = 0; b < n; ++b) reach[a][b] = reach[a][b] || reach[k][b];
  // One strongly connected set with a cycle: every continuing unit follows every continuing
  // unit, itself included.
  bool any = false;
  for (std::size_t a = 0; a < n; ++a) {
    if (!continuing[a]) continue;
    any = true;
    for (std::size_t b = 0; b < n; ++b)
      if (continuing[b] && !reach[a][b]) return false;
  }
  return any;
}

bool recursions_demonstrated(const InductionGrammar& grammar,
                             std::span<const DerivationTree> trees) {
  const std::vector<std::uint32_t> rec = recursive_rules(grammar);
  return std::all_of(rec.begin(), rec.end(),
                     [&](std::uint32_t p) { return recursion_demonstrated(grammar, p, trees); });
}

std::optional<std::vector<DerivationTree>> derivation_trees(const InductionGrammar& grammar,
                                                            const grammar::Corpus& corpus,
                                                            std::size_t alphabet) {
  const auto compiled = compile_induction_grammar(grammar, alphabet);
  if (!compiled) return std::nullopt;
  grammar::ParseWorkspace& ws = grammar::thread_workspace();
  grammar::ParseOptions options;
  options.tree = true;
  std::vector<DerivationTree> out;
  out.reserve(corpus.distinct());
  // Non-terminal k is symbol alphabet + k; production f of the flat order is rule-major.
  std::vector<std::uint32_t> first(grammar.rules.size() + 1, 0);
  for (std::size_t k = 0; k < grammar.rules.size(); ++k)
    first[k + 1] = first[k] + static_cast<std::uint32_t>(grammar.rules[k].size());
  for (const grammar::Sequence& d : corpus.sequences) {
    const grammar::ParseResult r = grammar::parse(*compiled, d, ws, options);
    if (!r.ok || !r.tree) return std::nullopt;
    const grammar::ParseTree& t = *r.tree;
    // Inner nodes renumbered (the root is node 0 of the parse tree), terminals as leaves.
    std::vector<std::uint32_t> index(t.nodes.size(), UINT32_MAX);
    DerivationTree tree;
    for (std::uint32_t i = 0; i < t.nodes.size(); ++i) {
      if (t.nodes[i].production == grammar::kNone) continue;
      index[i] = static_cast<std::uint32_t>(tree.size());
      DerivationNode n;
      n.rule = static_cast<std::uint32_t>(t.nodes[i].symbol - alphabet);
      n.production = t.nodes[i].production - first[n.rule];
      tree.push_back(std::move(n));
    }
    for (std::uint32_t i = 0; i < t.nodes.size(); ++i) {
      if (index[i] == UINT32_MAX) continue;
      for (std::uint32_t c : t.children(i))
        tree[index[i]].children.push_back(
            index[c] != UINT32_MAX ? index[c] : kTerminalChild | t.nodes[c].symbol);
    }
    out.push_back(std::move(tree));
  }
  return out;
}

bool recursions_demonstrated(const InductionGrammar& grammar, const grammar::Corpus& corpus,
                             std::size_t alphabet) {
  if (recursive_rules(grammar).empty()) return true;
  const auto trees = derivation_trees(grammar, corpus, alphabet);
  return trees && recursions_demonstrated(grammar, *trees);
}

bool recursion_admissible(const InductionProblem& problem, const InductionGrammar& grammar) {
  if (!problem.demonstrated_recursion) return true;
  return recursions_demonstrated(dedup(grammar).grammar, problem.corpus, problem.alphabet.size());
}

}  // namespace mpg::induce
