// SPDX-License-Identifier: Apache-2.0
// Unit tests of the polish and tie-break (grammar/induce_polish.hpp): boundary shifts, frequent
// frames, the frame-weighted chunk proposal, the tie key and the greedy ascent on tic-tac-toe.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "grammar/induce/induce_polish.hpp"
#include "grammar/induce/induce_report.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;
using induce_test::parse;
using induce_test::show;

namespace {

const std::vector<std::string> kAbcde = {"a", "b", "c", "d", "e"};
const std::vector<std::string> kTtt = {"pick_far", "close",     "place_right", "open",
                                       "home",     "pick_near", "place_left"};
const std::string kTttDemos =
    "pick_far close place_right open home x5 ; pick_near close place_right open home x3 ;"
    "pick_far close place_left open home x4 ; pick_near close place_left open home x3";

Rhs words(const std::vector<std::string>& alphabet, const std::string& text) {
  return parse("START -> " + text, alphabet).rules[0][0];
}

bool whole_turns(const InductionGrammar& g) {
  const Rhs l = words(kTtt, "close place_left open"), r = words(kTtt, "close place_right open");
  return has_nonterminal_for(g, {l, r}) ||
         (has_nonterminal_for(g, {l}) && has_nonterminal_for(g, {r}));
}

// The optimum of the issue (Table 2's structure with the pick under each place): START → N1
// home | N2 home, N1 → pick L, N2 → pick R, L and R whole turns. ln posterior −24.9798.
const char* const kTurns =
    "START -> N1 home | N2 home ; N1 -> pick_far L | pick_near L ; N2 -> pick_far R | pick_near R ;"
    "L -> close place_left open ; R -> close place_right open";
// A grammar of exactly the same posterior that a chain found (seed 1 before the polish): the
// turn split as `close place_right` + `open home`.
const char* const kSplitTurns =
    "START -> pick_far C2 | pick_near C1 ; C1 -> close place_left OH | CR OH ;"
    "C2 -> close place_left OH | CR OH ; CR -> close place_right ; OH -> open home";

}  // namespace

TEST_CASE("boundary shifts move one symbol across an end and keep the language", "[polish]") {
  const InductionGrammar g = parse("START -> A d | b A d ; A -> a c", kAbcde);
  const auto ext = apply_shift(g, Shift{1, true, true});
  REQUIRE(ext);
  CHECK(*ext == parse("START -> A | b A ; A -> a c d", kAbcde));
  const auto back = apply_shift(*ext, Shift{1, true, false});
  REQUIRE(back);
  CHECK(*back == g);
  CHECK(finite_languages(*ext)[0] == finite_languages(g)[0]);
  // Left: the first occurrence of A starts a production, so nothing precedes every occurrence.
  CHECK_FALSE(apply_shift(g, Shift{1, false, true}));
  // Shrink left: both productions of A start with a.
  const InductionGrammar h = parse("START -> b A | A e ; A -> a c | a d", kAbcde);
  const auto shr = apply_shift(h, Shift{1, false, false});
  REQUIRE(shr);
  CHECK(*shr == parse("START -> b a A | a A e ; A -> c | d", kAbcde));
  CHECK(finite_languages(*shr)[0] == finite_languages(h)[0]);
  // Shrink right: the productions end differently.
  CHECK_FALSE(apply_shift(h, Shift{1, true, false}));
  // Never START.
  CHECK_FALSE(apply_shift(h, Shift{0, true, false}));
}

TEST_CASE("frequent frames: a x b for two distinct x", "[polish]") {
  const auto p = induce_test::problem(kAbcde, "a b c ; a d c ; a b e ; e b e");
  const Frames f = frequent_frames(p.corpus, kAbcde.size());
  CHECK(f.has(0, 2));        // a _ c: b, d
  CHECK_FALSE(f.has(0, 4));  // a _ e: b only
  CHECK_FALSE(f.has(4, 4));  // e _ e: b only
  CHECK(is_frame_instance(words(kAbcde, "a e c"), f));
  CHECK(is_frame_instance(Rhs{0, nonterminal_sym(1), 2}, f));
  CHECK_FALSE(is_frame_instance(words(kAbcde, "a b e"), f));
  CHECK_FALSE(is_frame_instance(words(kAbcde, "a c"), f));
  CHECK_FALSE(is_frame_instance(words(kAbcde, "a b c d"), f));
}

