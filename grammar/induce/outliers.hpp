// SPDX-License-Identifier: Apache-2.0
// Outlying demonstrations by leave-one-out (docs/induction.md, "Outliers"): a demonstration
// that the grammar learnt from the other demonstrations explains worse than chance.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "grammar/induce/induce.hpp"

namespace mpg::induce {

/// One outlying distinct demonstration of the corpus.
struct Outlier {
  std::size_t sequence = 0;  ///< index into InductionProblem::corpus.sequences
  double log_p = 0.0;        ///< ln p(d|G) under the induced grammar (nats)
  /// ln p(d|G_{-d}) under the grammar without d (nats); −∞ when G_{-d} cannot derive d.
  double log_p_without = 0.0;
  /// ln q(d) = −(|d| + 1) ln(|A| + 1): d under chance, a uniform draw of each primitive and of
  /// the end (nats).
  double log_chance = 0.0;
  /// ln p(d|G) − max(ln p(d|G_{-d}), ln q(d)): how much worse d is explained without it (nats).
  double nats = 0.0;
};

/// The outliers of `problem.corpus` under `grammar` (deduplicated, ρ = `log_probs`, rule-major),
/// in corpus order. G_{-d} is `grammar` without the productions that no other demonstration uses
/// (in their Viterbi trees), ρ re-estimated on the others; d is an outlier when
/// ln p(d|G_{-d}) < ln q(d). A demonstration given more than once never is (its other copies
/// stay), and neither is one whose removal leaves a grammar that loses another demonstration.
std::vector<Outlier> leave_one_out(const InductionProblem& problem, const InductionGrammar& grammar,
                                   std::span<const double> log_probs);

/// `problem` without the distinct demonstrations `drop` (indices into corpus.sequences).
InductionProblem without_sequences(const InductionProblem& problem,
                                   std::span<const std::size_t> drop);

/// The search again on `problem` without the `outliers` (`--drop-outliers`); with `from` (the
/// grammar of `--from`), the start grammar is extended again to the demonstrations that remain.
InduceResult induce_without(const InductionProblem& problem, std::span<const Outlier> outliers,
                            const InduceOptions& options, const InductionGrammar* from = nullptr);

/// For each distinct demonstration (Corpus::from's order of first appearance), the index in
/// `demonstrations` of its first copy: what a caller needs to name its line.
std::vector<std::size_t> first_copies(std::span<const grammar::Sequence> demonstrations);

}  // namespace mpg::induce
