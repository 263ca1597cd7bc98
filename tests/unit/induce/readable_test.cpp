// SPDX-License-Identifier: Apache-2.0
// Tests of the inducer's rewrite for the reader (grammar/induce/readable.hpp): repeated units and
// optional runs get rules of their own, the language (by brute force over short strings) and the
// likelihood of the demonstrations stay the same.
#include <catch2/catch.hpp>

#include <cmath>

#include "grammar/induce/induce_report.hpp"
#include "grammar/induce/readable.hpp"
#include "induce_test_util.hpp"

using namespace mpg::grammar;
using namespace mpg::induce;
using mpg::induce_test::language_up_to;
using mpg::induce_test::parse;
using mpg::induce_test::problem;

namespace {

const std::vector<std::string> kReadableAlphabet = {"a", "b", "c", "d", "e"};

std::uint64_t readable_hash(const InductionGrammar& g) {
  return canonicalize(g).hash;
}

}  // namespace

TEST_CASE("a repeated unit written inline gets its own rule", "[readable]") {
  const InductionGrammar g = parse("START -> a R e ; R -> b c R | b c", kReadableAlphabet);
  const InductionGrammar r = readable(g, Frames{});
  CHECK(readable_hash(r) ==
        readable_hash(parse("START -> a R e ; R -> U R | U ; U -> b c", kReadableAlphabet)));
  CHECK(language_up_to(r, 5, 7) == language_up_to(g, 5, 7));
  // Left recursion, and a unit that already has a rule (reused, not copied).
  const InductionGrammar left = parse("START -> R e ; R -> R U | U ; U -> b c", kReadableAlphabet);
  CHECK(readable_hash(readable(left, Frames{})) == readable_hash(left));
  // A one-symbol unit stays as it is.
  const InductionGrammar one = parse("START -> R e ; R -> b R | b", kReadableAlphabet);
  CHECK(readable_hash(readable(one, Frames{})) == readable_hash(one));
}

TEST_CASE("an optional run gets its own rule", "[readable]") {
  const InductionGrammar g = parse("START -> a b c d e | a b e", kReadableAlphabet);
  const InductionGrammar r = readable(g, Frames{});
  CHECK(readable_hash(r) ==
        readable_hash(parse("START -> a b O e | a b e ; O -> c d", kReadableAlphabet)));
  CHECK(has_nonterminal_for(r, {Rhs{2, 3}}));
  CHECK(language_up_to(r, 5, 6) == language_up_to(g, 5, 6));
  // A run of one symbol is not a sub-task of its own.
  const InductionGrammar single = parse("START -> a c e | a e", kReadableAlphabet);
  CHECK(readable_hash(readable(single, Frames{})) == readable_hash(single));
}

TEST_CASE("the rewrite keeps the likelihood of the demonstrations", "[readable]") {
  const InductionGrammar g =
      parse("START -> a R e | a e ; R -> b c d R | b c d", kReadableAlphabet);
  const InductionProblem p = problem(kReadableAlphabet, "a b c d e x3 ; a b c d b c d e x2 ; a e");
  Scorer scorer(p, PriorParams{});
  const Score before = scorer.score(g), after = scorer.score(readable(g, Frames{}));
  REQUIRE(before.valid);
  REQUIRE(after.valid);
  CHECK(after.log_likelihood == Approx(before.log_likelihood).epsilon(1e-12));
}

