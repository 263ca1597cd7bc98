// SPDX-License-Identifier: Apache-2.0
// Inside–outside re-estimation (Baker 1979) of production probabilities on the Earley chart
// (grammar/): expected production counts per sequence, and EM over a corpus until the
// log-likelihood ln p(D|G) (Eq. 10) stops improving. Runs inside every MCMC step of the inducer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "grammar/earley.hpp"
#include "grammar/expected.hpp"

namespace mpg::grammar {

/// Parses `sequence` and adds weight · E[c(p) | d, G] to counts[p] for every production p (flat
/// order, counts.size() == production_count()), the expected number of uses of p in a parse of
/// d. Returns the parse result (no tree); counts are untouched on failure.
ParseResult expected_counts(const CompiledGrammar& grammar, std::span<const ir::SymbolId> sequence,
                            ParseWorkspace& workspace, double weight, std::span<double> counts);

namespace detail {
struct Forest;
}

/// The parse forest of one sequence under one grammar: the Earley chart's hypergraph (its items,
/// completions and Leo links), which depends on the sequence and on which productions have ρ > 0,
/// not on ρ. Built once by a parse, it gives the expected counts under any later ρ of the same
/// support without parsing again: bit-identical to expected_counts() on the same grammar, since
/// the inner probabilities are recomputed with the parser's arithmetic in the parser's order.
class ParseForest {
 public:
  ParseForest();
  ~ParseForest();
  ParseForest(ParseForest&&) noexcept;
  ParseForest& operator=(ParseForest&&) noexcept;
  ParseForest(const ParseForest&) = delete;
  ParseForest& operator=(const ParseForest&) = delete;

  /// expected_counts(), keeping the forest when the parse succeeds (empty() otherwise).
  ParseResult build(const CompiledGrammar& grammar, std::span<const ir::SymbolId> sequence,
                    ParseWorkspace& workspace, double weight, std::span<double> counts);
  /// expected_counts() of the kept sequence under `grammar`'s current ρ, which must have the
  /// support the forest was built with (the same compiled grammar after set_log_probs, say).
  /// The result's viterbi_log_prob is NaN: the Viterbi scores are not recomputed. A chart that
  /// goes over the memory budget empties the forest.
  ParseResult recount(const CompiledGrammar& grammar, ParseWorkspace& workspace, double weight,
                      std::span<double> counts);
  [[nodiscard]] bool empty() const;
  void clear();
  /// Bytes the forest holds.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  std::unique_ptr<detail::Forest> forest_;
};

struct EmOptions {
  /// Stop when ln p(D|G) improves by less than this between two E-steps (nats).
  double tolerance = 1e-9;
  /// Stop after this many E-steps at most.
  int max_iterations = 200;
  /// Zero-count policy. A production whose re-estimated probability c_p / c_A is below `floor`
  /// gets probability `floor` and its rule is renormalized, so no production disappears: the
  /// structure (and every flat index the inducer holds) stays valid, log_prob stays finite and
  /// the grammar still parses every sequence it parsed before. Deleting productions is left to
  /// the inducer's structural operators. With floor = 0 the result is the exact maximum-
  /// likelihood estimate and unused productions get ρ = 0 (log_prob = −∞). A rule whose
  /// left-hand side is never used by the corpus (c_A = 0) keeps its probabilities.
  double floor = 1e-6;
  bool parallel = true;  ///< E-step on all TBB worker threads (bit-identical to serial)
  /// Stop at the first sequence (in corpus order) with more than one parse tree, before any
  /// M-step: the result then has `unambiguous` false, one iteration, no counts, and `grammar`
  /// keeps its probabilities. For a caller with no use for an ambiguous grammar (the inducer's
  /// polish under the one-parse rule).
  bool stop_if_ambiguous = false;
  /// Bytes of parse forests (ParseForest) one EM run may keep: from the second E-step on, each
  /// distinct sequence's forest is kept while they fit, and the later E-steps recount on it
  /// instead of parsing again (bit-identical results); a sequence that does not fit is parsed
  /// every time. A change of support (a ρ becoming 0) drops them. 0: none.
  std::size_t forest_bytes = std::size_t{256} << 20;
};

struct EmResult {
  std::vector<double> log_probs;        ///< re-estimated ln ρ per production, flat order (nats)
  double initial_log_likelihood = 0.0;  ///< ln p(D|G) with the probabilities given (nats)
  /// ln p(D|G) at the last E-step (nats). The returned log_probs are that E-step's M-step, one
  /// EM step further, so their likelihood is at least this (EM never decreases it). When
  /// `unambiguous`, it is the likelihood at the returned log_probs, Σ_p c_p ln ρ_p, exactly.
  double log_likelihood = 0.0;
  int iterations = 0;      ///< E-steps run
  bool converged = false;  ///< stopped by the tolerance rather than max_iterations
  /// Every sequence had exactly one parse tree. Then the counts c_p do not depend on ρ, the
  /// first M-step is the maximum-likelihood estimate (a fixed point of EM) and EM stops after
  /// one E-step, with `counts` the exact production counts (flat order, weighted by the
  /// sequences' multiplicities; integers).
  bool unambiguous = false;
  /// When EM stopped at a fixed point (an M-step that gave back its E-step's ln ρ to 1e-12
  /// nats, or `unambiguous`): the expected counts at the returned log_probs, whose likelihood
  /// `log_likelihood` then is. Empty otherwise.
  std::vector<double> counts;
};

/// Runs EM from `grammar`'s current probabilities and leaves `grammar` set to the result.
/// Fails when a corpus sequence is not in the language (naming it and the failing position) or
/// when an M-step gives an inconsistent grammar.
Expected<EmResult> reestimate(CompiledGrammar& grammar, const Corpus& corpus,
                              const EmOptions& options = {});

/// The M-step alone: new ln ρ from expected counts (flat order) under `options.floor`;
/// `previous` supplies the probabilities of rules with no counts.
std::vector<double> maximize(const CompiledGrammar& grammar, std::span<const double> counts,
                             std::span<const double> previous, const EmOptions& options = {});

}  // namespace mpg::grammar
