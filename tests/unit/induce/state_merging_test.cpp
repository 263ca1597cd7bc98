// SPDX-License-Identifier: Apache-2.0
// Tests of the inducer's regular generalisation (grammar/induce/state_merging.hpp,
// regular_candidates.hpp): the expression store's simplifications, the languages of merged
// automata against their closed forms by brute force over every short string, and the removal of
// unused productions.
#include <catch2/catch.hpp>

#include <set>

#include "grammar/induce/induce.hpp"
#include "grammar/induce/regular_candidates.hpp"
#include "induce_test_util.hpp"

using namespace mpg::grammar;
using namespace mpg::induce;
using mpg::induce_test::language_up_to;
using mpg::induce_test::parse;
using mpg::induce_test::problem;

namespace {

// The grammar of the merged automaton with k-tails of length k (merging only states of equal
// depth with `same_depth`).
InductionGrammar merged_grammar(const InductionProblem& p, int k, bool same_depth = false) {
  RegexStore store;
  StateMergeOptions options;
  options.k = k;
  options.same_depth = same_depth;
  const auto re = merged_language(p.corpus, options, store);
  REQUIRE(re);
  const auto g = regex_grammar(store, *re);
  REQUIRE(g);
  REQUIRE(is_valid(*g, p.alphabet.size()));
  return *g;
}

// The closed form { prefix unit^k suffix : k ≥ 0 } up to max_length symbols.
std::set<Rhs> repetitions(const Rhs& prefix, const Rhs& unit, const Rhs& suffix,
                          std::size_t max_length) {
  std::set<Rhs> out;
  for (Rhs s = prefix; s.size() + suffix.size() <= max_length;
       s.insert(s.end(), unit.begin(), unit.end())) {
    Rhs full = s;
    full.insert(full.end(), suffix.begin(), suffix.end());
    out.insert(full);
  }
  return out;
}

}  // namespace

TEST_CASE("the expression store simplifies as it interns", "[state-merging]") {
  RegexStore s;
  const auto a = s.symbol(0), b = s.symbol(1);
  CHECK(s.concat(s.empty(), a) == a);
  CHECK(s.concat(a, s.empty()) == a);
  CHECK(s.alternation(a, b) == s.alternation(b, a));
  CHECK(s.alternation(a, a) == a);
  CHECK(s.concat(s.concat(a, b), a) == s.concat(a, s.concat(b, a)));
  CHECK(s.star(s.star(a)) == s.star(a));
  CHECK(s.star(s.empty()) == s.empty());
  CHECK(s.alternation(s.empty(), s.star(a)) == s.star(a));
  CHECK(s.star(s.alternation(s.empty(), a)) == s.star(a));
  CHECK(s.without_empty(s.alternation(s.empty(), s.concat(a, b))) == s.concat(a, b));
  CHECK(s.nullable(s.alternation(s.empty(), a)));
  CHECK_FALSE(s.nullable(s.concat(a, s.star(b))));
}

TEST_CASE("a repeated unit merges into a loop: c (a b)* d", "[state-merging]") {
  // Alphabet a, b, c, d = 0..3; the unit a b demonstrated 1, 2 and 3 times.
  const InductionProblem p =
      problem({"a", "b", "c", "d"}, "c a b d ; c a b a b d ; c a b a b a b d");
  const InductionGrammar g = merged_grammar(p, 1);
  const std::set<Rhs> expected = repetitions({2}, {0, 1}, {3}, 9);  // closed form: c (a b)^k d
  CHECK(language_up_to(g, 4, 9) == expected);
}

TEST_CASE("independent choices merge into their product", "[state-merging]") {
  // (a | b c) (x | y) with b c y never demonstrated; a = 0, b = 1, c = 2, x = 3, y = 4.
  const InductionProblem p = problem({"a", "b", "c", "x", "y"}, "a x ; a y ; b c x");
  const InductionGrammar g = merged_grammar(p, 1);
  const std::set<Rhs> expected{{0, 3}, {0, 4}, {1, 2, 3}, {1, 2, 4}};
  CHECK(language_up_to(g, 5, 6) == expected);
}

TEST_CASE("a loop closes only over a part that is repeated in a demonstration", "[state-merging]") {
  // a x b x c: the states before the two x share the future x, but merging them would close a
  // loop over x b, which no demonstration repeats: the language stays the demonstration.
  const InductionProblem once = problem({"a", "b", "c", "x"}, "a x b x c");
  for (int k : {1, 2})
    CHECK(language_up_to(merged_grammar(once, k), 4, 9) == std::set<Rhs>{{0, 3, 1, 3, 2}});
  // a x b x b x c repeats x b: with k = 1 the loop closes, a (x b)* x c, every count.
  const InductionProblem twice = problem({"a", "b", "c", "x"}, "a x b x b x c");
  const std::set<Rhs> loop = repetitions({0}, {3, 1}, {3, 2}, 9);  // closed form: a (x b)^j x c
  CHECK(language_up_to(merged_grammar(twice, 1), 4, 9) == loop);
  // An optional part stays optional: a (d e)? b c, not a (d e)* b c.
  const InductionProblem optional = problem({"a", "b", "c", "d", "e"}, "a b c ; a d e b c");
  CHECK(language_up_to(merged_grammar(optional, 1), 5, 9) ==
        std::set<Rhs>{{0, 1, 2}, {0, 3, 4, 1, 2}});
}

TEST_CASE("every demonstration is in every candidate's language", "[state-merging]") {
  const InductionProblem p =
      problem({"a", "b", "c", "d", "e"}, "a b c ; a d c ; e a b c e ; a b b b c ; d d");
  const std::vector<InductionGrammar> candidates = regular_candidates(p.corpus, p.alphabet.size());
  REQUIRE_FALSE(candidates.empty());
  for (const InductionGrammar& g : candidates) {
    const std::set<Rhs> lang = language_up_to(g, 5, 5);
    for (const Sequence& d : p.corpus.sequences) CHECK(lang.count(Rhs(d.begin(), d.end())) == 1);
  }
}

TEST_CASE("productions no demonstration uses are removed", "[state-merging]") {
  const std::vector<std::string> al = {"a", "b", "c"};
  // START -> a P c | a c | b ; P -> b P | b: the demonstrations use neither a c nor b.
  const InductionGrammar g = parse("START -> a P c | a c | b ; P -> b P | b", al);
  const InductionProblem p = problem(al, "a b c ; a b b c");
  Scorer scorer(p, PriorParams{});
  const Score s = scorer.score(g);
  REQUIRE(s.valid);
  const InductionGrammar pruned = without_unused(g, s.usage);
  CHECK(canonicalize(pruned).hash == canonicalize(parse("START -> a P c ; P -> b P | b", al)).hash);
}

TEST_CASE("merging by position generalises to the free combination of equal-length choices",
          "[state-merging]") {
  // Three of the eight sequences of (a b | c d)^3; merging only states of the same depth gives
  // all eight and nothing longer or shorter (no loop can close).
  const InductionProblem p =
      problem({"a", "b", "c", "d"}, "a b a b c d ; c d a b a b ; a b c d c d");
  const InductionGrammar g = merged_grammar(p, 1, true);
  std::set<Rhs> expected;
  for (int m = 0; m < 8; ++m) {
    Rhs s;
    for (int i = 2; i >= 0; --i) {
      const bool board = ((m >> i) & 1) != 0;
      s.insert(s.end(),
               board ? std::initializer_list<Sym>{0, 1} : std::initializer_list<Sym>{2, 3});
    }
    expected.insert(s);
  }
  CHECK(language_up_to(g, 4, 8) == expected);
}
