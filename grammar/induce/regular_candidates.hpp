// SPDX-License-Identifier: Apache-2.0
// Generalised starting grammars of the inducer's polish (grammar/induce/): the merged automata of
// state_merging.hpp read as grammars — a union becomes a choice non-terminal, x* a repetition
// UNITS -> UNIT UNITS | UNIT, an optional part two productions — with the productions that no
// demonstration uses removed. The polish ascends the posterior from each of them, and the
// chain keeps whichever grammar scores higher (docs/induction.md, "Generalisation").
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "grammar/corpus.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/state_merging.hpp"

namespace mpg::induce {

/// The grammar of expression `re` of `store`: START's productions are the alternatives of `re`,
/// every other union is a choice non-terminal (shared when the same union occurs twice), x* in a
/// concatenation gives one production without it and one with a repetition non-terminal of x⁺.
/// nullopt when a rule would need more than `max_productions` productions (many optional parts)
/// or the language holds ε.
std::optional<InductionGrammar> regex_grammar(RegexStore& store, std::uint32_t re,
                                              std::size_t max_productions = 64);

/// The distinct candidates of the merged automata with nested futures of k = 1, 2, 3 symbols and
/// equal futures of k = 1, 2 (StateMergeOptions), then of the folded runs (fold_runs, plain and
/// with every copy, and fold_choice_runs: run_folding.hpp), canonical, before fitting. The
/// demonstrations are in the language of each.
std::vector<InductionGrammar> regular_candidates(const grammar::Corpus& corpus,
                                                 std::size_t alphabet_size);

/// `grammar` without the productions whose expected use in D is zero (`usage`, per production
/// in rule-major order, as Score::usage), and without the rules that become unreachable.
InductionGrammar without_unused(const InductionGrammar& grammar, std::span<const double> usage);

}  // namespace mpg::induce
