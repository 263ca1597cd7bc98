// SPDX-License-Identifier: Apache-2.0
// Tests of demonstrated recursion (grammar/induce/recursion_support.hpp, issue 26 items 2 and 4
// at N = 10): which loops the demonstrations' parse trees show going round, on hand-written
// grammars and corpora; the unit-choice rewrite; and an induction from ten demonstrations of
// `a b c (d e f)? g h (i j k)?` that wrote the optional run as a loop before the rule and writes
// exactly the four demonstrated sequences with it.
#include <catch2/catch.hpp>

#include <set>

#include "grammar/induce/generalise.hpp"
#include "grammar/induce/induce_report.hpp"
#include "grammar/induce/recursion_support.hpp"
#include "induce_test_util.hpp"

using namespace mpg::grammar;
using namespace mpg::induce;
using mpg::induce_test::parse;
using mpg::induce_test::problem;
using mpg::induce_test::show;

namespace {

// Whether every recursion of `grammar` is demonstrated by the corpus "…" over `alphabet`.
bool demonstrated(const std::vector<std::string>& alphabet, const std::string& grammar,
                  const std::string& demos) {
  const InductionProblem p = problem(alphabet, demos);
  const InductionGrammar g = parse(grammar, alphabet);
  INFO(show(g, alphabet));
  return recursions_demonstrated(g, p.corpus, alphabet.size());
}

}  // namespace

TEST_CASE("recursive_rules finds the rules that derive themselves", "[recursion_support]") {
  const std::vector<std::string> al = {"a", "b", "c"};
  // START → X c, X → a Y | a, Y → b X: X and Y are recursive (through each other), START not.
  const InductionGrammar g = parse("START -> X c ; X -> a Y | a ; Y -> b X", al);
  CHECK(recursive_rules(g) == std::vector<std::uint32_t>{1, 2});
  CHECK(recursive_rules(parse("START -> a b | c", al)).empty());
}

TEST_CASE("a unit never shown twice in a row does not demonstrate its loop",
          "[recursion_support]") {
  // optional-2 of the suite at N = 10: d e f is shown at most once, so the left recursion X →
  // X d e f claims counts that no demonstration shows.
  const std::vector<std::string> al = {"a", "b", "c", "d", "e", "f", "g", "h"};
  const std::string g = "START -> X g h ; X -> X d e f | a b c";
  CHECK_FALSE(demonstrated(al, g, "a b c g h x3 ; a b c d e f g h"));
  // Shown twice in a row once: the unit d e f follows itself, the loop goes round.
  CHECK(demonstrated(al, g, "a b c g h x3 ; a b c d e f g h ; a b c d e f d e f g h"));
  // A grammar with no recursion is always admissible (and needs no parse).
  CHECK(demonstrated(al, "START -> a b c g h | a b c d e f g h", "a b c g h ; a b c d e f g h"));
}

TEST_CASE("units shown in one fixed order do not demonstrate a loop over their union",
          "[recursion_support]") {
  // mixed-2 of the suite at N = 10: f and g h each repeat, but f always comes first, so the
  // loop G → f G | g h G | g h (any order of f and g h, ending in g h) is not demonstrated; the
  // demonstrations are consistent with f⁺ (g h)⁺.
  const std::vector<std::string> al = {"a", "f", "g", "h"};
  const std::string g = "START -> a G ; G -> f G | g h G | g h";
  CHECK_FALSE(demonstrated(al, g, "a f f g h g h ; a f g h ; a f f f g h"));
  // One demonstration with f after g h: the two units follow each other both ways.
  CHECK(demonstrated(al, g, "a f f g h g h ; a f g h ; a g h f g h"));
  // Every continuing unit must reach every other: a third unit b that only repeats on its own
  // (b b, never beside f or g h) splits the loop again.
  const std::vector<std::string> al2 = {"a", "f", "g", "h", "b"};
  const std::string g2 = "START -> a G ; G -> f G | g h G | b G | g h";
  CHECK(demonstrated(al2, g2, "a f g h f g h ; a g h"));
  CHECK_FALSE(demonstrated(al2, g2, "a f g h f g h ; a g h ; a b b g h"));
}

