// SPDX-License-Identifier: Apache-2.0
// Tests of the generalising polish moves (grammar/induce/generalise.hpp) and of the four
// behaviours of issue 10: recursion reached, a^4 stays, unstructured stays (factoring reached
// is not yet: docs/induction.md, "Generalisation").
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "grammar/induce/generalise.hpp"
#include "grammar/induce/induce_polish.hpp"
#include "grammar/induce/induce_report.hpp"
#include "induce_test_util.hpp"

using namespace mpg::grammar;
using namespace mpg::induce;
using mpg::induce_test::parse;
using mpg::induce_test::problem;
using mpg::induce_test::show;

namespace {

std::uint64_t canon(const InductionGrammar& g) {
  return canonicalize(dedup(g).grammar).hash;
}

// Whether the grammar (fitted by EM on p) generates every sequence of `extra` (space-separated).
bool generates(const InductionProblem& p, const InductionGrammar& g, const std::string& extra) {
  const InductionProblem q = problem(p.alphabet, extra);
  Scorer s(q, PriorParams{});
  return s.score(g).valid;
}

}  // namespace

TEST_CASE("repeat folds runs into a right-recursive non-terminal", "[generalise]") {
  const std::vector<std::string> al = {"a", "b"};
  const InductionGrammar g = parse("START -> a a a b | a b", al);
  const auto runs = apply_repeat(g, 0, false);
  REQUIRE(runs);
  CHECK(canon(*runs) == canon(parse("START -> P b | a b ; P -> a P | a", al)));
  const auto all = apply_repeat(g, 0, true);
  REQUIRE(all);
  CHECK(canon(*all) == canon(parse("START -> P b ; P -> a P | a", al)));
  CHECK_FALSE(apply_repeat(parse("START -> a b a", al), 0, false));
  CHECK(repeat_domain(g) == std::vector<Sym>{0});
}

TEST_CASE("factor replaces aligned productions by the product of the choices", "[generalise]") {
  const std::vector<std::string> al = {"g", "h", "p", "q", "x"};
  const InductionGrammar g = parse("START -> g x p | h x q", al);
  const auto f = apply_factor(g, 0);
  REQUIRE(f);
  CHECK(canon(*f) == canon(parse("START -> Y x Z ; Y -> g | h ; Z -> p | q", al)));
  CHECK_FALSE(apply_factor(parse("START -> g p | g q", al), 0));    // one varying position
  CHECK_FALSE(apply_factor(parse("START -> g p | h q x", al), 0));  // unequal lengths
  CHECK_FALSE(apply_factor(parse("START -> g p", al), 0));
}

TEST_CASE("the polish reaches recursion when the counts are geometric", "[generalise]") {
  // Counts 16, 8, 4, 2 of (a b c)^k (52 units in 30 demonstrations): the recursive grammar's
  // Dirichlet marginal beats the enumeration's (computed below by hand).
  const std::vector<std::string> al = {"a", "b", "c"};
  const InductionProblem p =
      problem(al, "a b c x16 ; a b c a b c x8 ; a b c a b c a b c x4 ; a b c a b c a b c a b c x2");
  const InductionGrammar flat = parse("START -> U | U U | U U U | U U U U ; U -> a b c", al);
  Scorer scorer(p, PriorParams{});
  // Closed forms, α = 1: the enumeration ln[3! Π c_i! / (30 + 3)!], the recursion
  // ln[Γ(23) Γ(31) / Γ(54)] (22 continuations, 30 stops), START and UNIT deterministic.
  const double enumerated = std::lgamma(4.0) + std::lgamma(17.0) + std::lgamma(9.0) +
                            std::lgamma(5.0) + std::lgamma(3.0) - std::lgamma(34.0);
  const double recursive = std::lgamma(23.0) + std::lgamma(31.0) - std::lgamma(54.0);
  REQUIRE(recursive > enumerated);
  const InductionGrammar rec = parse("START -> P ; P -> U P | U ; U -> a b c", al);
  const Score sr = scorer.score(rec), se = scorer.score(flat);
  const double occam_r = sr.log_priors[static_cast<std::size_t>(PriorKind::Marginal)] -
                         sr.log_priors[static_cast<std::size_t>(PriorKind::GeometricPoisson)];
  const double occam_e = se.log_priors[static_cast<std::size_t>(PriorKind::Marginal)] -
                         se.log_priors[static_cast<std::size_t>(PriorKind::GeometricPoisson)];
  CHECK(sr.log_likelihood + occam_r == Approx(recursive).margin(1e-6));
  CHECK(se.log_likelihood + occam_e == Approx(enumerated).margin(1e-6));
  const Frames f = frequent_frames(p.corpus, al.size());
  const PolishResult r =
      polish(p, scorer, PriorKind::Marginal, canonicalize(flat), TieBreak::Structure, f);
  INFO(show(r.grammar.grammar, al));
  CHECK(generates(p, r.grammar.grammar, "a b c a b c a b c a b c a b c a b c a b c a b c"));
}

