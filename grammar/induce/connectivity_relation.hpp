// SPDX-License-Identifier: Apache-2.0
// The abstract connectivity relation the inducer restricts merges with (grammar/, Sec. 6 and
// 7.2.2): per terminal its categories and Con→/Con← sets. It knows no ProMPs; the driver builds
// it from a runtime/promp library (runtime/library_relation.hpp), and without one every pair of
// terminals is connectible.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// Which terminal may follow which, per category. Terminals are alphabet indices.
struct ConnectivityRelation {
  std::size_t alphabet_size = 0;
  /// Names of the categories C_i; with none, all terminals form one implicit category.
  std::vector<std::string> category_names;
  /// Per terminal: its category indices (Eq. 8). A terminal in no category is not subject to
  /// connectivity at all: it is skipped when first/last sets are computed.
  std::vector<std::vector<std::uint32_t>> categories;
  /// connectible[i][j]: θ_i con→ θ_j (meaningful only when i and j share a category).
  std::vector<std::vector<char>> connectible;

  /// Every terminal in one category, every pair connectible: the relation without a library.
  static ConnectivityRelation everything(std::size_t alphabet_size);
  /// Number of categories (1 for the implicit one).
  [[nodiscard]] std::size_t category_count() const {
    return category_names.empty() ? 1 : category_names.size();
  }
  [[nodiscard]] bool in_category(std::uint32_t t, std::uint32_t c) const;
};

/// Per non-terminal, per category c: first_c(A) and last_c(A), the terminals of category c that
/// can be the first (last) primitive *of that category* in a sequence derived from A, skipping
/// primitives of other categories, and whether some derivation of A has no primitive of c at all
/// (A is then transparent for c). Least fixpoint over the productions.
struct BoundarySets {
  std::size_t words = 1;  ///< 64-bit words per terminal bitset
  /// first[k][c], last[k][c]: bitsets over the alphabet.
  std::vector<std::vector<std::vector<std::uint64_t>>> first, last;
  std::vector<std::vector<char>> transparent;  ///< transparent[k][c]
};
BoundarySets boundary_sets(const InductionGrammar& grammar, const ConnectivityRelation& relation);

/// The merge signature of every non-terminal: per category, the transparency flag, ∪ Con←(θ) over
/// θ ∈ first_c(A) and ∪ Con→(θ) over θ ∈ last_c(A) (each Con set restricted to category c).
/// Sec. 7.2.2: A_j and A_k are compatible iff their signatures are equal.
std::vector<std::vector<std::uint64_t>> merge_signatures(const InductionGrammar& grammar,
                                                         const ConnectivityRelation& relation);

}  // namespace mpg::induce
