// SPDX-License-Identifier: Apache-2.0
// Helpers of the inducer tests (tests/unit/induce/): a tiny text form of InductionGrammar and of
// demonstration corpora, so each test states its grammar in one line.
#pragma once

#include <set>

#include <sstream>
#include <string>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/induce/induce.hpp"

namespace mpg::induce_test {

/// Parses "START -> A | B ; A -> a b ; B -> c" into an InductionGrammar: upper-case words are
/// non-terminals (START first, the others by first definition), lower-case words terminals of
/// `alphabet`.
inline induce::InductionGrammar parse(const std::string& text,
                                      const std::vector<std::string>& alphabet) {
  using namespace mpg::grammar;
  using namespace mpg::induce;
  std::vector<std::string> rules;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ';')) rules.push_back(part);
  std::vector<std::string> names;
  for (const std::string& r : rules) {
    std::stringstream rs(r);
    std::string lhs;
    rs >> lhs;
    names.push_back(lhs);
  }
  InductionGrammar g;
  g.rules.resize(names.size());
  for (std::size_t k = 0; k < rules.size(); ++k) {
    std::stringstream rs(rules[k]);
    std::string w;
    rs >> w >> w;  // lhs, "->"
    Rhs cur;
    while (rs >> w) {
      if (w == "|") {
        g.rules[k].push_back(cur);
        cur.clear();
        continue;
      }
      if (std::isupper(static_cast<unsigned char>(w[0]))) {
        std::size_t i = 0;
        while (names[i] != w) ++i;
        cur.push_back(nonterminal_sym(static_cast<std::uint32_t>(i)));
      } else {
        std::size_t i = 0;
        while (alphabet[i] != w) ++i;
        cur.push_back(static_cast<Sym>(i));
      }
    }
    g.rules[k].push_back(cur);
  }
  return g;
}

/// A problem over `alphabet` from "a b x2 ; c b" (a trailing xN repeats the demonstration).
inline induce::InductionProblem problem(const std::vector<std::string>& alphabet,
                                        const std::string& demos) {
  using namespace mpg::grammar;
  using namespace mpg::induce;
  InductionProblem p;
  p.alphabet = alphabet;
  std::stringstream ss(demos);
  std::string part;
  while (std::getline(ss, part, ';')) {
    std::stringstream ds(part);
    std::string w;
    Sequence seq;
    std::uint64_t count = 1;
    while (ds >> w) {
      if (w[0] == 'x' && w.size() > 1 && std::isdigit(static_cast<unsigned char>(w[1]))) {
        count = std::stoull(w.substr(1));
        continue;
      }
      std::size_t i = 0;
      while (alphabet[i] != w) ++i;
      seq.push_back(static_cast<ir::SymbolId>(i));
    }
    p.corpus.add(seq, count);
  }
  p.relation = ConnectivityRelation::everything(alphabet.size());
  return p;
}

/// examples/tictactoe/demos.txt as a problem: far-right x5, near-right x3, far-left x4,
/// near-left x3 over the alphabet pick_far, pick_near, close, place_right, place_left, open, home.
inline induce::InductionProblem tictactoe_problem() {
  return problem(
      {"pick_far", "pick_near", "close", "place_right", "place_left", "open", "home"},
      "pick_far close place_right open home x5 ; pick_near close place_right open home x3 ;"
      "pick_far close place_left open home x4 ; pick_near close place_left open home x3");
}

}  // namespace mpg::induce_test

namespace mpg::induce_test {

/// "START -> N1 | N2 ; N1 -> a b" for messages.
inline std::string show(const induce::InductionGrammar& g,
                        const std::vector<std::string>& alphabet) {
  using namespace mpg::grammar;
  using namespace mpg::induce;
  std::ostringstream out;
  for (std::size_t k = 0; k < g.rules.size(); ++k) {
    if (k) out << " ; ";
    out << 'N' << k << " ->";
    for (std::size_t i = 0; i < g.rules[k].size(); ++i) {
      if (i) out << " |";
      for (Sym s : g.rules[k][i]) {
        if (is_nonterminal_sym(s))
          out << " N" << nonterminal_index(s);
        else
          out << ' ' << alphabet[s];
      }
    }
  }
  return out.str();
}

// Every string over `alphabet_size` terminals of 1..max_length symbols that `grammar` generates,
// found by parsing each of them.
inline std::set<induce::Rhs> language_up_to(const induce::InductionGrammar& grammar,
                                            std::size_t alphabet_size, std::size_t max_length) {
  using namespace mpg::grammar;
  using namespace mpg::induce;
  mpg::ir::SymbolTable symbols;
  for (std::size_t t = 0; t < alphabet_size; ++t)
    symbols.intern(std::string(1, static_cast<char>('a' + t)), mpg::ir::SymbolKind::Terminal);
  std::vector<mpg::ir::SymbolId> ids;
  for (std::size_t k = 0; k < grammar.rules.size(); ++k)
    ids.push_back(symbols.intern(std::string(k + 1, 'N'), mpg::ir::SymbolKind::NonTerminal));
  auto compiled = CompiledGrammar::compile(symbols, to_ir(dedup(grammar).grammar, ids));
  if (!compiled) return {};
  std::vector<Sequence> all;
  std::vector<Sequence> layer{Sequence{}};
  for (std::size_t n = 1; n <= max_length; ++n) {
    std::vector<Sequence> next;
    for (const Sequence& s : layer)
      for (std::size_t t = 0; t < alphabet_size; ++t) {
        Sequence e = s;
        e.push_back(static_cast<mpg::ir::SymbolId>(t));
        next.push_back(e);
        all.push_back(e);
      }
    layer = std::move(next);
  }
  const Corpus corpus = Corpus::from(all);
  const CorpusScore scored = score(*compiled, corpus, ScoreOptions{false, false});
  std::set<Rhs> out;
  for (std::size_t i = 0; i < corpus.sequences.size(); ++i)
    if (scored.results[i].ok)
      out.insert(Rhs(corpus.sequences[i].begin(), corpus.sequences[i].end()));
  return out;
}

}  // namespace mpg::induce_test
