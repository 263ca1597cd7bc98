// SPDX-License-Identifier: Apache-2.0
// Key values of the inducer derived in closed form (tests/unit/induce/): Table 2's posterior
// under the paper's prior with η = 5, 2, 3 (Eq. 9-15, ρ = relative frequencies since the grammar
// is unambiguous), and the prior of productions long enough that a linear sum of γ underflows.
#include <catch2/catch.hpp>
#include <cmath>

#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;
using induce_test::parse;

namespace {

/// ln Pois(k; λ) written out: k ln λ − λ − ln k!, with k! as a product.
double closed_log_pois(int k, double lambda) {
  double log_fact = 0.0;
  for (int i = 2; i <= k; ++i) log_fact += std::log(static_cast<double>(i));
  return k * std::log(lambda) - lambda - log_fact;
}

}  // namespace

TEST_CASE("Table 2's posterior under the paper's prior, eta = 5, 2, 3, in closed form",
          "[prior][closed-form]") {
  const std::vector<std::string> ab = {"pick_far",   "pick_near", "close", "place_right",
                                       "place_left", "open",      "home"};
  const auto problem = induce_test::tictactoe_problem();
  const auto t2 = parse(
      "START -> MOVE ; MOVE -> pick_near TO | pick_far TO ; TO -> LEFT home | RIGHT home ;"
      "LEFT -> close place_left open ; RIGHT -> close place_right open",
      ab);
  Scorer scorer(problem, PriorParams{5, 2, 3});
  const Score s = scorer.score(t2);
  REQUIRE(s.valid);
  // Eq. 10 with the maximum-likelihood ρ: MOVE picks near 6/15, far 9/15; TO left 7/15, right 8/15.
  const double ll = 6 * std::log(6.0 / 15) + 9 * std::log(9.0 / 15) + 7 * std::log(7.0 / 15) +
                    8 * std::log(8.0 / 15);
  // Eq. 14-15: γ(START) = Pois(1;2) Pois(1;3); MOVE and TO have two productions of length 2
  // (Σρ = 1): Pois(2;2) Pois(2;3); LEFT and RIGHT one of length 3: Pois(1;2) Pois(3;3).
  // Pois(1;2) = 2e^-2, Pois(2;2) = 2e^-2, Pois(1;3) = 3e^-3, Pois(2;3) = 4.5e^-3,
  // Pois(3;3) = 4.5e^-3, so Σγ = 2e^-5 (3 + 2·4.5 + 2·4.5) = 42 e^-5.
  const double sum_gamma = 42.0 * std::exp(-5.0);
  // Eq. 13: Pois(5;5) / 5 · Σγ, Pois(5;5) = 5^5 e^-5 / 120.
  const double lp =
      std::log(std::pow(5.0, 5) * std::exp(-5.0) / 120.0) - std::log(5.0) + std::log(sum_gamma);
  CHECK(s.log_likelihood == Approx(ll).epsilon(1e-12));
  // One parse tree per demonstration: the usage is the counts by hand, exactly.
  CHECK(s.usage == std::vector<double>{15, 6, 9, 7, 8, 7, 8});
  CHECK(s.log_priors[static_cast<std::size_t>(PriorKind::GrammarPoisson)] ==
        Approx(lp).epsilon(1e-9));
  CHECK(s.log_posterior(PriorKind::GrammarPoisson) == Approx(ll + lp).epsilon(1e-7));
  // The figure quoted in docs/induction.md, to four decimals.
  CHECK(s.log_posterior(PriorKind::GrammarPoisson) == Approx(-25.0711).margin(5e-5));
}

TEST_CASE("the scorer's fitted likelihood equals a parse at the fitted probabilities", "[prior]") {
  const std::vector<std::string> ab = {"pick_far",   "pick_near", "close", "place_right",
                                       "place_left", "open",      "home"};
  const auto problem = induce_test::tictactoe_problem();
  Scorer scorer(problem, PriorParams{5, 2, 3});
  // Unambiguous (the counts are exact after one E-step), then ambiguous: PLACE derives each
  // placement twice, directly and through SIDE, so EM iterates.
  for (const char* text :
       {"START -> pick_near TO | pick_far TO ; TO -> close place_left open home | close "
        "place_right open home",
        "START -> PICK close PLACE open home ; PICK -> pick_near | pick_far ;"
        "PLACE -> place_left | place_right | SIDE ; SIDE -> place_left | place_right"}) {
    const InductionGrammar g = parse(text, ab);
    const Score fitted = scorer.score(g);
    REQUIRE(fitted.valid);
    const Score parsed = scorer.score(g, false, fitted.log_probs);
    REQUIRE(parsed.valid);
    CHECK(fitted.log_likelihood == Approx(parsed.log_likelihood).epsilon(1e-12));
    REQUIRE(fitted.usage.size() == parsed.usage.size());
    for (std::size_t i = 0; i < fitted.usage.size(); ++i)
      CHECK(fitted.usage[i] == Approx(parsed.usage[i]).epsilon(1e-9));
  }
}

TEST_CASE("γ(A) in log space: productions of 220 and more symbols keep a finite prior",
          "[prior][closed-form]") {
  const std::vector<std::string> ab = {"a", "b"};
  const PriorParams eta{5.0, 2.0, 3.0};
  for (int n : {220, 300, 1000}) {
    std::string one = "START -> ", two = "START -> ";
    for (int i = 0; i < n; ++i) {
      one += "a ";
      two += "a ";
    }
    two += "| ";
    for (int i = 0; i < n; ++i) two += "b ";
    // One production of n symbols: ln p = ln Pois(1;5) − ln 1 + ln Pois(1;2) + ln Pois(n;3).
    const auto g1 = parse(one, ab);
    const std::vector<double> lp1 = {0.0};
    const double e1 = closed_log_pois(1, 5) + closed_log_pois(1, 2) + closed_log_pois(n, 3);
    INFO("n = " << n);
    CHECK(std::isfinite(e1));
    CHECK(log_prior(PriorKind::GrammarPoisson, g1, lp1, 2, eta) == Approx(e1).epsilon(1e-12));
    CHECK(log_prior(PriorKind::GeometricPoisson, g1, lp1, 2, eta) == Approx(e1).epsilon(1e-12));
    // Two of n symbols, ρ = 0.3 and 0.7: Σ_r ρ_r Pois(n;3) = Pois(n;3).
    const auto g2 = parse(two, ab);
    const std::vector<double> lp2 = {std::log(0.3), std::log(0.7)};
    const double e2 = closed_log_pois(1, 5) + closed_log_pois(2, 2) + closed_log_pois(n, 3);
    CHECK(log_prior(PriorKind::GrammarPoisson, g2, lp2, 2, eta) == Approx(e2).epsilon(1e-12));
  }
}

TEST_CASE("log_add: ln(e^a + e^b) over the whole range", "[prior]") {
  CHECK(log_add(std::log(0.25), std::log(0.5)) == Approx(std::log(0.75)));
  CHECK(log_add(-INFINITY, -3.0) == -3.0);
  CHECK(log_add(-3.0, -INFINITY) == -3.0);
  CHECK(log_add(-INFINITY, -INFINITY) == -INFINITY);
  // Two equal terms of e^-1000 (each 0 as a double): ln 2 − 1000.
  CHECK(log_add(-1000.0, -1000.0) == Approx(std::log(2.0) - 1000.0).epsilon(1e-14));
}
