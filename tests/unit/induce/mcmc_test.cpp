// SPDX-License-Identifier: Apache-2.0
// Unit tests of the Metropolis-Hastings search (grammar/induce.hpp): stationary distribution at
// T = 1 in the exact mode (chi-square, fixed seed), determinism across thread counts, and the
// validity of what the search returns.
#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;

namespace {

// Every grammar that generates the corpus and is reachable from Table 3 through such grammars,
// with its log posterior.
std::map<std::uint64_t, double> reachable(const InductionProblem& problem, const InduceOptions& o,
                                          std::size_t cap) {
  Scorer scorer(problem, o.eta);
  std::map<std::uint64_t, double> lp;
  std::vector<CanonicalGrammar> todo{canonicalize(initial_grammar(problem.corpus))};
  lp[todo[0].hash] = scorer.score(todo[0].grammar).log_posterior(o.prior);
  for (std::size_t s = 0; s < todo.size() && todo.size() < cap; ++s) {
    const CanonicalGrammar cur = todo[s];
    const Score sc = scorer.score(cur.grammar);
    const Domains d = compute_domains(cur.grammar, problem.relation, o.proposal, sc.usage);
    std::vector<InductionGrammar> next;
    const OpWeights& w = o.proposal.weights;
    if (w[Op::Merge] > 0)
      for (const auto& [j, k] : d.merge) next.push_back(apply_merge(cur.grammar, j, k));
    if (w[Op::Insert] > 0)
      for (std::uint32_t a : d.insert) next.push_back(apply_insert(cur.grammar, a));
    if (w[Op::Chunk] > 0)
      for (std::size_t i = 0; i < d.chunk.size(); ++i)
        next.push_back(apply_chunk(cur.grammar, d.chunk[i]));
    if (w[Op::Split] > 0)
      for (std::uint32_t a : d.split) {
        const std::size_t r = cur.grammar.rules[a].size(), n = occurrences(cur.grammar, a);
        for (std::uint64_t pm = 1; pm + 1 < (1ull << r); ++pm)
          for (std::uint64_t om = 1; om + 1 < (1ull << n); ++om) {
            std::vector<char> ps(r), os(n);
            for (std::size_t i = 0; i < r; ++i) ps[i] = static_cast<char>((pm >> i) & 1);
            for (std::size_t i = 0; i < n; ++i) os[i] = static_cast<char>((om >> i) & 1);
            next.push_back(apply_split(cur.grammar, a, ps, os));
          }
      }
    for (const InductionGrammar& g : next) {
      if (!is_valid(g, problem.alphabet.size())) continue;
      CanonicalGrammar c = canonicalize(g);
      if (lp.count(c.hash)) continue;
      const Score s2 = scorer.score(c.grammar);
      if (!s2.valid) continue;
      lp[c.hash] = s2.log_posterior(o.prior);
      todo.push_back(std::move(c));
    }
  }
  return lp;
}

struct ChiSquare {
  std::size_t states = 0;
  int cells = 0;
  double chi2 = 0.0;
  double quantile = 0.0;  ///< 0.999 quantile of χ²(cells − 1)
};

// Runs one exact-mode chain at T = 1 and compares its thinned visit counts with the posterior
// over the (finite) reachable space.
ChiSquare chi_square(const std::string& demos, const OpWeights& weights, bool hastings) {
  const auto problem = induce_test::problem({"a", "b", "c"}, demos);
  InduceOptions o;
  o.prior = PriorKind::GrammarPoisson;
  o.eta = PriorParams{3.0, 2.0, 2.0};
  o.proposal = ProposalOptions{weights, ChunkProposal::Uniform, 0.1};
  o.mode = ProposalMode::Exact;
  o.hastings = hastings;
  o.schedule = Schedule{Schedule::Kind::Constant, 1.0, 1.0};
  o.iterations = 150000;
  o.seed = 12345;
  o.chains = 1;
  const auto space = reachable(problem, o, 3000);
  ChiSquare out;
  out.states = space.size();
  if (space.size() >= 3000) return out;
  const ChainResult r = run_chain(problem, o, 0);
  const int thin = 29;  // so that the samples are close to independent
  std::map<std::uint64_t, double> counts;
  double n = 0;
  for (std::size_t i = 0; i < r.trace.size(); i += thin) {
    if (!space.count(r.trace[i].current_hash)) return out;
    counts[r.trace[i].current_hash] += 1;
    n += 1;
  }
  double top = -INFINITY, z = 0.0;
  for (const auto& [h, lp] : space) top = std::max(top, lp);
  for (const auto& [h, lp] : space) z += std::exp(lp - top);
  double rest_o = 0, rest_e = 0;
  for (const auto& [h, lp] : space) {
    const double e = n * std::exp(lp - top) / z;
    const double obs = counts.count(h) ? counts[h] : 0.0;
    if (e < 5) {  // pool the rare states into one cell
      rest_o += obs;
      rest_e += e;
      continue;
    }
    out.chi2 += (obs - e) * (obs - e) / e;
    ++out.cells;
  }
  if (rest_e > 0) {
    out.chi2 += (rest_o - rest_e) * (rest_o - rest_e) / rest_e;
    ++out.cells;
  }
  // Wilson-Hilferty approximation of the 0.999 quantile.
  const double df = std::max(1, out.cells - 1);
  out.quantile = df * std::pow(1 - 2 / (9 * df) + 3.090 * std::sqrt(2 / (9 * df)), 3);
  return out;
}

}  // namespace

