// SPDX-License-Identifier: Apache-2.0
// Repetitions read off the demonstrations themselves (grammar/induce/): every unit that a
// demonstration shows twice in a row becomes a repetition UNITS -> UNIT UNITS | UNIT, innermost
// (shortest) units first, so that a repetition of rows that each hold a repetition is found as
// two nested rules. The inducer polishes the result like the merged-automaton candidates, and
// prefers it when its unit was shown in consecutive counts and the enumerated counts are not
// strongly supported (docs/induction.md, "Repetition from few counts"). A unit may also be a
// choice, (d | e)+, read off the places where two demonstrations differ.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "grammar/corpus.hpp"
#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// One fold: the unit (a string over terminals and earlier folds' repetitions) and the run
/// counts it was shown in, one per folded occurrence.
struct FoldedUnit {
  Rhs unit;
  std::vector<std::size_t> counts;
};

/// The demonstrations with their runs folded: START → every distinct folded demonstration, and
/// for each fold P → X P | X (X → the unit when it has two or more symbols, else the symbol).
struct RunFolding {
  InductionGrammar grammar;
  std::vector<FoldedUnit> units;  ///< in the order they were folded
  /// Some unit was shown in two consecutive counts (c and c + 1 runs).
  [[nodiscard]] bool consecutive_counts() const;
};

/// Folds repeatedly, at most `max_folds` times: the shortest unit (at most `max_unit` symbols)
/// that occurs twice in a row in some demonstration, the one covering most symbols among those,
/// is replaced by a new repetition symbol in every maximal run of two or more, and in every
/// single occurrence whose left and right neighbours each occur beside such a run (the
/// demonstration's start and end count as neighbours); every other occurrence of a unit of two
/// or more symbols becomes its unit symbol X. With `every_copy`, every single occurrence becomes
/// P as well. nullopt when no demonstration has a unit twice in a row. Every demonstration is
/// in the language of the result.
std::optional<RunFolding> fold_runs(const grammar::Corpus& corpus, std::size_t max_unit = 8,
                                    int max_folds = 16, bool every_copy = false);

/// Folds the runs of a unit that is a choice, then the tandem units of the result as fold_runs
/// does. The choice's alternatives (atoms) are read off two demonstrations that differ in one
/// place, p u s and p v s: the differing middles of one context (the symbols around them) are
/// substitutable; shortest first, a middle that is a concatenation of atoms found so far is a
/// run of them, any other (of at most `max_unit` symbols) a new atom. A context qualifies when
/// some middle is a run of two distinct atoms, no atom is a prefix of another, and the runs of
/// two or more atoms in the demonstrations show no fixed order (two distinct atoms in both
/// orders); of those, the one whose runs cover most symbols is folded:
/// C → atom_1 | … | atom_k, P → C P | C, every run of two or more atoms becomes P, and so does
/// a single atom whose neighbours each occur beside such a run. The fold's counts are the runs'
/// lengths in atoms. nullopt when no context qualifies. Every demonstration is in the language.
std::optional<RunFolding> fold_choice_runs(const grammar::Corpus& corpus, std::size_t max_unit = 8,
                                           int max_folds = 16);

}  // namespace mpg::induce
