// SPDX-License-Identifier: Apache-2.0
// Merged automata read as grammars: the generalised starting points of the inducer's polish
// (grammar/induce/). docs/induction.md, "Generalisation".
#include "grammar/induce/regular_candidates.hpp"

#include <algorithm>
#include <map>

#include "grammar/induce/run_folding.hpp"

namespace mpg::induce {

namespace {

// Builds the grammar of one expression; non-terminals are shared by expression id.
class RegexGrammarBuilder {
 public:
  RegexGrammarBuilder(RegexStore& store, std::size_t max_productions)
      : store_(store), max_productions_(max_productions) {
    grammar_.rules.emplace_back();  // START
  }

  std::optional<InductionGrammar> build(std::uint32_t re) {
    std::vector<Rhs> start = alternatives(re);
    if (!ok_ || start.empty()) return std::nullopt;
    grammar_.rules[0] = std::move(start);
    return std::move(grammar_);
  }

 private:
  // The productions of a rule whose language is that of re: a union's alternatives, or the
  // expansions of one sequence. ε is left out (the caller made the rule's use optional).
  std::vector<Rhs> alternatives(std::uint32_t re) {
    std::vector<Rhs> out;
    const Regex r = store_.at(re);
    if (r.kind == Regex::Kind::Union) {
      for (std::uint32_t p : r.parts)
        for (Rhs& s : sequence(p)) out.push_back(std::move(s));
    } else {
      out = sequence(re);
    }
    std::erase_if(out, [](const Rhs& s) { return s.empty(); });
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    if (out.size() > max_productions_) ok_ = false;
    return out;
  }

  // The symbol strings that spell re inside a concatenation: one, or two when re is optional
  // (without and with it), more for a concatenation of optional parts.
  std::vector<Rhs> sequence(std::uint32_t re) {
    const Regex r = store_.at(re);
    switch (r.kind) {
      case Regex::Kind::Empty:
        return {Rhs{}};
      case Regex::Kind::Symbol:
        return {Rhs{r.symbol}};
      case Regex::Kind::Concat: {
        std::vector<Rhs> product{Rhs{}};
        for (const auto& [p, plus] : items(r.parts)) {
          const std::vector<Rhs> expansions =
              plus ? std::vector<Rhs>{Rhs{repetition(p)}} : sequence(p);
          std::vector<Rhs> next;
          for (const Rhs& head : product)
            for (const Rhs& tail : expansions) {
              Rhs s = head;
              s.insert(s.end(), tail.begin(), tail.end());
              next.push_back(std::move(s));
            }
          product = std::move(next);
          if (product.size() > max_productions_) {
            ok_ = false;
            return {Rhs{}};
          }
        }
        return product;
      }
      case Regex::Kind::Union: {
        const std::uint32_t body = store_.without_empty(re);
        std::vector<Rhs> out;
        if (body != re) out.push_back(Rhs{});  // optional
        out.push_back(Rhs{symbol_for(body)});
        return out;
      }
      case Regex::Kind::Star:
        return {Rhs{}, Rhs{repetition(r.parts[0])}};
    }
    return {Rhs{}};
  }

  // The parts of a concatenation with x x* (and x* x) joined into x⁺ (second = true), where x
  // may be a run of parts: d e f (d e f)* is (d e f)⁺.
  std::vector<std::pair<std::uint32_t, bool>> items(const std::vector<std::uint32_t>& parts) {
    std::vector<std::pair<std::uint32_t, bool>> out;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const Regex r = store_.at(parts[i]);
      if (r.kind != Regex::Kind::Star) {
        out.emplace_back(parts[i], false);
        continue;
      }
      const std::uint32_t x = r.parts[0];
      const Regex body = store_.at(x);
      const std::vector<std::uint32_t> unit =
          body.kind == Regex::Kind::Concat ? body.parts : std::vector<std::uint32_t>{x};
      const std::size_t n = unit.size();
      const auto n_back = static_cast<std::ptrdiff_t>(n);
      const bool before =
          out.size() >= n && std::equal(unit.begin(), unit.end(), out.end() - n_back,
                                        [](std::uint32_t u, const auto& item) {
                                          return !item.second && item.first == u;
                                        });
      const bool after =
          i + 1 + n <= parts.size() &&
          std::equal(unit.begin(), unit.end(), parts.begin() + static_cast<std::ptrdiff_t>(i + 1));
      if (before) {
        out.resize(out.size() - n);
        out.emplace_back(x, true);
      } else if (after) {
        out.emplace_back(x, true);
        i += n;
      } else {
        out.emplace_back(parts[i], false);
      }
    }
    return out;
  }