// With all four operators the space is infinite (merges nest unit wrappers without bound), so
// each complementary pair is tested on a finite space of its own (two test cases, so that ctest
// runs them side by side).
namespace {
void check_stationary(const std::string& demos, const OpWeights& w) {
  const ChiSquare c = chi_square(demos, w, true);
  INFO(demos << ": states " << c.states << ", cells " << c.cells << ", chi2 " << c.chi2);
  REQUIRE(c.states >= 3);
  REQUIRE(c.states < 3000);
  CHECK(c.cells >= 3);
  CHECK(c.chi2 < c.quantile);
  WARN(demos << ": chi2 " << c.chi2 << " < " << c.quantile);
}
}  // namespace

TEST_CASE("exact mode at T = 1 samples the posterior: merge and split (chi-square, fixed seed)",
          "[mcmc][quality]") {
  check_stationary("a b x3 ; c b ; a c", OpWeights{{1, 1, 0, 0}});
}

TEST_CASE("exact mode at T = 1 samples the posterior: chunk and insert (chi-square, fixed seed)",
          "[mcmc][quality]") {
  check_stationary("a b c x2 ; c b c ; a b", OpWeights{{0, 0, 1, 1}});
}

TEST_CASE("the chi-square test detects a chain without the Hastings term", "[mcmc][quality]") {
  // Dropping q(G|G')/q(G'|G) targets another distribution: the test above must be able to fail.
  const ChiSquare c = chi_square("a b c x2 ; c b c ; a b", OpWeights{{0, 0, 1, 1}}, false);
  REQUIRE(c.cells >= 3);
  CHECK(c.chi2 > 3 * c.quantile);
}

TEST_CASE("the result depends only on the seed and the chain count", "[mcmc]") {
  const auto problem = induce_test::problem(
      {"pick_far", "pick_near", "close", "place_right", "place_left", "open", "home"},
      "pick_far close place_right open home x5 ; pick_near close place_right open home x3 ;"
      "pick_far close place_left open home x4 ; pick_near close place_left open home x3");
  InduceOptions o;
  o.iterations = 150;
  o.chains = 3;
  o.seed = 9;
  InduceResult a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = induce::induce(problem, o);
  }
  {
    tbb::global_control four(tbb::global_control::max_allowed_parallelism, 4);
    b = induce::induce(problem, o);
  }
  CHECK(a.best.hash == b.best.hash);
  CHECK(a.best_chain == b.best_chain);
  CHECK(a.accepted == b.accepted);
  REQUIRE(a.chains.size() == b.chains.size());
  for (std::size_t c = 0; c < a.chains.size(); ++c) {
    REQUIRE(a.chains[c].trace.size() == b.chains[c].trace.size());
    for (std::size_t i = 0; i < a.chains[c].trace.size(); ++i)
      CHECK(a.chains[c].trace[i].current_hash == b.chains[c].trace[i].current_hash);
  }
  o.seed = 10;
  const InduceResult c = induce::induce(problem, o);
  CHECK(c.chains[0].trace.size() == a.chains[0].trace.size());
  bool differs = false;
  for (std::size_t i = 0; i < c.chains[0].trace.size(); ++i)
    differs |= c.chains[0].trace[i].current_hash != a.chains[0].trace[i].current_hash;
  CHECK(differs);
}

TEST_CASE("the best grammar generates every demonstration and beats Table 3", "[mcmc]") {
  const auto problem = induce_test::problem(
      {"pick_far", "pick_near", "close", "place_right", "place_left", "open", "home"},
      "pick_far close place_right open home x5 ; pick_near close place_right open home x3 ;"
      "pick_far close place_left open home x4 ; pick_near close place_left open home x3");
  InduceOptions o;
  o.seed = 1;
  const InduceResult r = induce::induce(problem, o);
  REQUIRE(r.best_score.valid);
  Scorer scorer(problem, o.eta);
  const Score s0 = scorer.score(initial_grammar(problem.corpus));
  CHECK(r.best_score.log_posterior(o.prior) > s0.log_posterior(o.prior));
  CHECK(scorer.score(r.best_dedup.grammar).valid);
}
