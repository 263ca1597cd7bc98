// SPDX-License-Identifier: Apache-2.0
// The inducer's final polish and tie-break (grammar/, beyond Sec. 7): a deterministic greedy
// ascent of the posterior (Eq. 9) over every operator move of Sec. 7.2 and the boundary shifts
// below, and the structural key that orders grammars of equal posterior. docs/induction.md,
// "Polish" and "Tie-break".
#pragma once

#include <cstdint>
#include <optional>

#include "grammar/induce/induce.hpp"

namespace mpg::induce {

/// A boundary shift of non-terminal k: one symbol moves across one end of k.
///   extend right: every occurrence of k is followed by the same symbol x; x is removed after
///                 each occurrence and appended to every production of k (k x ↦ k').
///   shrink right: every production of k has ≥ 2 symbols and ends with the same x; x is removed
///                 from them and placed after every occurrence (the inverse of extend right).
/// The left variants mirror these. The language of the grammar is unchanged; the move is the
/// composition insert ∘ chunk of Sec. 7.2 without the (worse) intermediate grammar.
struct Shift {
  std::uint32_t k = 0;
  bool right = true;
  bool extend = true;
};
/// The shifted grammar, or nullopt when the shift does not apply (k = START, no common
/// neighbour / end symbol, an occurrence at a production boundary, x = k).
std::optional<InductionGrammar> apply_shift(const InductionGrammar& grammar, const Shift& shift);

/// The tie-break key (docs/induction.md, "Tie-break"): compared lexicographically.
struct TieKey {
  /// With a library: the number of non-terminals whose every yield is a complete action
  /// (induce_report.hpp). 0 without one.
  int actions = 0;
  /// The number of non-terminals whose every yield is an instance `a x b` of a frequent frame
  /// of the demonstrations (operators.hpp, Frames): the variation between two fixed neighbours,
  /// with both neighbours (`close place_left open`, not `close place_left`).
  int frames = 0;
  /// The number of non-terminals other than START whose every yield is episode-shaped
  /// (Frames::episode_shaped): it begins as a demonstration begins and ends as one ends, so
  /// that `b4 home | s4 home` is preferred to `(b4 | s4) home` when both tie.
  int episodes = 0;
};

/// The key of a grammar state and its score (usage per state production, multiset order).
TieKey tie_key(const InductionGrammar& grammar, const Score& score,
               const ConnectivityRelation& relation, const Frames& frames, TieBreak tie);

/// Posteriors within this relative tolerance tie (the EM fixpoint's rounding).
inline constexpr double kTieTolerance = 1e-9;

/// Whether (lp, key) beats (best_lp, best_key): a higher posterior, or a tie and a larger key.
bool better(double lp, const TieKey& key, double best_lp, const TieKey& best_key, TieBreak tie);

struct PolishOptions {
  int max_steps = 64;               ///< greedy steps at most
  std::size_t max_split_bits = 10;  ///< splits enumerated when |R_A| + N_A ≤ this
  /// The budget, in parses of one distinct demonstration: a neighbour's EM fit costs
  /// corpus.distinct() of them, so at most max_parses / distinct neighbours are scored. Tic-tac-
  /// toe and assembly (4 distinct) score a few thousand; 1,000 sampled assembly demonstrations
  /// (~590 distinct) stop after ~1,700 instead of the O(n²) merges of every step.
  std::size_t max_parses = 250'000;
};

struct PolishResult {
  CanonicalGrammar grammar;  ///< deduplicated and canonical
  Score score;
  int steps = 0;                  ///< moves taken
  std::size_t scored = 0;         ///< neighbours scored (each one EM fit)
  bool budget_exhausted = false;  ///< stopped by PolishOptions::max_parses, not at a maximum
};

/// Greedy ascent from `start`: each step scores every merge, split (small ones fully
/// enumerated), chunk, insert and boundary shift of the current (deduplicated) grammar and takes
/// the best by `better`; it stops when none is better or the budget is spent (then the step in
/// progress still takes the best neighbour it scored). Deterministic: neighbours are visited in
/// the canonical order of the current grammar and ties in the key keep the first.
PolishResult polish(const InductionProblem& problem, Scorer& scorer, PriorKind prior,
                    const CanonicalGrammar& start, TieBreak tie, const Frames& frames,
                    const PolishOptions& options = {});

}  // namespace mpg::induce