TEST_CASE("repeats proposal weights frame instances that are no maximal repeat", "[polish]") {
  const auto p = induce_test::problem(kTtt, kTttDemos);
  const InductionGrammar g = initial_grammar(p.corpus);
  const Frames f = frequent_frames(p.corpus, kTtt.size());
  const std::vector<double> usage(g.production_count(), 1.0);
  const Domains with = compute_domains(g, p.relation, ProposalOptions{}, usage, &f);
  const Domains without = compute_domains(g, p.relation, ProposalOptions{}, usage, nullptr);
  const Rhs turn = words(kTtt, "close place_left open");
  const std::size_t i = with.find_chunk(turn);
  REQUIRE(i != SIZE_MAX);
  REQUIRE(without.find_chunk(turn) == i);
  const double uniform_share = 0.1 / static_cast<double>(with.chunk.size());
  CHECK(without.chunk_prob[i] == Approx(uniform_share));  // always followed by home
  CHECK(with.chunk_prob[i] > 10 * uniform_share);
}

TEST_CASE("the tie key counts frame instances; better() uses it only on ties", "[polish]") {
  const auto p = induce_test::problem(kTtt, kTttDemos);
  const Frames f = frequent_frames(p.corpus, kTtt.size());
  Scorer scorer(p, PriorParams{5, 2, 3});
  const InductionGrammar turns = parse(kTurns, kTtt), split = parse(kSplitTurns, kTtt);
  const Score st = scorer.score(turns), ss = scorer.score(split);
  REQUIRE(st.valid);
  REQUIRE(ss.valid);
  const double lt = st.log_posterior(PriorKind::GrammarPoisson);
  const double ls = ss.log_posterior(PriorKind::GrammarPoisson);
  // By hand (as closed_form_test derives Table 2's): the ML ρ are the counts, START 7/15 left
  // and 8/15 right, N1 4/7 far and 3/7 near, N2 5/8 and 3/8, so
  // ln p(D|G) = 7 ln 7/15 + 8 ln 8/15 + 4 ln 4/7 + 3 ln 3/7 + 5 ln 5/8 + 3 ln 3/8. Eq. 13-15:
  // START, N1 and N2 have two productions of length 2, γ = Pois(2;2) Pois(2;3) = 9e^-5; L and
  // R one of length 3, γ = Pois(1;2) Pois(3;3) = 9e^-5; ln p(G) = ln Pois(5;5)/5 · 45e^-5.
  const double ll_turns = 7 * std::log(7.0 / 15) + 8 * std::log(8.0 / 15) + 4 * std::log(4.0 / 7) +
                          3 * std::log(3.0 / 7) + 5 * std::log(5.0 / 8) + 3 * std::log(3.0 / 8);
  const double lp_turns = std::log(std::pow(5.0, 5) * std::exp(-5.0) / 120.0) - std::log(5.0) +
                          std::log(45.0 * std::exp(-5.0));
  CHECK(lt == Approx(ll_turns + lp_turns).epsilon(1e-9));
  CHECK(std::abs(lt - ls) < kTieTolerance * std::abs(lt));  // an exact tie
  const TieKey kt = tie_key(turns, st, p.relation, f, TieBreak::Structure);
  const TieKey ks = tie_key(split, ss, p.relation, f, TieBreak::Structure);
  CHECK(kt.frames == 2);
  CHECK(ks.frames == 0);
  CHECK(better(lt, kt, ls, ks, TieBreak::Structure));
  CHECK_FALSE(better(ls, ks, lt, kt, TieBreak::Structure));
  CHECK_FALSE(better(lt, kt, ls, ks, TieBreak::First));
  // A better posterior wins whatever the key.
  CHECK(better(ls + 0.01, ks, lt, kt, TieBreak::Structure));
}