TEST_CASE("one fixed sequence a^4 stays a^4", "[generalise]") {
  const std::vector<std::string> al = {"a"};
  const InductionProblem p = problem(al, "a a a a x5");
  InduceOptions o;
  o.trace = false;
  o.chains = 4;
  o.iterations = 100;
  const InduceResult r = induce::induce(p, o);
  INFO(show(r.best_dedup.grammar, al));
  const auto langs = finite_languages(r.best_dedup.grammar);
  REQUIRE(langs[0]);
  CHECK(*langs[0] == std::set<Rhs>{Rhs{0, 0, 0, 0}});
}

TEST_CASE("20 demonstrations without repeated structure stay close to the data", "[generalise]") {
  std::vector<std::string> al;
  for (int i = 0; i < 12; ++i) {
    std::string name = std::to_string(i);
    name.insert(name.begin(), 't');
    al.push_back(name);
  }
  // 20 sequences of 3-7 terminals from a fixed linear congruential generator.
  std::uint64_t state = 12345;
  auto next = [&](std::uint64_t n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (state >> 33) % n;
  };
  std::string demos;
  std::set<Rhs> demo_set;
  for (int d = 0; d < 20; ++d) {
    Rhs s;
    const auto len = 3 + next(5);
    for (std::uint64_t i = 0; i < len; ++i) s.push_back(static_cast<Sym>(next(12)));
    demo_set.insert(s);
    for (Sym t : s) {
      demos.append(al[t]);
      demos.push_back(' ');
    }
    if (d < 19) demos.append("; ");
  }
  const InductionProblem p = problem(al, demos);
  InduceOptions o;
  o.trace = false;
  o.chains = 4;
  o.iterations = 200;
  const InduceResult r = induce::induce(p, o);
  INFO(show(r.best_dedup.grammar, al));
  const auto langs = finite_languages(r.best_dedup.grammar, 4096, 64);
  REQUIRE(langs[0]);  // finite: no recursion was invented
  CHECK(langs[0]->size() <= 2 * demo_set.size());
}

TEST_CASE("subsume generalises a non-terminal into a repetition's language", "[generalise]") {
  const std::vector<std::string> al = {"a", "b", "c", "d", "e", "f", "g"};
  // N = b c | b c (a | b c)⁺ | a⁺ is a part of R = (a | b c)⁺; A (a⁺) is used by N alone.
  const InductionGrammar g = parse(
      "START -> N d e | N d e T ; N -> b c | b c R | A ; A -> a | a A ; R -> C | C R ;"
      " C -> b c | a ; T -> f g",
      al);
  CHECK(subsume_targets(g) == std::vector<std::uint32_t>{2, 3});
  const auto s = apply_subsume(g, 1, 3);
  REQUIRE(s);
  INFO(show(*s, al));
  CHECK(is_valid(*s, al.size()));  // A is gone with N, the rules renumbered
  CHECK(canon(*s) ==
        canon(parse("START -> R d e | R d e T ; R -> C | C R ; C -> b c | a ; T -> f g", al)));
  CHECK_FALSE(apply_subsume(g, 0, 3));  // START stays
  CHECK_FALSE(apply_subsume(g, 3, 3));
  CHECK_FALSE(apply_subsume(g, 1, 7));
}

TEST_CASE("the polish reaches a repetition whose unit is a choice", "[generalise]") {
  // (a | b c)⁺ d e: the merged choice's repetition R exists beside N, and only subsume makes the
  // demonstrations' prefix one repetition (merging N and R derives b c twice).
  const std::vector<std::string> al = {"a", "b", "c", "d", "e"};
  const InductionProblem p = problem(al,
                                     "b c d e x3 ; a d e x2 ; b c a d e ; a a d e ; b c b c d e ;"
                                     "b c a b c d e ; b c b c a d e ; a a a d e");
  const InductionGrammar start = parse(
      "START -> N d e ; N -> b c | b c R | A ; A -> a | a A ; R -> C | C R ; C -> b c | a", al);
  Scorer scorer(p, PriorParams{});
  const Score s0 = scorer.score(start);
  REQUIRE(s0.valid);
  REQUIRE_FALSE(s0.ambiguous);
  const Frames frames = frequent_frames(p.corpus, al.size());
  const PolishResult r =
      polish(p, scorer, PriorKind::Description, canonicalize(start), TieBreak::Structure, frames);
  INFO(show(r.grammar.grammar, al));
  REQUIRE(r.score.valid);
  CHECK_FALSE(r.score.ambiguous);
  CHECK(r.score.log_posterior(PriorKind::Description) > s0.log_posterior(PriorKind::Description));
  // Strings of (a | b c)⁺ d e that no demonstration shows: b c after a.
  CHECK(generates(p, r.grammar.grammar, "a b c a d e ; a a b c d e ; a b c b c b c d e"));
  CHECK_FALSE(generates(p, r.grammar.grammar, "d e"));
}

