// SPDX-License-Identifier: Apache-2.0
// Demonstrated recursion (grammar/induce/): whether the demonstrations show every recursion of a
// grammar repeating, read off their parse trees. A loop that no demonstration goes round twice
// with the same unit, or whose units the demonstrations show in one fixed order only, claims
// more than they show (docs/induction.md, "Demonstrated recursion").
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "grammar/corpus.hpp"
#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// One node of a derivation tree over an InductionGrammar: the rule and the production (index
/// within the rule) it applies, and its children left to right: a node index, or a terminal t
/// as kTerminalChild | t.
struct DerivationNode {
  std::uint32_t rule = 0;
  std::uint32_t production = 0;
  std::vector<std::uint32_t> children;
};
inline constexpr std::uint32_t kTerminalChild = 0x80000000u;

/// A derivation tree: its nodes, children after their parent (nodes[0] is the root, START).
using DerivationTree = std::vector<DerivationNode>;

/// The recursive rules of `grammar`: the non-terminals that derive themselves (A ⇒⁺ … A …).
std::vector<std::uint32_t> recursive_rules(const InductionGrammar& grammar);

/// Whether the trees demonstrate recursive rule `p` (recursive_rules). An *iteration* is a node
/// of p; it is followed by the nearest p-nodes below it (those with no p-node between). The
/// *unit* of an iteration is the production it applies with the occurrences of p removed
/// (`P → g h P` and `P → g h` are one unit, `g h`; `P → C P` and `P → C` one unit, the choice
/// C, whatever C derives). The units followed by another iteration are the *continuing* ones.
/// p is demonstrated when its continuing units go round one loop: every continuing unit
/// follows every continuing unit, itself included, along the successions the trees show (one
/// strongly connected set with a cycle; a single unit must follow itself). Otherwise the
/// demonstrations are consistent with the units in one fixed order, each shown at most once or
/// repeated on its own: `X → X d e f | A` with d e f never twice in a row is (d e f)?, and `P →
/// f P | g h P | g h` seen only as f…f g h…g h is f⁺ (g h)⁺, not (f | g h)* g h.
bool recursion_demonstrated(const InductionGrammar& grammar, std::uint32_t p,
                            std::span<const DerivationTree> trees);

/// recursion_demonstrated for every recursive rule of `grammar` (true when there is none).
bool recursions_demonstrated(const InductionGrammar& grammar,
                             std::span<const DerivationTree> trees);

/// The derivation trees of the distinct sequences of `corpus` (terminal t is symbol t) under
/// `grammar` with uniform ρ: each one's Viterbi tree, its only tree when the grammar is
/// unambiguous on it. nullopt when the grammar does not compile or some sequence does not parse.
std::optional<std::vector<DerivationTree>> derivation_trees(const InductionGrammar& grammar,
                                                            const grammar::Corpus& corpus,
                                                            std::size_t alphabet);

/// recursions_demonstrated over the trees of `corpus` (derivation_trees); true when `grammar`
/// has no recursion (no parse then), false when a sequence does not parse.
bool recursions_demonstrated(const InductionGrammar& grammar, const grammar::Corpus& corpus,
                             std::size_t alphabet);

}  // namespace mpg::induce
