// SPDX-License-Identifier: Apache-2.0
// The PCFG engine's compiled form of an ir::Grammar (grammar/): flat production and dotted-state
// tables plus the unit and left-corner closures of Stolcke (1995), computed and stored as sparse
// rows. Compile once, then parse, re-estimate and sample many sequences against it; attributes
// are ignored here.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "grammar/expected.hpp"
#include "ir/grammar.hpp"

namespace mpg::grammar {

/// "No index" for every uint32 index of the engine.
inline constexpr std::uint32_t kNone = UINT32_MAX;

/// Where a flat production index comes from: grammar.rules[rule].productions[alternative].
struct ProductionRef {
  std::uint32_t rule = 0;
  std::uint32_t alternative = 0;
};

/// One non-zero entry of a closure matrix, seen from one of its two symbols.
struct ClosureEntry {
  std::uint32_t other = 0;   ///< the other non-terminal code
  double value = 0.0;        ///< R[A][B], a probability mass (sum over chains, may exceed 1)
  double viterbi_log = 0.0;  ///< ln of the most probable chain A ⇒* B (nats)
  std::uint64_t chains = 0;  ///< number of chains A ⇒* B, saturating at UINT64_MAX (= infinite)
  std::uint32_t first_production = kNone;  ///< first unit production of the best chain (A ≠ B)
};

/// An ir::Grammar compiled into flat tables. Symbols get dense *codes*: non-terminals
/// [0, nonterminal_count()), then terminals [nonterminal_count(), code_count()). Productions get
/// flat indices in the order of grammar.rules[*].productions[*]; a production's dotted states
/// are first_state(p) + d for dot d ∈ [0, |β|].
///
/// Productions with ρ = 0 (log_prob = −∞) are kept in the flat order but left out of the parse
/// and sampling tables: they derive nothing.
class CompiledGrammar {
 public:
  /// Compiles `grammar` over `symbols`. Fails with "inconsistent grammar: …" when the unit
  /// closure R_U = (I − P_U)⁻¹ or the left-corner closure R_L = (I − P_L)⁻¹ (Stolcke 1995,
  /// Sec. 4.5 and 4.7) is singular or does not converge, and on structural errors (no start
  /// symbol, an empty right-hand side, a probability that is NaN or above 1).
  static Expected<CompiledGrammar> compile(const ir::SymbolTable& symbols,
                                           const ir::Grammar& grammar);

  /// Replaces every production's ln ρ (flat order, size production_count()) and recomputes the
  /// closures; the structure is unchanged. On failure the grammar is left as it was. The cost is
  /// linear in the closures' entries, plus a dense inversion per cyclic strongly connected
  /// component of the unit and left-corner relations, at that component's size.
  Expected<void> set_log_probs(std::span<const double> log_probs);
  /// Every production's ln ρ in flat order (nats).
  [[nodiscard]] std::vector<double> log_probs() const { return log_prob_; }

  // --- Symbols -------------------------------------------------------------------------------
  [[nodiscard]] std::uint32_t nonterminal_count() const { return nonterminal_count_; }
  [[nodiscard]] std::uint32_t code_count() const {
    return static_cast<std::uint32_t>(symbol_of_code_.size());
  }
  [[nodiscard]] bool is_nonterminal(std::uint32_t code) const { return code < nonterminal_count_; }
  /// The code of an ir symbol, or kNone when the symbol is unknown to this grammar.
  [[nodiscard]] std::uint32_t code_of(ir::SymbolId id) const {
    return id < code_of_symbol_.size() ? code_of_symbol_[id] : kNone;
  }
  /// The ir symbol of a code.
  [[nodiscard]] ir::SymbolId symbol_of(std::uint32_t code) const { return symbol_of_code_[code]; }
  /// The code of the start symbol (a non-terminal).
  [[nodiscard]] std::uint32_t start() const { return start_; }
  /// The symbol table the grammar was compiled over (names for messages).
  [[nodiscard]] const ir::SymbolTable& symbols() const { return *symbols_; }

  // --- Productions ---------------------------------------------------------------------------
  [[nodiscard]] std::uint32_t production_count() const {
    return static_cast<std::uint32_t>(lhs_.size());
  }
  [[nodiscard]] std::uint32_t lhs(std::uint32_t p) const { return lhs_[p]; }
  /// Right-hand side β of p as codes.
  [[nodiscard]] std::span<const std::uint32_t> rhs(std::uint32_t p) const {
    return {rhs_codes_.data() + rhs_begin_[p], rhs_begin_[p + 1] - rhs_begin_[p]};
  }
  [[nodiscard]] double prob(std::uint32_t p) const { return prob_[p]; }          ///< ρ
  [[nodiscard]] double log_prob(std::uint32_t p) const { return log_prob_[p]; }  ///< ln ρ
  /// A → B with B a non-terminal: handled by the unit closure, never as an Earley item.
  [[nodiscard]] bool is_unit(std::uint32_t p) const { return unit_[p] != 0; }
  [[nodiscard]] ProductionRef ref(std::uint32_t p) const { return ref_[p]; }
  /// The productions of a non-terminal with ρ > 0, in source order.
  [[nodiscard]] std::span<const std::uint32_t> productions_of(std::uint32_t nt) const {
    return {nt_prods_.data() + nt_prods_begin_[nt], nt_prods_begin_[nt + 1] - nt_prods_begin_[nt]};
  }