TEST_CASE("polish walks the tie to whole turns, and leaves it with tie-break first", "[polish]") {
  const auto p = induce_test::problem(kTtt, kTttDemos);
  const Frames f = frequent_frames(p.corpus, kTtt.size());
  Scorer scorer(p, PriorParams{5, 2, 3});
  const CanonicalGrammar start = canonicalize(parse(kSplitTurns, kTtt));
  const double l0 = scorer.score(start.grammar).log_posterior(PriorKind::GeometricPoisson);
  const PolishResult r =
      polish(p, scorer, PriorKind::GeometricPoisson, start, TieBreak::Structure, f);
  REQUIRE(r.score.valid);
  INFO(show(r.grammar.grammar, kTtt));
  CHECK(r.steps >= 1);
  CHECK(r.score.log_posterior(PriorKind::GeometricPoisson) >= l0 - 1e-9);
  CHECK(whole_turns(r.grammar.grammar));
  const PolishResult first =
      polish(p, scorer, PriorKind::GeometricPoisson, start, TieBreak::First, f);
  CHECK(first.steps == 0);
  CHECK_FALSE(whole_turns(first.grammar.grammar));
}

TEST_CASE("polish from Table 3 climbs, generates every demonstration, and stops at its budget",
          "[polish]") {
  const auto p = induce_test::problem(kTtt, kTttDemos);
  const Frames f = frequent_frames(p.corpus, kTtt.size());
  Scorer scorer(p, PriorParams{5, 2, 3});
  const CanonicalGrammar start = canonicalize(initial_grammar(p.corpus));
  const double l0 = scorer.score(start.grammar).log_posterior(PriorKind::GeometricPoisson);
  const PolishResult r =
      polish(p, scorer, PriorKind::GeometricPoisson, start, TieBreak::Structure, f);
  REQUIRE(r.score.valid);
  CHECK(r.steps >= 3);
  CHECK(r.score.log_posterior(PriorKind::GeometricPoisson) > l0 + 0.5);
  CHECK(scorer.score(r.grammar.grammar).valid);
  CHECK_FALSE(r.budget_exhausted);
  REQUIRE(r.scored > 40);
  // 4 distinct demonstrations: a budget of 4 x 40 parses scores 40 neighbours, then stops, and
  // keeps what it reached.
  PolishOptions small;
  small.max_parses = std::size_t{4} * 40;
  const PolishResult cut =
      polish(p, scorer, PriorKind::GeometricPoisson, start, TieBreak::Structure, f, small);
  CHECK(cut.budget_exhausted);
  CHECK(cut.scored == 40);
  REQUIRE(cut.score.valid);
  CHECK(cut.steps < r.steps);
  CHECK(cut.score.log_posterior(PriorKind::GeometricPoisson) >= l0);
  CHECK(scorer.score(cut.grammar.grammar).valid);
}

TEST_CASE(
    "geometric-poisson induction finds whole turns on tic-tac-toe, no flags factors the choices, "
    "paper mode does not polish",
    "[polish]") {
  const auto p = induce_test::problem(kTtt, kTttDemos);
  InduceOptions o;  // the Sec. 9 setting: geometric-poisson at the paper's fixed η
  o.prior = PriorKind::GeometricPoisson;
  o.eta_R_grid.clear();
  o.eta = PriorParams{5, 2, 3};
  o.trace = false;
  o.seed = 1;
  const InduceResult r = induce::induce(p, o);
  INFO(show(r.best_dedup.grammar, kTtt));
  CHECK(whole_turns(r.best_dedup.grammar));
  InduceOptions none;  // no flag: the description prior (Eq. D1)
  none.trace = false;
  const InduceResult n = induce::induce(p, none);
  INFO(show(n.best_dedup.grammar, kTtt));
  // The two choices each in their own non-terminal, and the language their product: the four
  // demonstrated sequences (all four combinations were demonstrated).
  CHECK(has_nonterminal_for(n.best_dedup.grammar,
                            {words(kTtt, "pick_far"), words(kTtt, "pick_near")}));
  CHECK(has_nonterminal_for(n.best_dedup.grammar,
                            {words(kTtt, "place_left"), words(kTtt, "place_right")}));
  const auto languages = finite_languages(n.best_dedup.grammar);
  REQUIRE(languages[0]);
  std::set<Rhs> product;
  for (const char* pick : {"pick_far", "pick_near"})
    for (const char* place : {"place_left", "place_right"})
      product.insert(words(kTtt, std::string(pick) + " close " + place + " open home"));
  CHECK(*languages[0] == product);
  Scorer scorer(p, o.eta);
  CHECK(scorer.score(r.best_dedup.grammar).log_posterior(PriorKind::GrammarPoisson) >= -25.0711);
  InduceOptions paper = paper_options();
  paper.eta = o.eta;
  paper.trace = false;
  const InduceResult q = induce::induce(p, paper);
  for (const ChainResult& c : q.chains) CHECK(c.polish_steps == 0);
}

