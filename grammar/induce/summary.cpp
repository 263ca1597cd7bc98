// SPDX-License-Identifier: Apache-2.0
// Score and induction summaries (grammar/induce/summary.hpp).
#include "grammar/induce/summary.hpp"

#include <cmath>
#include <string>

namespace mpg::induce {
namespace {

/// log_likelihood, log_prior, log_posterior and log_priors of `s` under `prior`.
nlohmann::json scores(const Score& s, PriorKind prior) {
  nlohmann::json priors = nlohmann::json::object();
  for (std::size_t i = 0; i < kPriorCount; ++i)
    priors[std::string(prior_name(static_cast<PriorKind>(i)))] =
        s.valid ? s.log_priors[i] : -INFINITY;
  const auto pi = static_cast<std::size_t>(prior);
  return {{"prior", prior_name(prior)},
          {"log_likelihood", s.log_likelihood},
          {"log_prior", s.valid ? s.log_priors[pi] : -INFINITY},
          {"log_posterior", s.valid ? s.log_posterior(prior) : -INFINITY},
          {"log_priors", priors}};
}

}  // namespace

nlohmann::json score_summary(const Score& score, PriorKind prior, bool fit) {
  nlohmann::json j = scores(score, prior);
  j["fit"] = fit;
  j["generates_all"] = score.valid;
  return j;
}

nlohmann::json induce_summary(const InduceResult& result, const InduceOptions& options) {
  nlohmann::json j = scores(result.best_score, options.prior);
  const ChainResult& best = result.chains[static_cast<std::size_t>(result.best_chain)];
  j["iterations"] = options.iterations;
  j["proposals"] = result.iterations;
  j["accepted"] = result.accepted;
  j["chains"] = options.chains;
  j["best_chain"] = result.best_chain;
  j["best_iteration"] = result.best_iteration;
  j["polish_steps"] = best.polish_steps;
  j["polish_budget_exhausted"] = best.polish_budget_exhausted;
  j["rules"] = result.best_dedup.grammar.rules.size();
  j["productions"] = result.best_dedup.grammar.production_count();
  if (options.prior != PriorKind::Description) j["eta_rules"] = result.eta_R;
  return j;
}

}  // namespace mpg::induce
