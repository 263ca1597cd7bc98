// SPDX-License-Identifier: Apache-2.0
// Unit tests of ir/: symbols, types, probabilities, diagnostics printing, make_program.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "ir/build.hpp"
#include "ir/diagnostics.hpp"
#include "ir/printer.hpp"
#include "ir/program.hpp"

using namespace mpg;

TEST_CASE("symbols are interned once, with dense ids") {
  ir::SymbolTable t;
  auto a = t.intern("a", ir::SymbolKind::Terminal);
  auto s = t.intern("S", ir::SymbolKind::NonTerminal);
  CHECK(t.intern("a", ir::SymbolKind::NonTerminal) == a);
  CHECK(t.is_terminal(a));
  CHECK_FALSE(t.is_terminal(s));
  CHECK(t.find("S") == s);
  CHECK_FALSE(t.find("T").has_value());
  CHECK(t.size() == 2);
}

TEST_CASE("grammar structure compares without ranges and blocks") {
  ir::Grammar g1, g2;
  ir::Rule r{
      0, {{{1, 2}, std::log(0.5), {0, 1, 2}, 3}, {{1}, std::log(0.5), {}, ir::kNoBlock}}, {}};
  g1.rules.push_back(r);
  r.productions[0].range = {};
  r.productions[0].block = ir::kNoBlock;
  g2.rules.push_back(r);
  CHECK(g1 == g2);
  g2.rules[0].productions[1].rhs = {2};
  CHECK_FALSE(g1 == g2);
  CHECK(g1.production_count() == 2);
  CHECK(g1.find_rule(0) != nullptr);
  CHECK(g1.find_rule(7) == nullptr);
}

TEST_CASE("types intern and widen") {
  ir::TypeTable t;
  auto lp = t.list_of(ir::kPointType);
  CHECK(t.list_of(ir::kPointType) == lp);
  CHECK(t.name(t.map_of(lp)) == "map<list<point>>");
  CHECK(t.assignable(ir::kIntType, ir::kNumberType));
  CHECK_FALSE(t.assignable(ir::kNumberType, ir::kIntType));
  CHECK(t.assignable(ir::kEmptyListType, lp));
  CHECK_FALSE(t.assignable(ir::kEmptyListType, ir::kPointType));
  CHECK(t.assignable(ir::kEmptyMapType, t.map_of(lp)));
}

TEST_CASE("probabilities print as the shortest decimal that round-trips") {
  for (double p : {1.0, 0.5, 0.4, 0.47, 1.0 / 3.0, 7.0 / 15.0, 1e-9, 0.123456789}) {
    double lp = std::log(p);
    std::string s = ir::format_probability(lp);
    CHECK(std::log(std::strtod(s.c_str(), nullptr)) == lp);
  }
  CHECK(ir::format_probability(std::log(0.4)) == "0.4");
  CHECK(ir::format_probability(0.0) == "1.0");
}

TEST_CASE("printing the parsed print of a probability gives the same text") {
  // log_probs as renormalisation and EM make them: ln w_i − ln Σw, many of them the log of no
  // double. The property is that of `mpgc fmt` run twice: print(parse(print(x))) == print(x).
  int unreachable = 0;
  for (double w : {1e-9, 1e-6, 0.3, 0.5, 1.0, 3.0})
    for (double total : {0.5 + 1e-9, 1.0 + 1e-7, 1.8, 2.25, 7.0, 1e6}) {
      const double lp = std::log(w) - std::log(total);  // as --renormalize rescales
      if (lp > 0) continue;
      const std::string once = ir::format_probability(lp);
      const double parsed = std::log(std::strtod(once.c_str(), nullptr));
      unreachable += parsed != lp ? 1 : 0;
      CHECK(ir::format_probability(parsed) == once);
    }
  CHECK(unreachable > 0);  // the case the property is about occurs in this set
}

TEST_CASE("diagnostics print clang-style, sorted by position, with notes") {
  SourceManager sources;
  FileId f = sources.add("g.mpg", "grammar x\nterminal a\nS -> b (1.0)\n");
  Diagnostics d;
  d.error({f, 26, 27}, "undefined symbol 'b'");
  auto& e = d.error({f, 10, 18}, "first");
  e.notes.push_back({{f, 0, 7}, "see here"});
  d.warning(Warning::Unreachable, {f, 21, 22}, "unreachable");
  std::ostringstream out;
  d.print(out, sources);
  CHECK(out.str() ==
        "g.mpg:2:1: error: first\nterminal a\n^~~~~~~~\n"
        "g.mpg:1:1: note: see here\ngrammar x\n^~~~~~~\n"
        "g.mpg:3:1: warning: unreachable [-Wunreachable]\nS -> b (1.0)\n^\n"
        "g.mpg:3:6: error: undefined symbol 'b'\nS -> b (1.0)\n     ^\n");
  CHECK(d.error_count() == 2);
}

TEST_CASE("disabled warnings are dropped and -Werror promotes the rest") {
  Diagnostics d;
  d.disable(Warning::Unreachable);
  d.warning(Warning::Unreachable, {}, "x");
  CHECK(d.all().empty());
  d.set_warnings_as_errors(true);
  d.warning(Warning::Renormalized, {}, "y");
  CHECK(d.has_errors());
  CHECK(warning_from_name("unreachable") == Warning::Unreachable);
  CHECK(warning_from_name("nope") == Warning::Count);
}

TEST_CASE("source lines and columns") {
  SourceFile f("x", "ab\ncd\r\n\nef");
  CHECK(f.line_column(0).line == 1);
  CHECK(f.line_column(4).line == 2);
  CHECK(f.line_column(4).column == 2);
  CHECK(f.line_text(2) == "cd");
  CHECK(f.line_text(3).empty());
  CHECK(f.line_text(4) == "ef");
  CHECK(f.line_column(1000).line == 4);
}

TEST_CASE("make_program groups terminals by keywords and prints a grammar") {
  ir::SymbolTable symbols;
  auto S = symbols.intern("START", ir::SymbolKind::NonTerminal);
  auto a = symbols.intern("pick", ir::SymbolKind::Terminal);
  auto b = symbols.intern("home", ir::SymbolKind::Terminal);
  ir::Grammar g;
  g.start = S;
  g.rules.push_back({S, {{{a, b}, 0.0, {}, ir::kNoBlock}}, {}});
  ir::ProgramSkeleton skeleton;
  skeleton.name = "made";
  skeleton.uses = {"sequencing"};
  skeleton.keywords["pick"] = {"stone"};
  std::string text = ir::print_mpg(ir::make_program(symbols, g, skeleton));
  CHECK(text ==
        "grammar made\n\nuse sequencing\n\nterminal pick { keywords = [\"stone\"] }\n"
        "terminal home\n\nstart START\n\nSTART -> pick home (1.0)\n");
}
