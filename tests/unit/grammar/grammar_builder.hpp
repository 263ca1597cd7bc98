// SPDX-License-Identifier: Apache-2.0
// Test helper for tests/unit/grammar: builds an ir::SymbolTable + ir::Grammar from a compact
// text ("A -> a B : 0.7 | b : 0.3", one rule per line), so the engine is tested without the
// front end, and compiles it (a failure fails the test). Names starting with a lower-case letter
// are terminals.
#pragma once

#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/earley.hpp"
#include "ir/grammar.hpp"

namespace mpg::grammar::test {

struct Built {
  ir::SymbolTable symbols;
  ir::Grammar grammar;
};

inline ir::SymbolKind kind_of(const std::string& name) {
  return std::islower(static_cast<unsigned char>(name[0])) ? ir::SymbolKind::Terminal
                                                           : ir::SymbolKind::NonTerminal;
}

/// The first rule's left-hand side is the start symbol.
inline Built build(std::string_view spec) {
  Built b;
  std::istringstream lines{std::string(spec)};
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string lhs, arrow;
    if (!(in >> lhs)) continue;
    in >> arrow;
    if (arrow != "->") throw std::runtime_error("bad rule: " + line);
    const ir::SymbolId a = b.symbols.intern(lhs, ir::SymbolKind::NonTerminal);
    if (b.grammar.start == ir::kNoSymbol) b.grammar.start = a;
    ir::Rule* rule = b.grammar.find_rule(a);
    if (!rule) {
      b.grammar.rules.push_back({a, {}, {}});
      rule = &b.grammar.rules.back();
    }
    ir::Production prod;
    std::string tok;
    while (in >> tok) {
      if (tok == ":") {
        double p = 0;
        in >> p;
        prod.log_prob = std::log(p);
      } else if (tok == "|") {
        rule->productions.push_back(prod);
        prod = {};
      } else {
        prod.rhs.push_back(b.symbols.intern(tok, kind_of(tok)));
      }
    }
    rule->productions.push_back(prod);
  }
  return b;
}

/// The compiled grammar of `b`; a compile error fails the calling test.
inline CompiledGrammar compile_ok(const Built& b) {
  auto g = CompiledGrammar::compile(b.symbols, b.grammar);
  if (!g) FAIL("compile failed: " << g.error());
  return std::move(*g);
}

/// Terminal ids of a space-separated sequence (names are interned if new).
inline Sequence seq(ir::SymbolTable& symbols, std::string_view text) {
  Sequence out;
  std::istringstream in{std::string(text)};
  std::string tok;
  while (in >> tok) out.push_back(symbols.intern(tok, ir::SymbolKind::Terminal));
  return out;
}

/// Concatenation by appending (GCC 12 warns falsely on chains of std::string operator+).
template <class... T>
std::string cat(const T&... parts) {
  std::string s;
  ((s += parts), ...);
  return s;
}

/// n copies of one terminal.
inline Sequence repeat(ir::SymbolTable& symbols, std::string_view name, std::size_t n) {
  return Sequence(n, symbols.intern(name, ir::SymbolKind::Terminal));
}

}  // namespace mpg::grammar::test