  // One symbol whose language is that of re: the terminal itself, or a non-terminal.
  Sym symbol_for(std::uint32_t re) {
    const Regex& r = store_.at(re);
    if (r.kind == Regex::Kind::Symbol) return r.symbol;
    if (auto it = nonterminal_of_.find(re); it != nonterminal_of_.end()) return it->second;
    const Sym a = new_nonterminal();
    nonterminal_of_.emplace(re, a);
    std::vector<Rhs> prods = alternatives(re);
    if (prods.empty()) ok_ = false;
    grammar_.rules[nonterminal_index(a)] = std::move(prods);
    return a;
  }

  // UNITS -> UNIT UNITS | UNIT for the unit x (x⁺).
  Sym repetition(std::uint32_t x) {
    if (auto it = repetition_of_.find(x); it != repetition_of_.end()) return it->second;
    const Sym unit = symbol_for(x);
    const Sym units = new_nonterminal();
    repetition_of_.emplace(x, units);
    grammar_.rules[nonterminal_index(units)] = {Rhs{unit, units}, Rhs{unit}};
    return units;
  }

  Sym new_nonterminal() {
    grammar_.rules.emplace_back();
    return nonterminal_sym(static_cast<std::uint32_t>(grammar_.rules.size() - 1));
  }

  RegexStore& store_;
  std::size_t max_productions_;
  InductionGrammar grammar_;
  std::map<std::uint32_t, Sym> nonterminal_of_, repetition_of_;
  bool ok_ = true;
};

}  // namespace

std::optional<InductionGrammar> regex_grammar(RegexStore& store, std::uint32_t re,
                                              std::size_t max_productions) {
  if (store.nullable(re)) return std::nullopt;
  return RegexGrammarBuilder(store, max_productions).build(re);
}

std::vector<InductionGrammar> regular_candidates(const grammar::Corpus& corpus,
                                                 std::size_t alphabet_size) {
  std::vector<InductionGrammar> out;
  std::vector<std::uint64_t> seen;
  // Nested futures of 1, 2 and 3 symbols, then equal ones of 1 and 2, then nested ones of 1
  // symbol between states of the same depth.
  struct Setting {
    int k;
    bool equal, same_depth;
  };
  constexpr Setting kSettings[] = {{1, false, false}, {2, false, false}, {3, false, false},
                                   {1, true, false},  {2, true, false},  {1, false, true}};
  for (const Setting& setting : kSettings) {
    RegexStore store;
    StateMergeOptions options;
    options.k = setting.k;
    options.equal_tails = setting.equal;
    options.same_depth = setting.same_depth;
    const std::optional<std::uint32_t> re = merged_language(corpus, options, store);
    if (!re) continue;
    const std::optional<InductionGrammar> g = regex_grammar(store, *re);
    if (!g || !is_valid(*g, alphabet_size)) continue;
    CanonicalGrammar c = canonicalize(*g);
    if (std::find(seen.begin(), seen.end(), c.hash) != seen.end()) continue;
    seen.push_back(c.hash);
    out.push_back(std::move(c.grammar));
  }
  // The demonstrations' own runs folded, innermost first (run_folding.hpp): nested repetitions
  // (the single copies folded only beside runs' neighbours, then every copy), and repetitions of
  // a choice.
  for (const std::optional<RunFolding>& f :
       {fold_runs(corpus), fold_runs(corpus, 8, 16, true), fold_choice_runs(corpus)}) {
    if (!f || !is_valid(f->grammar, alphabet_size)) continue;
    CanonicalGrammar c = canonicalize(f->grammar);
    if (std::find(seen.begin(), seen.end(), c.hash) != seen.end()) continue;
    seen.push_back(c.hash);
    out.push_back(std::move(c.grammar));
  }
  return out;
}

InductionGrammar without_unused(const InductionGrammar& grammar, std::span<const double> usage) {
  InductionGrammar g = grammar;
  std::size_t i = 0;
  for (auto& rule : g.rules) {
    std::vector<Rhs> kept;
    for (Rhs& p : rule)
      if (i < usage.size() && usage[i++] > 1e-9) kept.push_back(std::move(p));
    rule = std::move(kept);
  }
  return canonicalize(g).grammar;
}

}  // namespace mpg::induce
