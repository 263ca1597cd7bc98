// SPDX-License-Identifier: Apache-2.0
// ALERGIA (Carrasco & Oncina 1994), the classical learner of a deterministic probabilistic
// automaton from positive strings by state merging, as the suite's classical peer (issue 26):
// a frequency prefix tree, red-blue merging under Hoeffding bounds at confidence α, and the
// result as a right-linear grammar so that the suite's metrics measure it as they measure mpg.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bench/suite/task_suite.hpp"

namespace mpg::suite {

/// A deterministic probabilistic automaton over terminals 0..alphabet-1: state 0 is initial.
struct Pfa {
  struct State {
    std::vector<std::uint32_t> next;  ///< next[a]: the successor on a, or kNoState
    std::vector<double> count;        ///< count[a]: strings that leave on a (frequencies)
    double ends = 0.0;                ///< strings that end here
    double passes = 0.0;              ///< strings that reach this state (ends + Σ count)
  };
  static constexpr std::uint32_t kNoState = UINT32_MAX;
  std::vector<State> states;

  /// ln p(d) (nats): Σ ln count/passes along d and ln ends/passes at its end; −∞ when a
  /// transition is missing or d ends where no string ended.
  [[nodiscard]] double log_prob(std::span<const ir::SymbolId> d) const;
};

/// ALERGIA on `demos` over `alphabet` terminals with confidence `alpha` (0 < α ≤ 1; larger
/// merges less), in the Markov-chain form of AALpy's run_Alergia: the blue state of the shortest,
/// then lexicographically first prefix merges into the first compatible red state (reds in that
/// order), where compatible means entered by the same symbol and every end and transition
/// frequency of the prefix tree passing
/// |f1/n1 − f2/n2| ≤ √(½ ln(2/α)) (1/√n1 + 1/√n2), recursively through common successors.
Pfa alergia(std::span<const Sequence> demos, std::size_t alphabet, double alpha);

/// The automaton as a right-linear grammar over the task's alphabet (Q → a Q' and Q → a, ρ from
/// the frequencies), for suite::evaluate: the same distribution over non-empty strings.
Induced pfa_grammar(const Pfa& pfa, std::size_t alphabet);

/// The α grid and the choice on held-out data: 5-fold cross-validation over the distinct
/// demonstrations' copies (fold i holds demonstrations i, i + 5, …), the mean held-out ln p per
/// sequence with the suite's back-off for a sequence the automaton cannot parse; ties to the
/// larger α. Returns α.
double choose_alpha(std::span<const Sequence> demos, std::size_t alphabet);

/// The α values choose_alpha tries.
std::span<const double> alpha_grid();

}  // namespace mpg::suite