  // --- Dotted states ---------------------------------------------------------------------------
  /// Code after the dot of a state, or kNone when the state is complete.
  [[nodiscard]] std::uint32_t state_next(std::uint32_t s) const { return state_next_[s]; }
  [[nodiscard]] std::uint32_t state_production(std::uint32_t s) const { return state_prod_[s]; }
  [[nodiscard]] std::uint32_t first_state(std::uint32_t p) const { return rhs_begin_[p] + p; }
  [[nodiscard]] std::uint32_t state_count() const {
    return static_cast<std::uint32_t>(state_next_.size());
  }

  // --- Earley tables ---------------------------------------------------------------------------
  /// Non-unit productions with ρ > 0 whose β starts with `code` (terminal or non-terminal).
  [[nodiscard]] std::span<const std::uint32_t> starting_with(std::uint32_t code) const {
    return {first_prods_.data() + first_begin_[code], first_begin_[code + 1] - first_begin_[code]};
  }
  /// Column B of the unit closure: every A with A ⇒* B by unit productions (A = B first).
  [[nodiscard]] std::span<const ClosureEntry> unit_column(std::uint32_t b) const {
    return {unit_col_.data() + unit_col_begin_[b], unit_col_begin_[b + 1] - unit_col_begin_[b]};
  }
  /// Row A of the unit closure: every B with A ⇒* B (value = R_U[A][B]).
  [[nodiscard]] std::span<const ClosureEntry> unit_row(std::uint32_t a) const {
    return {unit_row_.data() + unit_row_begin_[a], unit_row_begin_[a + 1] - unit_row_begin_[a]};
  }
  /// Row Y of the left-corner closure: every X with Y ⇒*_L X (value = R_L[Y][X]).
  [[nodiscard]] std::span<const ClosureEntry> left_corner_row(std::uint32_t y) const {
    return {lc_row_.data() + lc_row_begin_[y], lc_row_begin_[y + 1] - lc_row_begin_[y]};
  }
  /// 64-bit words of a non-terminal bitset.
  [[nodiscard]] std::uint32_t bitset_words() const { return words_; }
  /// Row Y of R_L as a bitset over non-terminal codes (bitset_words() words).
  [[nodiscard]] const std::uint64_t* left_corner_bits(std::uint32_t y) const {
    return lc_bits_.data() + std::size_t{y} * words_;
  }

 private:
  /// The structure of the unit and left-corner closures (their arcs and strongly connected
  /// components), which depends on which productions have ρ > 0 and not on ρ: kept so that
  /// set_log_probs recomputes only the values while that set stays the same, with the same
  /// arithmetic in the same order as a full build. A copy starts without it.
  class ClosureCache {
   public:
    struct Impl;
    ClosureCache();
    ~ClosureCache();
    ClosureCache(const ClosureCache& other);
    ClosureCache& operator=(const ClosureCache& other);
    ClosureCache(ClosureCache&& other) noexcept;
    ClosureCache& operator=(ClosureCache&& other) noexcept;
    std::unique_ptr<Impl> impl;
  };

  /// The productions with ρ > 0 per non-terminal and by first symbol.
  void build_tables();
  Expected<void> build_closures();

  const ir::SymbolTable* symbols_ = nullptr;
  std::uint32_t nonterminal_count_ = 0;
  std::uint32_t start_ = kNone;
  std::vector<std::uint32_t> code_of_symbol_;
  std::vector<ir::SymbolId> symbol_of_code_;

  std::vector<std::uint32_t> lhs_;
  std::vector<std::uint32_t> rhs_begin_;  // size P + 1
  std::vector<std::uint32_t> rhs_codes_;
  std::vector<double> prob_;
  std::vector<double> log_prob_;
  std::vector<std::uint8_t> unit_;
  std::vector<ProductionRef> ref_;
  std::vector<std::uint32_t> nt_prods_begin_, nt_prods_;

  std::vector<std::uint32_t> state_next_, state_prod_;

  std::vector<std::uint32_t> first_begin_, first_prods_;
  std::vector<std::uint32_t> unit_col_begin_, unit_row_begin_, lc_row_begin_;
  std::vector<ClosureEntry> unit_col_, unit_row_, lc_row_;
  std::uint32_t words_ = 1;
  std::vector<std::uint64_t> lc_bits_;
  ClosureCache closures_;
};

/// Writes `log_probs` (flat order of `compiled`) back into `grammar`'s productions, keeping
/// its structure, names, ranges and blocks. `grammar` must be the one that was compiled.
void apply_log_probs(const CompiledGrammar& compiled, std::span<const double> log_probs,
                     ir::Grammar& grammar);

}  // namespace mpg::grammar
