// SPDX-License-Identifier: Apache-2.0
// Unit tests of the grammar priors (grammar/prior.hpp) against hand-computed values of Eq. 13-15
// and the baselines, and of the scorer on the paper's grammars (Table 2).
#include <catch2/catch.hpp>
#include <cmath>

#include "grammar/induce/operators.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;
using induce_test::parse;

namespace {

double pois(int k, double l) {
  return std::pow(l, k) * std::exp(-l) / std::tgamma(k + 1.0);
}

}  // namespace

TEST_CASE("Grammar Poisson prior: Eq. 13-15 by hand", "[prior]") {
  const auto g = parse("START -> A | B ; A -> a b ; B -> c", {"a", "b", "c"});
  const std::vector<double> lp = {std::log(0.25), std::log(0.75), 0.0, 0.0};
  const PriorParams eta{5.0, 2.0, 3.0};
  const double g_start = pois(2, 2.0) * (0.25 * pois(1, 3.0) + 0.75 * pois(1, 3.0));
  const double g_a = pois(1, 2.0) * pois(2, 3.0);
  const double g_b = pois(1, 2.0) * pois(1, 3.0);
  const double expected = pois(3, 5.0) / 3.0 * (g_start + g_a + g_b);
  CHECK(log_prior(PriorKind::GrammarPoisson, g, lp, 3, eta) == Approx(std::log(expected)));
  const double geo =
      std::log(pois(3, 5.0)) + (std::log(g_start) + std::log(g_a) + std::log(g_b)) / 3;
  CHECK(log_prior(PriorKind::GeometricPoisson, g, lp, 3, eta) == Approx(geo));
  // Baselines: Dirichlet(1) density ln (|R_A| − 1)! and MDL(r) = (1 + |r|) log2(|A| + |V|).
  const double bits = std::log2(6.0);
  const double mdl = (2 + 2 + 3 + 2) * bits;
  CHECK(log_prior(PriorKind::Mdl, g, lp, 3, eta) == Approx(std::log(1.0) - mdl));
  const double pm = std::log(pois(1, 3) * pois(1, 3) * pois(2, 3) * pois(1, 3)) - mdl;
  CHECK(log_prior(PriorKind::PoissonMdl, g, lp, 3, eta) == Approx(pm));
  const double mean = 5.0 / 4.0;
  const double avg = mean * std::log(3.0) - 3.0 - std::lgamma(mean + 1.0);
  CHECK(log_prior(PriorKind::AvgPoisson, g, lp, 3, eta) == Approx(avg));
}