TEST_CASE("the tie key prefers units that begin and end as a demonstration does", "[polish]") {
  // (a b | c d) e twice, with e inside each unit or after the choice: the same language, the
  // same probabilities and the same description length (11 symbols, 2 non-terminals), so the
  // posterior ties exactly.
  const auto p = induce_test::problem(kAbcde, "a b e c d e x2 ; c d e a b e ; a b e a b e");
  const Frames f = frequent_frames(p.corpus, kAbcde.size());
  CHECK(f.episode_shaped(words(kAbcde, "a b e")));
  CHECK(f.episode_shaped(words(kAbcde, "c e")));
  CHECK_FALSE(f.episode_shaped(words(kAbcde, "a b")));
  CHECK_FALSE(f.episode_shaped(words(kAbcde, "b e")));
  Scorer scorer(p, PriorParams{});
  const InductionGrammar outside = parse("START -> U e U e ; U -> a b | c d", kAbcde);
  const InductionGrammar inside = parse("START -> T T ; T -> a b e | c d e", kAbcde);
  const Score so = scorer.score(outside), si = scorer.score(inside);
  REQUIRE(so.valid);
  REQUIRE(si.valid);
  const double lo = so.log_posterior(PriorKind::Description),
               li = si.log_posterior(PriorKind::Description);
  CHECK(std::abs(lo - li) < kTieTolerance * std::abs(lo));
  const TieKey ko = tie_key(outside, so, p.relation, f, TieBreak::Structure);
  const TieKey ki = tie_key(inside, si, p.relation, f, TieBreak::Structure);
  CHECK(ko.episodes == 0);
  CHECK(ki.episodes == 1);
  CHECK(better(li, ki, lo, ko, TieBreak::Structure));
  // The polish walks the tie with a boundary shift (extend right of U by e).
  const PolishResult r =
      polish(p, scorer, PriorKind::Description, canonicalize(outside), TieBreak::Structure, f);
  REQUIRE(r.score.valid);
  INFO(show(r.grammar.grammar, kAbcde));
  CHECK(has_nonterminal_for(r.grammar.grammar, {words(kAbcde, "a b e"), words(kAbcde, "c d e")}));
}

TEST_CASE("score_unambiguous is score on an unambiguous grammar and stops on an ambiguous one") {
  const auto problem = induce_test::problem(kAbcde, "a b c x3 ; a b d x2 ; a e");
  Scorer scorer(problem, PriorParams{});
  // One parse tree per demonstration: EM ends after its first E-step either way.
  const auto one = parse("START -> a N ; N -> b c | b d | e", kAbcde);
  const Score full = scorer.score(one), quick = scorer.score_unambiguous(one);
  REQUIRE(full.valid);
  CHECK_FALSE(full.ambiguous);
  CHECK(quick.valid);
  CHECK(quick.log_likelihood == full.log_likelihood);  // bit for bit
  CHECK(quick.log_priors == full.log_priors);
  CHECK(quick.log_probs == full.log_probs);
  CHECK(quick.usage == full.usage);
  // ln p(D|G) in closed form: ρ(N → b c) = 3/6, ρ(N → b d) = 2/6, ρ(N → e) = 1/6.
  CHECK(full.log_likelihood ==
        Approx(3 * std::log(3.0 / 6) + 2 * std::log(2.0 / 6) + std::log(1.0 / 6)));
  // `a b c` has two trees (N → b c, and M → b then c): the full score fits it, the quick one
  // only says it is ambiguous.
  const auto two = parse("START -> a N | a M c ; N -> b c | b d | e ; M -> b", kAbcde);
  const Score fitted = scorer.score(two), stopped = scorer.score_unambiguous(two);
  CHECK(fitted.valid);
  CHECK(fitted.ambiguous);
  CHECK_FALSE(stopped.valid);
  CHECK(stopped.ambiguous);
}
