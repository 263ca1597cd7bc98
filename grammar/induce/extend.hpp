// SPDX-License-Identifier: Apache-2.0
// Incremental induction (grammar/induce/, Sec. 10 of the paper: "start from an existing grammar"):
// the start grammar that extends a given grammar to new demonstrations, the correspondence of an
// induced grammar to the grammar it started from, and the program rebuilt around the induced
// rules so that surviving non-terminals keep their names and surviving productions their
// attribute blocks (`mpgc induce --from`, docs/induction.md "Extending a grammar").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "grammar/corpus.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "ir/program.hpp"

namespace mpg::induce {

/// "No counterpart" in a Carried map.
inline constexpr std::uint32_t kNoOrigin = UINT32_MAX;

/// Indices (into corpus.sequences) of the distinct demonstrations that `grammar` does not
/// generate. Terminal t of the corpus is alphabet index t; `alphabet_size` is |A|.
std::vector<std::size_t> uncovered(const InductionGrammar& grammar, const grammar::Corpus& corpus,
                                   std::size_t alphabet_size);

/// The start grammar of an incremental induction: `grammar` (unreachable rules dropped) with, for
/// every demonstration d it does not generate, START → N_d and N_d → d added (Table 3 for the
/// new demonstrations only), so that it generates the whole corpus.
InductionGrammar extend_grammar(const InductionGrammar& grammar, const grammar::Corpus& corpus,
                                std::size_t alphabet_size);

/// Where each part of an induced grammar `out` came from in the grammar `from` it started from.
struct Carried {
  /// Per non-terminal of `out`: its counterpart in `from`, or kNoOrigin. START ↦ START.
  std::vector<std::uint32_t> nonterminal;
  /// Per rule of `out`, per production: the index of the same production in the counterpart's
  /// rule of `from` (the right-hand side equal through `nonterminal`), or kNoOrigin.
  std::vector<std::vector<std::uint32_t>> production;
};

/// Matches `out` to `from`: first non-terminals with equal finite languages, then, greedily,
/// the pair that shares the most productions (right-hand sides equal under the matches so far,
/// a pair's own symbols counting as matched, so recursive rules match too), until no pair
/// shares one. Each non-terminal of either side is matched at most once. Deterministic.
Carried carry_over(const InductionGrammar& from, const InductionGrammar& out);

/// A production of the grammar `--from` starts from: (non-terminal, index in its rule).
using PinnedProduction = std::pair<std::uint32_t, std::uint32_t>;

/// The productions of `program` that carry statements written by a person (not a scheme's), as
/// references into its compact form (`ids[k]`: the ir symbol of non-terminal k, from_ir's order).
std::vector<PinnedProduction> written_blocks(const ir::Program& program,
                                             std::span<const ir::SymbolId> ids);

/// Whether every production of `pinned` survives in `out` (carry_over maps some production of
/// `out` to it): the search's admissibility constraint with `--from`, so that a hand-written
/// attribute block keeps the production, and the rule, it was written for.
bool keeps_productions(const InductionGrammar& from, std::span<const PinnedProduction> pinned,
                       const InductionGrammar& out);

/// The program of an incremental induction: `from` with its rules replaced by `out` (ρ from
/// `log_probs`, rule-major). `from_ids[k]` is the ir symbol of non-terminal k of `from_grammar`
/// (its compact form, from_ir's order); `alphabet[t]` names terminal t, every one a terminal of
/// `from.symbols` (terminals new to `from` get one new `terminal` declaration). A matched
/// non-terminal keeps its name, unless the name is the one nonterminal_names gives it in
/// `from_grammar` (a machine-given name, derived again); a surviving production keeps its block
/// and source range. The others are named `fresh_names[k]` (made unique against every symbol
/// of `from`). Attribute groups lose
/// the non-terminals that are gone; comments that lead a vanished rule or production are dropped.
ir::Program rebuild_program(const ir::Program& from, std::span<const ir::SymbolId> from_ids,
                            const InductionGrammar& from_grammar, const InductionGrammar& out,
                            std::span<const double> log_probs,
                            std::span<const std::string> alphabet,
                            std::span<const std::string> fresh_names);

}  // namespace mpg::induce
