// SPDX-License-Identifier: Apache-2.0
// A fit's probabilities rounded for people to read and edit, as `mpgc fit` and Program.fit
// write them (the rounding itself: ir::round_probabilities).
#pragma once

#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "ir/program.hpp"

namespace mpg::grammar {

/// Significant digits of the probabilities `mpgc induce` and `mpgc fit` write without `--digits`.
constexpr int kDefaultDigits = 4;

/// A fit as written: the rounded ln ρ (flat order of the compiled grammar) and ln p(D|G) under
/// them, nats.
struct RoundedFit {
  std::vector<double> log_probs;
  double log_likelihood = 0.0;
};

/// Rounds the probabilities of `program` (an EM fit applied to it; `compiled` was compiled from
/// it) to `digits` (1..15) with ir::round_probabilities, sets them on `compiled` and scores
/// `corpus` under them.
Expected<RoundedFit> round_fit(CompiledGrammar& compiled, const Corpus& corpus,
                               ir::Program& program, int digits);

}  // namespace mpg::grammar
