// SPDX-License-Identifier: Apache-2.0
// Tests of repetition from few counts and of the folded runs (grammar/induce/run_folding.hpp,
// issue 26 item 3): the folds on hand-written corpora, the absorbing move, a unit shown once and
// twice becoming a repetition when the enumeration is not strongly supported (closed forms of
// Eq. M1 + D1 for both readings), the bound kept when it is, and a^4 staying a^4.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "grammar/induce/generalise.hpp"
#include "grammar/induce/induce_report.hpp"
#include "grammar/induce/run_folding.hpp"
#include "induce_test_util.hpp"

using namespace mpg::grammar;
using namespace mpg::induce;
using mpg::induce_test::parse;
using mpg::induce_test::problem;
using mpg::induce_test::show;

namespace {

InduceOptions quick_options() {
  InduceOptions o;
  o.trace = false;
  o.chains = 4;
  o.iterations = 100;
  return o;
}

double fold_test_posterior(const InductionProblem& p, const InductionGrammar& g) {
  Scorer s(p, PriorParams{});
  const Score sc = s.score(g);
  REQUIRE(sc.valid);
  REQUIRE_FALSE(sc.ambiguous);
  return sc.log_posterior(PriorKind::Description);
}

// Whether `g` generates every demonstration of "…" (as a corpus over p's alphabet).
bool generates_all(const InductionProblem& p, const InductionGrammar& g, const std::string& demos) {
  const InductionProblem q = problem(p.alphabet, demos);  // the Scorer keeps a pointer to it
  Scorer s(q, PriorParams{});
  return s.score(g).valid;
}

}  // namespace

TEST_CASE("fold_runs folds the innermost unit first, then the rows around it", "[run_folding]") {
  // Rows of screws: a = align, p = pick_screw, d = drive, r = retract, h = home.
  const std::vector<std::string> al = {"a", "p", "d", "r", "h"};
  const InductionProblem p = problem(al,
                                     "a p d r h ; a p d p d r a p d r h ; a p d r a p d r h ;"
                                     "a p d p d p d r h");
  const auto f = fold_runs(p.corpus);
  REQUIRE(f);
  INFO(show(f->grammar, al));
  REQUIRE(f->units.size() == 2);
  CHECK(f->units[0].unit == Rhs{1, 2});  // p d, shown 1, 2, 1, 1, 1 and 3 times in a row
  CHECK(f->units[0].counts == std::vector<std::size_t>{1, 2, 1, 1, 1, 3});
  // Then a P r: rule 1 is p d, rule 2 its repetition P.
  CHECK(f->units[1].unit == Rhs{0, nonterminal_sym(2), 3});
  CHECK(f->consecutive_counts());
  // START → ROWS h: every demonstration folds to the same string.
  REQUIRE(f->grammar.rules[0].size() == 1);
  CHECK(f->grammar.rules[0][0] == Rhs{nonterminal_sym(4), 4});
  // The language is (a (p d)+ r)+ h: listed by hand up to 7 symbols (parsing every string
  // over 5 terminals), and longer rows and more rows than demonstrated.
  const std::set<Rhs> expected = {{0, 1, 2, 3, 4}, {0, 1, 2, 1, 2, 3, 4}};
  CHECK(mpg::induce_test::language_up_to(f->grammar, al.size(), 7) == expected);
  CHECK(generates_all(p, f->grammar, "a p d p d p d p d r a p d r a p d p d r h"));
  CHECK_FALSE(generates_all(p, f->grammar, "a r a p d r h"));
}

TEST_CASE("fold_runs: a unit always shown four times has no consecutive counts", "[run_folding]") {
  const InductionProblem p = problem({"x", "a", "y"}, "x a a a a y x5");
  const auto f = fold_runs(p.corpus);
  REQUIRE(f);
  CHECK(f->units[0].counts == std::vector<std::size_t>{4});
  CHECK_FALSE(f->consecutive_counts());
  CHECK_FALSE(fold_runs(problem({"x", "a", "y"}, "x a y ; x y a").corpus));
}

