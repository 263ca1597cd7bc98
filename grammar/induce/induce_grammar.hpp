// SPDX-License-Identifier: Apache-2.0
// The inducer's compact grammar (grammar/, Sec. 7): rules as vectors of small symbol-id vectors,
// canonicalised so isomorphic grammars compare and hash equal, and converted to ir::Grammar for
// the Earley parser and inside-outside. Every MCMC state of the inducer is one of these.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "grammar/expected.hpp"
#include "ir/grammar.hpp"

namespace mpg::induce {

/// A symbol of an InductionGrammar: a terminal index t (into the alphabet) or a non-terminal
/// index k with the top bit set.
using Sym = std::uint32_t;
inline constexpr Sym kNonTerminalBit = 0x80000000u;
[[nodiscard]] constexpr bool is_nonterminal_sym(Sym s) {
  return (s & kNonTerminalBit) != 0;
}
[[nodiscard]] constexpr Sym nonterminal_sym(std::uint32_t k) {
  return k | kNonTerminalBit;
}
[[nodiscard]] constexpr std::uint32_t nonterminal_index(Sym s) {
  return s & ~kNonTerminalBit;
}

/// One right-hand side r ∈ (A ∪ V)⁺.
using Rhs = std::vector<Sym>;

/// G_R = {(A, R_A)}: rules[k] is the multiset R_A of non-terminal k; rules[0] is START.
///
/// R_A is a multiset: a merge or insert that makes two productions of one rule equal keeps both
/// copies in the state, so that the move stays reversible (split needs them, Sec. 7.2.1). The
/// scored and printed grammar (dedup()) merges them. docs/induction.md, "Duplicates".
struct InductionGrammar {
  std::vector<std::vector<Rhs>> rules;

  [[nodiscard]] std::size_t nonterminal_count() const { return rules.size(); }
  [[nodiscard]] std::size_t production_count() const;
  /// Σ |r| over all productions.
  [[nodiscard]] std::size_t symbol_count() const;
  friend bool operator==(const InductionGrammar&, const InductionGrammar&) = default;
};

/// A canonical grammar with its 64-bit hash. Isomorphic grammars (same structure up to the
/// numbering of non-terminals and the order of productions) give the same form and hash;
/// docs/induction.md describes the (colour-refinement) labelling and its limits.
struct CanonicalGrammar {
  InductionGrammar grammar;
  std::uint64_t hash = 0;
  /// Old non-terminal index ↦ canonical index (UINT32_MAX for a dropped, unreachable one).
  std::vector<std::uint32_t> relabel;
};

/// Renumbers non-terminals (START = 0, then in order of first occurrence in a breadth-first walk
/// from START that visits productions in an order independent of the numbering) and sorts each
/// multiset R_A. Unreachable non-terminals are dropped.
CanonicalGrammar canonicalize(const InductionGrammar& grammar);

/// The hash of a grammar that is already canonical.
std::uint64_t hash_grammar(const InductionGrammar& grammar);

/// The grammar with duplicate productions of each rule merged (first copy kept), and for each
/// production of `grammar` (rule-major order) its index in the result's rule-major order.
struct Deduplicated {
  InductionGrammar grammar;
  std::vector<std::uint32_t> production_map;
  std::vector<std::uint32_t> multiplicity;  ///< per production of `grammar`: copies in its rule
};
Deduplicated dedup(const InductionGrammar& grammar);

/// The names of a grammar, indexed by non-terminal: rules with one production, used exactly
/// once, not in their own production, and not START. Eq. D1 codes them inline (a name for a
/// sub-sequence that occurs once changes neither the language nor a parse's probability).
std::vector<bool> name_rules(const InductionGrammar& grammar);

/// Structural validity of a state: non-empty START, every non-terminal reachable from START and
/// productive, every symbol in range, no empty production and no cycle of unit productions
/// A ⇒⁺ A. (That every demonstration is generated is checked by parsing.)
bool is_valid(const InductionGrammar& grammar, std::size_t alphabet_size);

/// Table 3: START → one non-terminal per distinct demonstration (ρ = relative frequency),
/// each producing its sequence. Sequences are terminal indices into the alphabet.
InductionGrammar initial_grammar(const grammar::Corpus& corpus);

/// Number of occurrences N_A of non-terminal `k` across all productions, its own included.
std::size_t occurrences(const InductionGrammar& grammar, std::uint32_t k);

/// Converts a (deduplicated) grammar to ir::Grammar over `symbols`, where terminal t has ir id t
/// and non-terminal k has the id `nonterminal_ids[k]`. Productions get `log_probs` (rule-major)
/// or, when empty, uniform probabilities per rule.
ir::Grammar to_ir(const InductionGrammar& grammar, std::span<const ir::SymbolId> nonterminal_ids,
                  std::span<const double> log_probs = {});

/// `grammar` compiled for the parser over `alphabet` terminals named t0, t1, … (terminal t is
/// symbol t) and non-terminals N0, N1, …, with ρ = `log_probs` (rule-major) or uniform;
/// nullopt when it does not compile.
std::optional<grammar::CompiledGrammar> compile_induction_grammar(
    const InductionGrammar& grammar, std::size_t alphabet, std::span<const double> log_probs = {});

/// Converts an ir grammar to the compact form: terminals by name into `alphabet`, START first,
/// then the other non-terminals in rule order. `log_probs` (if given) receives ln ρ of every
/// production in the result's rule-major order. Fails on a terminal outside the alphabet or a
/// non-terminal without productions.
Expected<InductionGrammar> from_ir(const ir::SymbolTable& symbols, const ir::Grammar& grammar,
                                   std::span<const std::string> alphabet,
                                   std::vector<double>* log_probs = nullptr);

}  // namespace mpg::induce