TEST_CASE("prefix and optional write optional runs as a chain of rules", "[generalise]") {
  const std::vector<std::string> al = {"a", "b", "c", "d", "x"};
  // prefix: the two productions starting x a share it; x d stays.
  const InductionGrammar g = parse("START -> x a b | x a c | x d", al);
  const auto pre = apply_prefix(g, 0, {4, 0}, false);
  REQUIRE(pre);
  CHECK(canon(*pre) == canon(parse("START -> x a Y | x d ; Y -> b | c", al)));
  const auto suf = apply_prefix(parse("START -> a b | c b | d", al), 0, {1}, true);
  REQUIRE(suf);
  CHECK(canon(*suf) == canon(parse("START -> Y b | d ; Y -> a | c", al)));
  CHECK_FALSE(apply_prefix(g, 0, {4, 3}, false));  // one production only
  CHECK_FALSE(apply_prefix(g, 0, {}, false));
  // optional: a b? before c | d, with and without the run: V1 = V2 = {c, d}.
  const InductionGrammar opt = parse("START -> a b c | a b d | c | d", al);
  const auto o = apply_optional(opt, 0, {0, 1}, false);
  REQUIRE(o);
  CHECK(canon(*o) == canon(parse("START -> a b Y | Y ; Y -> c | d", al)));
  // V1 = {c}, V2 = {c, d}: the language grows by a b d.
  const auto grown = apply_optional(parse("START -> a b c | c | d", al), 0, {0, 1}, false);
  REQUIRE(grown);
  CHECK(canon(*grown) == canon(parse("START -> a b Y | Y ; Y -> c | d", al)));
  // The mirror image: c (a b)?
  const auto right = apply_optional(parse("START -> c a b | c", al), 0, {0, 1}, true);
  REQUIRE(right);
  CHECK(canon(*right) == canon(parse("START -> Y a b | Y ; Y -> c", al)));
  CHECK_FALSE(apply_optional(parse("START -> a b c | d", al), 0, {0, 1}, false));  // no v shared
  CHECK_FALSE(apply_optional(parse("START -> a b c | a b | c", al), 0, {0, 1}, false));  // ε
  CHECK(affix_domain(parse("START -> a b c | a d", al), 0, false) == std::vector<Rhs>{{0}, {0, 1}});
}

TEST_CASE("the polish writes two optional runs as a chain, the language exact", "[generalise]") {
  // x w (a b)? (c d)? y, all four combinations demonstrated, the two runs independent (a b in 5
  // of 10, c d in 3 of 5 with it and 3 of 5 without). Each step is cheaper under Eq. D1 (the
  // Occam factors aside): prefix writes 24 symbols over 7 + 1 as 4 + 16 over 7 + 2 (24 ln 8 =
  // 49.9 > 20 ln 9 = 43.9), optional then as 4 + 6 + 6 over 7 + 3 (16 ln 10 = 36.8), and the
  // chain's likelihood equals the enumeration's at their ML estimates (independent runs).
  const std::vector<std::string> al = {"x", "w", "a", "b", "c", "d", "y"};
  const InductionProblem p =
      problem(al, "x w a b c d y x3 ; x w a b y x2 ; x w c d y x3 ; x w y x2");
  const InductionGrammar flat = parse("START -> x w a b c d y | x w a b y | x w c d y | x w y", al);
  Scorer scorer(p, PriorParams{});
  const Score s0 = scorer.score(flat);
  const Frames frames = frequent_frames(p.corpus, al.size());
  const PolishResult r =
      polish(p, scorer, PriorKind::Description, canonicalize(flat), TieBreak::Structure, frames);
  INFO(show(r.grammar.grammar, al));
  REQUIRE(r.score.valid);
  CHECK_FALSE(r.score.ambiguous);
  CHECK(r.score.log_posterior(PriorKind::Description) > s0.log_posterior(PriorKind::Description));
  // The same language: every combination, nothing else (no run twice, none out of order).
  CHECK(generates(p, r.grammar.grammar, "x w a b c d y ; x w a b y ; x w c d y ; x w y"));
  CHECK_FALSE(generates(p, r.grammar.grammar, "x w a b a b y"));
  CHECK_FALSE(generates(p, r.grammar.grammar, "x w c d a b y"));
  CHECK_FALSE(generates(p, r.grammar.grammar, "x w c d c d y"));
  // Written as the chain: START → x w Y1, Y1 → a b Y2 | Y2, Y2 → c d y | y.
  CHECK(canon(r.grammar.grammar) ==
        canon(parse("START -> x w Y ; Y -> a b Z | Z ; Z -> c d y | y", al)));
}