TEST_CASE("fold_runs with every copy folds the single copies beside other neighbours",
          "[run_folding]") {
  // The run a a sits between x and y; the single a of x a z has the right neighbour z, which
  // no run has: the plain folding keeps it, with every copy it is a repetition too.
  const std::vector<std::string> al = {"x", "a", "y", "z"};
  const InductionProblem p = problem(al, "x a a y ; x a z ; x a y");
  const auto plain = fold_runs(p.corpus);
  REQUIRE(plain);
  const Sym rep = nonterminal_sym(1);
  CHECK(plain->grammar.rules[0] == (std::vector<Rhs>{{0, 1, 3}, {0, rep, 2}}));
  CHECK(plain->units[0].counts == std::vector<std::size_t>{2, 1});
  const auto every = fold_runs(p.corpus, 8, 16, true);
  REQUIRE(every);
  CHECK(every->grammar.rules[0] == (std::vector<Rhs>{{0, rep, 2}, {0, rep, 3}}));
  CHECK(every->units[0].counts == std::vector<std::size_t>{2, 1, 1});
}

TEST_CASE("absorb turns two merged repetitions into one, with one parse", "[generalise]") {
  const std::vector<std::string> al = {"a", "d", "e", "f"};
  // P = (d | e)+: a P P f ⊂ a P f, and d P ⊂ P.
  const InductionGrammar g =
      parse("START -> a P f | a P P f | a d P f ; P -> d P | d | e P | e", al);
  const auto r = absorb_repetitions(g);
  REQUIRE(r);
  INFO(show(*r, al));
  CHECK(canonicalize(*r).hash ==
        canonicalize(parse("START -> a P f ; P -> d P | d | e P | e", al)).hash);
  // Not a plain S⁺ rule (d P | e): nothing to absorb.
  CHECK_FALSE(absorb_repetitions(parse("START -> a P P f ; P -> d P | e", al)));
}

TEST_CASE("a unit shown once and twice becomes a repetition within the prior odds",
          "[run_folding]") {
  // 9 demonstrations with one d e f, one with two: |A| = 9.
  const std::vector<std::string> al = {"a", "b", "c", "d", "e", "f", "g", "h", "i"};
  const InductionProblem p = problem(al, "a b c d e f g h i x9 ; a b c d e f d e f g h i");
  // The two readings, closed forms of M1 + D1 (ln 11 per symbol: 9 terminals, 2 rules):
  // the recursion 17 symbols, P used 11 times (1 continuation): −17 ln 11 − ln(12!/10!);
  // the optional second unit 17 symbols, counts 9 and 1: −17 ln 11 − ln(11!/9!).
  const InductionGrammar rec = parse("START -> a b c P g h i ; P -> d e f P | d e f", al);
  const InductionGrammar opt = parse("START -> a b c d e f Q h i ; Q -> d e f g | g", al);
  const double lp_rec = -17 * std::log(11.0) - std::log(132.0);
  const double lp_opt = -17 * std::log(11.0) - std::log(110.0);
  CHECK(fold_test_posterior(p, rec) == Approx(lp_rec).margin(1e-6));
  CHECK(fold_test_posterior(p, opt) == Approx(lp_opt).margin(1e-6));
  REQUIRE(lp_opt - lp_rec < 3.0);  // the enumeration wins by ln(132/110) = 0.18 nats only
  const std::string three = "a b c d e f d e f d e f g h i";
  // The defaults (16 chains of 400 iterations) find the optional unit; the odds take the
  // repetition instead.
  InduceOptions on;
  on.trace = false;
  const InduceResult r = induce::induce(p, on);
  INFO(show(r.best_dedup.grammar, al));
  CHECK(generates_all(p, r.best_dedup.grammar, three));
  CHECK_FALSE(r.best_score.ambiguous);
  InduceOptions off = on;
  off.repetition_log_odds = 0.0;
  const InduceResult r0 = induce::induce(p, off);
  INFO(show(r0.best_dedup.grammar, al));
  CHECK_FALSE(generates_all(p, r0.best_dedup.grammar, three));
}

TEST_CASE("counts 1 and 2 that strongly support the bound stay enumerated", "[run_folding]") {
  // 12 × x a y, 8 × x a a y: the enumeration beats the recursion by 5.54 nats > 3.
  const std::vector<std::string> al = {"x", "a", "y"};
  const InductionProblem p = problem(al, "x a y x12 ; x a a y x8");
  const double lp_enum =
      -9 * std::log(4.0) + std::lgamma(13.0) + std::lgamma(9.0) - std::lgamma(22.0);
  const double lp_rec =
      -9 * std::log(5.0) + std::lgamma(9.0) + std::lgamma(21.0) - std::lgamma(30.0);
  CHECK(fold_test_posterior(p, parse("START -> x a y | x a a y", al)) ==
        Approx(lp_enum).margin(1e-6));
  CHECK(fold_test_posterior(p, parse("START -> x P y ; P -> a P | a", al)) ==
        Approx(lp_rec).margin(1e-6));
  REQUIRE(lp_enum - lp_rec > 3.0);
  const InduceResult r = induce::induce(p, quick_options());
  INFO(show(r.best_dedup.grammar, al));
  const auto langs = finite_languages(r.best_dedup.grammar);
  REQUIRE(langs[0]);
  CHECK(*langs[0] == std::set<Rhs>{Rhs{0, 1, 2}, Rhs{0, 1, 1, 2}});
}