TEST_CASE("description prior: Eq. D1 by hand, a name used once coded inline", "[prior]") {
  const std::vector<std::string> abc = {"a", "b", "c"};
  const PriorParams eta{};
  // Single-production rules have no Occam factor (ln Γ(1 + c) − ln Γ(1) + ln Γ(1) − ln Γ(1 + c)).
  // START -> A c ; A -> a b: A is a name (one production, one use), coded as START -> a b c:
  // 1 + 3 symbols over |A| + |V| = 3 + 1.
  const auto named = parse("START -> A c ; A -> a b", abc);
  CHECK(log_prior(PriorKind::Description, named, std::vector<double>{0, 0}, 3, eta,
                  std::vector<double>{5, 5}) == Approx(-4 * std::log(4.0)));
  // START -> A A ; A -> a b: two uses, not a name: (1 + 2) + (1 + 2) symbols over 3 + 2.
  const auto twice = parse("START -> A A ; A -> a b", abc);
  CHECK(log_prior(PriorKind::Description, twice, std::vector<double>{0, 0}, 3, eta,
                  std::vector<double>{5, 10}) == Approx(-6 * std::log(5.0)));
  // START -> A | B ; A -> a b ; B -> c: two names, coded as START -> a b | c (5 symbols over
  // 3 + 1), and START's Occam factor with counts 3 and 2 at rho = 0.6, 0.4 (Eq. M2).
  const auto choice = parse("START -> A | B ; A -> a b ; B -> c", abc);
  const std::vector<double> lp = {std::log(0.6), std::log(0.4), 0, 0};
  const double occam = std::lgamma(4.0) + std::lgamma(3.0) + std::lgamma(2.0) - std::lgamma(7.0) -
                       3 * std::log(0.6) - 2 * std::log(0.4);
  CHECK(log_prior(PriorKind::Description, choice, lp, 3, eta, std::vector<double>{3, 2, 3, 2}) ==
        Approx(occam - 5 * std::log(4.0)));
  // The inlined form (operators.hpp) scores the same: the name costs nothing.
  CHECK(log_prior(PriorKind::Description, inline_names(named), std::vector<double>{0}, 3, eta,
                  std::vector<double>{5}) == Approx(-4 * std::log(4.0)));
  CHECK(inline_names(twice).rules.size() == 2);
  // A chain of names, START -> A ; A -> B c ; B -> a b: both inlined, START -> a b c.
  const auto chain = parse("START -> A ; A -> B c ; B -> a b", abc);
  CHECK(inline_names(chain).rules.size() == 1);
  CHECK(log_prior(PriorKind::Description, chain, std::vector<double>{0, 0, 0}, 3, eta,
                  std::vector<double>{5, 5, 5}) == Approx(-4 * std::log(4.0)));
  // A rule of two productions is never a name: START -> A c ; A -> a | b over 3 + 2.
  const auto two = parse("START -> A c ; A -> a | b", abc);
  const std::vector<double> half = {0, std::log(0.5), std::log(0.5)};
  const double occam_a =
      2 * std::lgamma(3.0) + std::lgamma(2.0) - std::lgamma(6.0) + 4 * std::log(2.0);
  CHECK(log_prior(PriorKind::Description, two, half, 3, eta, std::vector<double>{4, 2, 2}) ==
        Approx(occam_a - 7 * std::log(5.0)));
}

TEST_CASE("a prior is a probability: Grammar Poisson never exceeds 0", "[prior]") {
  const auto g = parse("START -> A | B | a ; A -> a b | b ; B -> c a b c", {"a", "b", "c"});
  const std::vector<double> lp(6, std::log(0.5));
  CHECK(log_prior(PriorKind::GrammarPoisson, g, lp, 3, PriorParams{}) < 0.0);
  CHECK(log_prior(PriorKind::GeometricPoisson, g, lp, 3, PriorParams{}) < 0.0);
}

TEST_CASE("scorer: the likelihood of Table 3 and Table 2 under EM", "[score]") {
  const std::vector<std::string> ab = {"pick_far",   "pick_near", "close", "place_right",
                                       "place_left", "open",      "home"};
  const auto problem = induce_test::tictactoe_problem();
  Scorer scorer(problem, PriorParams{5, 2, 3});
  const Score s0 = scorer.score(initial_grammar(problem.corpus));
  REQUIRE(s0.valid);
  const double ll0 = 5 * std::log(5.0 / 15) + 6 * std::log(3.0 / 15) + 4 * std::log(4.0 / 15);
  CHECK(s0.log_likelihood == Approx(ll0));
  const auto t2 = parse(
      "START -> MOVE ; MOVE -> pick_near TO | pick_far TO ; TO -> LEFT home | RIGHT home ;"
      "LEFT -> close place_left open ; RIGHT -> close place_right open",
      ab);
  const Score s2 = scorer.score(t2);
  REQUIRE(s2.valid);
  const double ll2 =
      6 * std::log(0.4) + 9 * std::log(0.6) + 7 * std::log(7.0 / 15) + 8 * std::log(8.0 / 15);
  CHECK(s2.log_likelihood == Approx(ll2).epsilon(1e-6));
  // A grammar that misses a demonstration is invalid.
  const auto bad = parse("START -> pick_far close place_right open home", ab);
  CHECK_FALSE(scorer.score(bad).valid);
  WARN("Table 2 log posterior (grammar-poisson) = " << s2.log_posterior(PriorKind::GrammarPoisson)
                                                    << ", initial = "
                                                    << s0.log_posterior(PriorKind::GrammarPoisson));
}