TEST_CASE("a loop over a choice is demonstrated by two iterations in a row",
          "[recursion_support]") {
  const std::vector<std::string> al = {"x", "a", "b", "y"};
  // The unit of P → C P and of P → C is the choice C, whatever it derives.
  const std::string choice = "START -> x P y ; P -> C P | C ; C -> a | b";
  CHECK_FALSE(demonstrated(al, choice, "x a y ; x b y"));  // the loop never goes round
  CHECK(demonstrated(al, choice, "x a a y ; x b y"));
  CHECK(demonstrated(al, choice, "x a a y ; x b b y"));
  // The same language with a and b as the loop's own alternatives: a a and b b show each unit
  // repeating on its own, never one after the other (a⁺ | b⁺ fits them), so it is refused ...
  const std::string units = "START -> x P y ; P -> a P | b P | a | b";
  CHECK_FALSE(demonstrated(al, units, "x a a y ; x b b y"));
  CHECK(demonstrated(al, units, "x a b y ; x b a y"));
  // ... and apply_unit_choice writes it as the loop over the choice, which is demonstrated.
  const InductionGrammar g = parse(units, al);
  const auto u = apply_unit_choice(g, 1);
  REQUIRE(u);
  INFO(show(*u, al));
  REQUIRE(u->rules.size() == 3);
  CHECK(u->rules[1] ==
        std::vector<Rhs>{{nonterminal_sym(2), nonterminal_sym(1)}, {nonterminal_sym(2)}});
  CHECK(u->rules[2] == std::vector<Rhs>{{1}, {2}});
  const InductionProblem p = problem(al, "x a a y ; x b b y");
  CHECK(recursions_demonstrated(*u, p.corpus, al.size()));
  // Not a union loop: no rewrite.
  CHECK_FALSE(apply_unit_choice(parse("START -> x P y ; P -> a P | a", al), 1));
  CHECK_FALSE(apply_unit_choice(parse("START -> x P y ; P -> a P | b", {"x", "a", "b", "y"}), 1));
}

TEST_CASE("ten demonstrations of two optional runs: no loop without a repeat",
          "[recursion_support]") {
  // optional-2 of the suite, N = 10, seed 1: a b c (d e f)? g h (i j k)?, every combination
  // shown, d e f never twice. Without the rule the description prior prefers the loop
  // (d e f)* (cheaper to write than an optional run, and a likelihood loss of a few nats);
  // with it the result is exactly the four sequences (derived by hand: two independent
  // optional runs).
  const std::vector<std::string> al = {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k"};
  const InductionProblem p = problem(al,
                                     "a b c g h x3 ; a b c g h i j k x4 ; a b c d e f g h ;"
                                     "a b c d e f g h i j k x2");
  InduceOptions o;
  o.trace = false;
  o.chains = 4;
  o.iterations = 100;
  const std::set<Rhs> expected = {{0, 1, 2, 6, 7},
                                  {0, 1, 2, 6, 7, 8, 9, 10},
                                  {0, 1, 2, 3, 4, 5, 6, 7},
                                  {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
  const InduceResult with = induce(p, o);
  INFO("with the rule: " << show(with.best.grammar, al));
  const auto langs = finite_languages(with.best.grammar);
  REQUIRE(langs[0]);
  CHECK(*langs[0] == expected);
  CHECK(recursive_rules(with.best.grammar).empty());
  o.demonstrated_recursion = false;
  const InduceResult without = induce(p, o);
  INFO("without: " << show(without.best.grammar, al));
  // The over-general loop: the language is infinite and holds d e f twice.
  CHECK_FALSE(finite_languages(without.best.grammar)[0]);
  const InductionProblem q = problem(al, "a b c d e f d e f g h");
  Scorer s(q, PriorParams{});
  CHECK(s.score(without.best.grammar).valid);
  CHECK_FALSE(s.score(with.best.grammar).valid);
}