namespace {

// x u y for every string u of one to `max_run` symbols over {d, e} (symbols 1 and 2 of x d e y).
std::set<Rhs> choice_runs_between_x_and_y(std::size_t max_run) {
  std::set<Rhs> out;
  std::vector<Rhs> runs = {{}};
  for (std::size_t len = 1; len <= max_run; ++len) {
    std::vector<Rhs> longer;
    for (const Rhs& r : runs)
      for (Sym s : {Sym{1}, Sym{2}}) {
        Rhs u = r;
        u.push_back(s);
        Rhs w = {0};
        w.insert(w.end(), u.begin(), u.end());
        w.push_back(3);
        out.insert(w);
        longer.push_back(std::move(u));
      }
    runs = std::move(longer);
  }
  return out;
}

}  // namespace

TEST_CASE("fold_choice_runs reads (d | e)+ off demonstrations that differ in one place",
          "[run_folding]") {
  const std::vector<std::string> al = {"x", "d", "e", "y"};
  const InductionProblem p = problem(al, "x d y x3 ; x e y x2 ; x d e y ; x e d y");
  // No unit is shown twice in a row, so the plain folding finds nothing.
  CHECK_FALSE(fold_runs(p.corpus));
  const auto f = fold_choice_runs(p.corpus);
  REQUIRE(f);
  INFO(show(f->grammar, al));
  // C → d | e, P → C P | C, START → x P y.
  CHECK(f->grammar.rules[1] == std::vector<Rhs>{{1}, {2}});
  CHECK(f->grammar.rules[2] ==
        (std::vector<Rhs>{{nonterminal_sym(1), nonterminal_sym(2)}, {nonterminal_sym(1)}}));
  CHECK(f->grammar.rules[0] == std::vector<Rhs>{{0, nonterminal_sym(2), 3}});
  REQUIRE(f->units.size() == 1);
  CHECK(f->units[0].counts == std::vector<std::size_t>{1, 1, 2, 2});  // per distinct sequence
  CHECK(f->consecutive_counts());
  CHECK(mpg::induce_test::language_up_to(f->grammar, al.size(), 5) ==
        choice_runs_between_x_and_y(3));
}

TEST_CASE("fold_choice_runs: runs in one fixed order are optional steps, not a repetition",
          "[run_folding]") {
  // a b and c d are substitutable (x a b y, x c d y) and a b c d is a run of both (x a b c d y
  // against x e f y), but always in that order: no fold. Shown the other way round too, they
  // fold.
  const std::vector<std::string> al = {"x", "a", "b", "c", "d", "e", "f", "y"};
  const std::string ordered = "x a b y ; x c d y ; x a b c d y ; x e f y ; x y";
  CHECK_FALSE(fold_choice_runs(problem(al, ordered).corpus));
  // a b twice before c d is a repetition of a b followed by c d, still one order.
  CHECK_FALSE(fold_choice_runs(problem(al, ordered + " ; x a b a b c d y").corpus));
  const auto f = fold_choice_runs(problem(al, ordered + " ; x c d a b y").corpus);
  REQUIRE(f);
  INFO(show(f->grammar, al));
  CHECK(f->grammar.rules[1] == std::vector<Rhs>{{1, 2}, {3, 4}, {5, 6}});
  // A unit always shown four times, and a single demonstration: nothing to substitute.
  CHECK_FALSE(fold_choice_runs(problem({"x", "a", "y"}, "x a a a a y x5").corpus));
}

