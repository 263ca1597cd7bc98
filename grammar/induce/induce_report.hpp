// SPDX-License-Identifier: Apache-2.0
// What the inducer hands to people (grammar/induce/): readable non-terminal names, the finite
// language of a non-terminal (memoised) and the structure checks of the search-quality table.
// The trace files and plots are report/'s (report/induce_trace.hpp).
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "grammar/induce/induce.hpp"

namespace mpg::induce {

/// Readable, unique names for the non-terminals of a (canonical, deduplicated) grammar: START
/// for rule 0, otherwise derived from what each produces (docs/induction.md, "Names"). Equal
/// grammars get equal names. None equals a terminal of `alphabet`.
std::vector<std::string> nonterminal_names(const InductionGrammar& grammar,
                                           const std::vector<std::string>& alphabet);

/// The language of every non-terminal as sets of terminal strings, memoised bottom-up; nullopt
/// for a non-terminal whose language is infinite or exceeds `max_strings` strings or
/// `max_length` terminals (so a deeply shared hierarchy costs its size, not its expansion).
std::vector<std::optional<std::set<Rhs>>> finite_languages(const InductionGrammar& grammar,
                                                           std::size_t max_strings = 256,
                                                           std::size_t max_length = 256);

/// True when some non-terminal other than START has exactly `language` as its language.
bool has_nonterminal_for(const InductionGrammar& grammar, const std::set<Rhs>& language);

/// Whether a terminal string is a complete action under `relation`: it starts and ends with
/// primitives of one category c and the last is connectible to the first, so that c ends where it
/// started (e.g. `close place_left open` returns the hand), and no interior primitive of c does
/// so already (minimal: `B B` is not one when `B` is). Only relations with named categories
/// (from a library) say anything: without one, nothing is a complete action.
bool is_complete_action(std::span<const Sym> yield, const ConnectivityRelation& relation);

/// The tie-break between grammars of equal posterior: the number of non-terminals (START
/// excluded) whose every yield is a complete action.
int complete_actions(const InductionGrammar& grammar, const ConnectivityRelation& relation);

/// Longest production |r| of the grammar (symbols).
std::size_t longest_production(const InductionGrammar& grammar);

}  // namespace mpg::induce
