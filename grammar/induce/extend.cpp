// SPDX-License-Identifier: Apache-2.0
// Incremental induction (grammar/induce/): the extended start grammar, the correspondence of an
// induced grammar to its origin, and the program rebuilt around it with names and blocks kept.
#include "grammar/induce/extend.hpp"

#include <algorithm>
#include <set>

#include "grammar/compiled_grammar.hpp"
#include "grammar/earley.hpp"
#include "grammar/induce/induce_report.hpp"

namespace mpg::induce {

namespace {

/// Whether `p` (a production of non-terminal `k` of `out`) equals `q` (of `j` of `from`) when
/// every non-terminal x of `out` stands for `match[x]`, and k for j.
bool same_rhs(const Rhs& p, const Rhs& q, std::span<const std::uint32_t> match, std::uint32_t k,
              std::uint32_t j) {
  if (p.size() != q.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Sym x = p[i], y = q[i];
    if (is_nonterminal_sym(x) != is_nonterminal_sym(y)) return false;
    if (!is_nonterminal_sym(x)) {
      if (x != y) return false;
      continue;
    }
    const std::uint32_t xi = nonterminal_index(x), yi = nonterminal_index(y);
    if (!(match[xi] == yi || (xi == k && yi == j))) return false;
  }
  return true;
}

/// For each production of out rule k, the first not yet taken production of from rule j equal
/// to it (kNoOrigin where none is).
std::vector<std::uint32_t> pair_productions(const InductionGrammar& from,
                                            const InductionGrammar& out,
                                            std::span<const std::uint32_t> match, std::uint32_t k,
                                            std::uint32_t j) {
  const auto& pr = out.rules[k];
  const auto& qr = from.rules[j];
  std::vector<std::uint32_t> origin(pr.size(), kNoOrigin);
  std::vector<bool> taken(qr.size(), false);
  for (std::size_t a = 0; a < pr.size(); ++a)
    for (std::size_t b = 0; b < qr.size(); ++b)
      if (!taken[b] && same_rhs(pr[a], qr[b], match, k, j)) {
        taken[b] = true;
        origin[a] = static_cast<std::uint32_t>(b);
        break;
      }
  return origin;
}

std::size_t count_paired(const std::vector<std::uint32_t>& origin) {
  return static_cast<std::size_t>(
      std::count_if(origin.begin(), origin.end(), [](std::uint32_t o) { return o != kNoOrigin; }));
}

/// Drops the comments that lead (or trail, inside or after) a vanished rule or production of
/// `program`: the nearest rule or production anchor decides.
void drop_orphan_comments(ir::Program& program,
                          const std::vector<std::pair<SourceRange, bool>>& anchors) {
  std::vector<ir::Comment> kept;
  for (const ir::Comment& c : program.comments) {
    const std::pair<SourceRange, bool>* near = nullptr;
    for (const auto& a : anchors) {
      if (c.own_line) {  // leading: the first anchor after it
        if (a.first.begin >= c.range.end && (!near || a.first.begin < near->first.begin)) near = &a;
      } else if (a.first.begin <= c.range.begin && (!near || a.first.begin > near->first.begin)) {
        near = &a;  // trailing: the innermost anchor it sits in or after
      }
    }
    if (!near || near->second) kept.push_back(c);
  }
  program.comments = std::move(kept);
}

/// The ir symbol of every non-terminal of `out` in `p` (a copy of the `--from` program):
/// kept names first, then fresh ones, unique against every other symbol. A name the inducer
/// itself gives the old non-terminal (in the canonical form, as when it was printed) is the
/// inducer's, not a person's: it is derived again from the new grammar, since it describes a
/// language that may have changed.
std::vector<ir::SymbolId> carried_symbols(ir::Program& p, std::span<const ir::SymbolId> from_ids,
                                          const InductionGrammar& from_grammar,
                                          const InductionGrammar& out, const Carried& c,
                                          std::span<const std::string> alphabet,
                                          std::span<const std::string> fresh_names) {
  const CanonicalGrammar from_canonical = canonicalize(from_grammar);
  const std::vector<std::string> machine =
      nonterminal_names(dedup(from_canonical.grammar).grammar,
                        std::vector<std::string>(alphabet.begin(), alphabet.end()));
  auto machine_named = [&](std::uint32_t j) {
    const std::uint32_t cj = from_canonical.relabel[j];
    return j != 0 && cj != UINT32_MAX && p.symbols.name(from_ids[j]) == machine[cj];
  };
  std::vector<ir::SymbolId> ids(out.rules.size(), ir::kNoSymbol);
  std::set<ir::SymbolId> taken;
  for (std::size_t k = 0; k < out.rules.size(); ++k) {
    const std::uint32_t j = c.nonterminal[k];
    if (j != kNoOrigin && !machine_named(j)) taken.insert(ids[k] = from_ids[j]);
  }
  for (std::size_t k = 0; k < out.rules.size(); ++k) {
    if (ids[k] != ir::kNoSymbol) continue;
    // An existing symbol is reused only if it is a non-terminal no one else keeps.
    auto clash = [&](const std::string& name) {
      const auto s = p.symbols.find(name);
      return s && (p.symbols.is_terminal(*s) || taken.count(*s));
    };
    std::string name = fresh_names[k];
    for (int i = 2; clash(name); ++i) name = fresh_names[k] + "_" + std::to_string(i);
    taken.insert(ids[k] = p.symbols.intern(name, ir::SymbolKind::NonTerminal));
  }
  return ids;
}

/// Attribute groups keep only the non-terminals still in the grammar (`ids`); the terminals of
/// the demonstrations that the program never declared get one declaration.
void prune_declarations(ir::Program& p, const std::vector<ir::SymbolId>& ids,
                        const std::vector<ir::SymbolId>& terminal_ids) {
  std::set<ir::SymbolId> present(ids.begin(), ids.end());
  std::vector<ir::AttrGroup> groups;
  for (ir::AttrGroup g : p.attr_groups) {
    if (g.scope == ir::AttrScope::Symbols) {
      std::erase_if(g.symbols,
                    [&](ir::SymbolId s) { return !p.symbols.is_terminal(s) && !present.count(s); });
      if (g.symbols.empty()) continue;
    }
    groups.push_back(std::move(g));
  }
  p.attr_groups = std::move(groups);
  // Terminals of the demonstrations that `from` never declared.
  std::set<ir::SymbolId> declared;
  for (const ir::TerminalDecl& d : p.terminal_decls)
    declared.insert(d.symbols.begin(), d.symbols.end());
  ir::TerminalDecl fresh;
  for (ir::SymbolId t : terminal_ids)
    if (!declared.count(t)) fresh.symbols.push_back(t);
  if (!fresh.symbols.empty()) p.terminal_decls.push_back(std::move(fresh));
}

}  // namespace

std::vector<std::size_t> uncovered(const InductionGrammar& grammar, const grammar::Corpus& corpus,
                                   std::size_t alphabet_size) {
  std::vector<std::size_t> out;
  const CanonicalGrammar c = canonicalize(grammar);
  ir::SymbolTable symbols;
  // Placeholder names (std::string::insert, not operator+: GCC 12's -Wrestrict misfires on it).
  auto numbered = [](char prefix, std::size_t i) {
    std::string name = std::to_string(i);
    name.insert(name.begin(), prefix);
    return name;
  };
  for (std::size_t t = 0; t < alphabet_size; ++t)
    symbols.intern(numbered('t', t), ir::SymbolKind::Terminal);
  std::vector<ir::SymbolId> ids;
  for (std::size_t k = 0; k < c.grammar.rules.size(); ++k)
    ids.push_back(symbols.intern(numbered('N', k), ir::SymbolKind::NonTerminal));
  auto compiled = grammar::CompiledGrammar::compile(symbols, to_ir(dedup(c.grammar).grammar, ids));
  grammar::ParseWorkspace& ws = grammar::thread_workspace();
  for (std::size_t i = 0; i < corpus.sequences.size(); ++i)
    if (!compiled || !grammar::parse(*compiled, corpus.sequences[i], ws).ok) out.push_back(i);
  return out;
}

InductionGrammar extend_grammar(const InductionGrammar& grammar, const grammar::Corpus& corpus,
                                std::size_t alphabet_size) {
  InductionGrammar g = canonicalize(grammar).grammar;
  for (std::size_t i : uncovered(grammar, corpus, alphabet_size)) {
    g.rules[0].push_back({nonterminal_sym(static_cast<std::uint32_t>(g.rules.size()))});
    g.rules.push_back({corpus.sequences[i]});
  }
  return g;
}

Carried carry_over(const InductionGrammar& from, const InductionGrammar& out) {
  const std::size_t nf = from.rules.size(), no = out.rules.size();
  std::vector<std::uint32_t> match(no, kNoOrigin);
  std::vector<bool> used(nf, false);
  if (no > 0 && nf > 0) {
    match[0] = 0;
    used[0] = true;
  }
  // Equal finite languages: the strongest evidence that a non-terminal survived, whatever its
  // productions became.
  const auto lf = finite_languages(from), lo = finite_languages(out);
  for (std::uint32_t k = 1; k < no; ++k) {
    if (!lo[k] || lo[k]->empty()) continue;
    for (std::uint32_t j = 1; j < nf; ++j)
      if (!used[j] && lf[j] && *lf[j] == *lo[k]) {
        match[k] = j;
        used[j] = true;
        break;
      }
  }
  // Then the pair sharing the most productions, one pair at a time.
  for (;;) {
    std::size_t best = 0;
    std::uint32_t bk = 0, bj = 0;
    for (std::uint32_t k = 1; k < no; ++k) {
      if (match[k] != kNoOrigin) continue;
      for (std::uint32_t j = 1; j < nf; ++j) {
        if (used[j]) continue;
        const std::size_t n = count_paired(pair_productions(from, out, match, k, j));
        if (n > best) {
          best = n;
          bk = k;
          bj = j;
        }
      }
    }
    if (best == 0) break;
    match[bk] = bj;
    used[bj] = true;
  }
  Carried c;
  c.nonterminal = match;
  c.production.resize(no);
  for (std::uint32_t k = 0; k < no; ++k)
    c.production[k] = match[k] == kNoOrigin
                          ? std::vector<std::uint32_t>(out.rules[k].size(), kNoOrigin)
                          : pair_productions(from, out, match, k, match[k]);
  return c;
}

std::vector<PinnedProduction> written_blocks(const ir::Program& program,
                                             std::span<const ir::SymbolId> ids) {
  std::vector<PinnedProduction> out;
  for (std::uint32_t k = 0; k < ids.size(); ++k) {
    const ir::Rule* rule = program.grammar.find_rule(ids[k]);
    if (!rule) continue;
    for (std::uint32_t i = 0; i < rule->productions.size(); ++i) {
      const ir::BlockId b = rule->productions[i].block;
      if (b != ir::kNoBlock && !program.blocks[b].written.empty()) out.emplace_back(k, i);
    }
  }
  return out;
}

bool keeps_productions(const InductionGrammar& from, std::span<const PinnedProduction> pinned,
                       const InductionGrammar& out) {
  if (pinned.empty()) return true;
  const Carried c = carry_over(from, out);
  std::set<PinnedProduction> alive;
  for (std::size_t k = 0; k < c.nonterminal.size(); ++k)
    for (std::uint32_t q : c.production[k])
      if (q != kNoOrigin) alive.emplace(c.nonterminal[k], q);
  return std::all_of(pinned.begin(), pinned.end(),
                     [&](const PinnedProduction& r) { return alive.count(r) > 0; });
}

ir::Program rebuild_program(const ir::Program& from, std::span<const ir::SymbolId> from_ids,
                            const InductionGrammar& from_grammar, const InductionGrammar& out,
                            std::span<const double> log_probs,
                            std::span<const std::string> alphabet,
                            std::span<const std::string> fresh_names) {
  ir::Program p = from;
  const Carried c = carry_over(from_grammar, out);
  // The ir rule of each compact non-terminal of `from`.
  std::vector<const ir::Rule*> from_rule(from_ids.size(), nullptr);
  for (std::size_t j = 0; j < from_ids.size(); ++j)
    from_rule[j] = from.grammar.find_rule(from_ids[j]);
  const std::vector<ir::SymbolId> ids =
      carried_symbols(p, from_ids, from_grammar, out, c, alphabet, fresh_names);
  std::vector<ir::SymbolId> terminal_ids;
  for (const std::string& t : alphabet) terminal_ids.push_back(*p.symbols.find(t));
  p.symbol_attributes.resize(p.symbols.size());
  // Rules: the surviving ones in their order in the file, then the new ones.
  std::vector<std::pair<std::size_t, std::uint32_t>> order;
  for (std::uint32_t k = 0; k < out.rules.size(); ++k) {
    std::size_t pos = from.grammar.rules.size() + k;
    if (c.nonterminal[k] != kNoOrigin)
      pos = static_cast<std::size_t>(from_rule[c.nonterminal[k]] - from.grammar.rules.data());
    order.emplace_back(pos, k);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> first(out.rules.size() + 1, 0);
  for (std::size_t k = 0; k < out.rules.size(); ++k) first[k + 1] = first[k] + out.rules[k].size();
  std::set<const ir::Production*> kept;
  p.grammar.rules.clear();
  for (const auto& [pos, k] : order) {
    ir::Rule rule;
    rule.lhs = ids[k];
    const ir::Rule* origin = c.nonterminal[k] == kNoOrigin ? nullptr : from_rule[c.nonterminal[k]];
    if (origin) rule.range = origin->range;
    // Surviving productions in their order in the file, then the new ones.
    std::vector<std::pair<std::size_t, std::size_t>> alts;
    for (std::size_t i = 0; i < out.rules[k].size(); ++i)
      alts.emplace_back(
          c.production[k][i] == kNoOrigin ? out.rules[k].size() + i : c.production[k][i], i);
    std::sort(alts.begin(), alts.end());
    for (const auto& [rank, i] : alts) {
      ir::Production pr;
      for (Sym s : out.rules[k][i])
        pr.rhs.push_back(is_nonterminal_sym(s) ? ids[nonterminal_index(s)] : terminal_ids[s]);
      pr.log_prob = log_probs.empty() ? 0.0 : log_probs[first[k] + i];
      const std::uint32_t o = c.production[k][i];
      if (origin && o != kNoOrigin && o < origin->productions.size()) {
        pr.range = origin->productions[o].range;
        pr.block = origin->productions[o].block;
        kept.insert(&origin->productions[o]);
      }
      rule.productions.push_back(std::move(pr));
    }
    p.grammar.rules.push_back(std::move(rule));
  }
  prune_declarations(p, ids, terminal_ids);
  std::vector<std::pair<SourceRange, bool>> anchors;
  for (const ir::Rule& r : from.grammar.rules) {
    const bool rule_alive = std::any_of(p.grammar.rules.begin(), p.grammar.rules.end(),
                                        [&](const ir::Rule& x) { return x.lhs == r.lhs; });
    if (r.range.valid()) anchors.emplace_back(r.range, rule_alive);
    for (const ir::Production& pr : r.productions)
      if (pr.range.valid()) anchors.emplace_back(pr.range, kept.count(&pr) > 0);
  }
  drop_orphan_comments(p, anchors);
  return p;
}

}  // namespace mpg::induce