TEST_CASE("a choice unit shown once and twice becomes a repetition within the prior odds",
          "[run_folding]") {
  // x d y ×3, x e y ×2, x d e y, x e d y: |A| = 4.
  const std::vector<std::string> al = {"x", "d", "e", "y"};
  const InductionProblem p = problem(al, "x d y x3 ; x e y x2 ; x d e y ; x e d y");
  // Closed forms of M1 + D1. The repetition: 13 symbols over 4 + 3, P used 9 times (2
  // continuations), C 9 times (5 d, 4 e): −13 ln 7 − ln(10!/(1! 7!)) − ln(10!/(5! 4!)).
  // The enumerated runs: 14 symbols over 4 + 2, Q's counts 3, 2, 1, 1 of 7:
  // −14 ln 6 + ln(3! 3! 2! 1! 1! / 10!).
  const InductionGrammar rec = parse("START -> x P y ; P -> C P | C ; C -> d | e", al);
  const InductionGrammar enumerated = parse("START -> x Q y ; Q -> d | e | d e | e d", al);
  const double lp_rec = -13 * std::log(7.0) - std::log(360.0) - std::log(1260.0);
  const double lp_enum = -14 * std::log(6.0) + std::log(72.0) - std::lgamma(11.0);
  CHECK(fold_test_posterior(p, rec) == Approx(lp_rec).margin(1e-6));
  CHECK(fold_test_posterior(p, enumerated) == Approx(lp_enum).margin(1e-6));
  REQUIRE(lp_enum - lp_rec > 0.0);
  REQUIRE(lp_enum - lp_rec < 3.0);  // 2.41 nats: the bound is not strongly supported
  InduceOptions on;
  on.trace = false;
  const InduceResult r = induce::induce(p, on);
  INFO(show(r.best_dedup.grammar, al));
  CHECK_FALSE(r.best_score.ambiguous);
  CHECK(mpg::induce_test::language_up_to(r.best_dedup.grammar, al.size(), 6) ==
        choice_runs_between_x_and_y(4));
  InduceOptions off = on;
  off.repetition_log_odds = 0.0;
  const InduceResult r0 = induce::induce(p, off);
  INFO(show(r0.best_dedup.grammar, al));
  CHECK_FALSE(generates_all(p, r0.best_dedup.grammar, "x d e d y"));
}

TEST_CASE("a choice unit whose counts strongly support the bound stays enumerated",
          "[run_folding]") {
  // x d y, x e y, x d e y and x e d y twice each.
  const std::vector<std::string> al = {"x", "d", "e", "y"};
  const InductionProblem p = problem(al, "x d y x2 ; x e y x2 ; x d e y x2 ; x e d y x2");
  // The enumeration: 14 symbols over 4 + 2, counts 2, 2, 2, 2 of 8. The repetitions: as C⁺
  // (13 symbols over 4 + 3; P: 4 continuations, 8 ends; C: 6 d, 6 e) and as one rule
  // P → d P | e P | d | e (14 symbols over 4 + 2; counts 2, 2, 4, 4 of 12).
  const double lp_enum =
      -14 * std::log(6.0) + std::lgamma(4.0) + 4 * std::lgamma(3.0) - std::lgamma(12.0);
  const double lp_rec_c = -13 * std::log(7.0) + std::lgamma(5.0) + std::lgamma(9.0) -
                          std::lgamma(14.0) + 2 * std::lgamma(7.0) - std::lgamma(14.0);
  const double lp_rec_p = -14 * std::log(6.0) + std::lgamma(4.0) + 2 * std::lgamma(3.0) +
                          2 * std::lgamma(5.0) - std::lgamma(16.0);
  CHECK(fold_test_posterior(p, parse("START -> x Q y ; Q -> d | e | d e | e d", al)) ==
        Approx(lp_enum).margin(1e-6));
  CHECK(fold_test_posterior(p, parse("START -> x P y ; P -> C P | C ; C -> d | e", al)) ==
        Approx(lp_rec_c).margin(1e-6));
  CHECK(fold_test_posterior(p, parse("START -> x P y ; P -> d P | e P | d | e", al)) ==
        Approx(lp_rec_p).margin(1e-6));
  REQUIRE(lp_enum - std::max(lp_rec_c, lp_rec_p) > 3.0);  // 5.43 nats
  const InduceResult r = induce::induce(p, quick_options());
  INFO(show(r.best_dedup.grammar, al));
  const auto langs = finite_languages(r.best_dedup.grammar);
  REQUIRE(langs[0]);
  CHECK(langs[0]->contains(Rhs{0, 1, 2, 3}));
  CHECK(langs[0]->contains(Rhs{0, 2, 1, 3}));
  CHECK_FALSE(langs[0]->contains(Rhs{0, 1, 2, 1, 3}));
}