TEST_CASE("a frame instance written inline gets its own rule", "[readable]") {
  // a _ c is a frequent frame (fillers b and d); the instance a P c inside START is named.
  const InductionProblem p = problem(kReadableAlphabet, "a b c e ; a d c e");
  const Frames f = frequent_frames(p.corpus, kReadableAlphabet.size());
  const InductionGrammar g = parse("START -> a P c e ; P -> b | d", kReadableAlphabet);
  const InductionGrammar r = readable(g, f);
  CHECK(readable_hash(r) ==
        readable_hash(parse("START -> F e ; F -> a P c ; P -> b | d", kReadableAlphabet)));
  CHECK(language_up_to(r, 5, 6) == language_up_to(g, 5, 6));
  // Without the frame, or when the production is the instance itself, nothing changes.
  CHECK(readable_hash(readable(g, Frames{})) == readable_hash(g));
  const InductionGrammar whole = parse("START -> a P c ; P -> b | d", kReadableAlphabet);
  CHECK(readable_hash(readable(whole, f)) == readable_hash(whole));
  // Two instances that share symbols (a _ c and b _ d in a b c d) are left alone.
  const InductionProblem q = problem(kReadableAlphabet, "a b c d ; a e c d ; b e d");
  const Frames fq = frequent_frames(q.corpus, kReadableAlphabet.size());
  REQUIRE(fq.has(0, 2));
  REQUIRE(fq.has(1, 3));
  const InductionGrammar overlapping = parse("START -> a b c d e", kReadableAlphabet);
  CHECK(readable_hash(readable(overlapping, fq)) == readable_hash(overlapping));
}

TEST_CASE("a frame instance that cuts a run done twice gets no rule", "[readable]") {
  // shared-2 of the suite at N = 10: c d a b (e | f) a b, the sub-task a b done twice. The
  // frame b _ a (fillers e and f) would take the end of one a b and the start of the other.
  const std::vector<std::string> al = {"a", "b", "c", "d", "e", "f"};
  const InductionProblem p = problem(al, "c d a b e a b x5 ; c d a b f a b x5");
  const Frames f = frequent_frames(p.corpus, al.size());
  REQUIRE(f.has(1, 0));
  const InductionGrammar g = parse("START -> c d a b P a b ; P -> e | f", al);
  CHECK(readable_hash(readable(g, f)) == readable_hash(g));
  // With one a b only, nothing is cut and the instance b P a gets its rule as before.
  const InductionProblem q = problem(al, "c d a b e a d x5 ; c d a b f a d x5");
  const Frames fq = frequent_frames(q.corpus, al.size());
  REQUIRE(fq.has(1, 0));
  const InductionGrammar h = parse("START -> c d a b P a d ; P -> e | f", al);
  CHECK(readable_hash(readable(h, fq)) ==
        readable_hash(parse("START -> c d a F d ; F -> b P a ; P -> e | f", al)));
}

TEST_CASE("a choice between whole turns names each turn", "[readable]") {
  // Demonstrations begin with a or c and end with e: a b e and c d e are whole turns, c d is not.
  const InductionProblem p = problem(kReadableAlphabet, "a b e c d e ; c d e c d e");
  const Frames f = frequent_frames(p.corpus, kReadableAlphabet.size());
  const InductionGrammar g = parse("START -> X X ; X -> a b e | c d e | d", kReadableAlphabet);
  const InductionGrammar r = readable(g, f);
  INFO(mpg::induce_test::show(r, kReadableAlphabet));
  CHECK(readable_hash(r) ==
        readable_hash(
            parse("START -> X X ; X -> A | C | d ; A -> a b e ; C -> c d e", kReadableAlphabet)));
  CHECK(language_up_to(r, 5, 6) == language_up_to(g, 5, 6));
  // A run that is not a whole turn and shares an end with another alternative stays inline
  // (b is the last symbol of both), and so do START's alternatives.
  const InductionGrammar part = parse("START -> X e ; X -> a b | c b", kReadableAlphabet);
  CHECK(readable_hash(readable(part, f)) == readable_hash(part));
  // Runs with ends of their own are units: each gets a rule.
  const InductionGrammar units = parse("START -> X e ; X -> a b | c d", kReadableAlphabet);
  CHECK(readable_hash(readable(units, f)) ==
        readable_hash(parse("START -> X e ; X -> A | C ; A -> a b ; C -> c d", kReadableAlphabet)));
  const InductionGrammar top = parse("START -> a b e | c d e", kReadableAlphabet);
  CHECK(readable_hash(readable(top, f)) == readable_hash(top));
}
