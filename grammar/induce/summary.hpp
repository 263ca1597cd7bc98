// SPDX-License-Identifier: Apache-2.0
// The summaries of a scored and of an induced grammar, built once for `mpgc score --json`,
// `mpgc induce --json` and Python's Program.score and mpg.induce, so the two front ends report
// the same keys and the same numbers (docs/induction.md).
#pragma once

#include <nlohmann/json.hpp>

#include "grammar/induce/induce.hpp"

namespace mpg::induce {

/// prior, fit, generates_all, log_likelihood, log_prior, log_posterior and log_priors (by
/// prior name), in nats under `prior`. A grammar that does not generate every demonstration has
/// −∞ scores, kept as doubles: nlohmann::json dumps them as null, Python keeps −inf.
nlohmann::json score_summary(const Score& score, PriorKind prior, bool fit);

/// The best grammar's scores (as score_summary, without fit and generates_all) and the search:
/// iterations (per chain, as asked), proposals (over all chains), accepted, chains,
/// best_chain, best_iteration, polish_steps, polish_budget_exhausted, rules, productions and,
/// under a prior with a rule-count term, eta_rules.
nlohmann::json induce_summary(const InduceResult& result, const InduceOptions& options);

}  // namespace mpg::induce
