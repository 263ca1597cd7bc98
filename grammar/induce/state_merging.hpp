// SPDX-License-Identifier: Apache-2.0
// Regular generalisation of the demonstrations (grammar/induce/, beyond Sec. 7): the prefix-tree
// acceptor of the distinct demonstrations, its states merged by their k-tails in blue-fringe
// order (as in RPNI, with a test of nested futures instead of negative examples), and the merged
// automaton read back as a regular expression by state elimination. The inducer turns the
// expression into a grammar (regular_candidates.hpp) and lets the posterior decide whether to keep
// it. docs/induction.md, "Generalisation".
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "grammar/corpus.hpp"
#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// A regular expression over terminal indices, hash-consed in a RegexStore: equal expressions
/// have equal ids.
struct Regex {
  enum class Kind : std::uint8_t { Empty, Symbol, Concat, Union, Star };
  Kind kind = Kind::Empty;           ///< Empty is ε, the empty string
  Sym symbol = 0;                    ///< Symbol: the terminal index
  std::vector<std::uint32_t> parts;  ///< Concat: in order; Union: sorted, distinct; Star: one
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 sees a 0 in the defaulted comparison
  friend auto operator<=>(const Regex&, const Regex&) = default;
};

/// Interning store with the simplifications that keep expressions small: concatenations and
/// unions are flattened, ε leaves concatenations, unions are sets (a one-part union is its part)
/// with their common first and last parts factored out, (x*)* = x*, ε* = ε, and a union with ε
/// that holds x* drops the ε.
class RegexStore {
 public:
  RegexStore();
  [[nodiscard]] std::uint32_t empty() const { return 0; }
  std::uint32_t symbol(Sym s);
  std::uint32_t concat(std::uint32_t a, std::uint32_t b);
  std::uint32_t alternation(std::uint32_t a, std::uint32_t b);
  std::uint32_t star(std::uint32_t a);
  /// The union without its ε part (a itself when it has none).
  std::uint32_t without_empty(std::uint32_t a);
  [[nodiscard]] const Regex& at(std::uint32_t id) const { return nodes_[id]; }
  /// Whether ε is in the language of `id`.
  [[nodiscard]] bool nullable(std::uint32_t id) const;

 private:
  std::uint32_t intern(Regex r);
  /// (u x v | u y v | …) as u (x | y | …) v when the parts share a first or last part; nullopt
  /// when they share none or one of them is ε.
  std::optional<std::uint32_t> factor_common_ends(const std::vector<std::uint32_t>& parts);
  /// Appends x's parts when x is of `kind` (flattening), else x itself.
  void append_flat(Regex::Kind kind, std::uint32_t x, std::vector<std::uint32_t>& parts) const;
  std::vector<Regex> nodes_;
  std::vector<std::pair<Regex, std::uint32_t>> sorted_;  ///< for lookup, kept sorted
};

struct StateMergeOptions {
  /// Two states merge when the set of futures of at most k symbols (the end of the
  /// demonstration a symbol) of one holds that of the other, and a merge that closes a loop
  /// needs the loop's string repeated in a demonstration.
  int k = 1;
  /// Merge only states whose futures are equal (not merely nested): fewer merges, so a state
  /// before a repetition stays apart from one inside it.
  bool equal_tails = false;
  /// Merge only states at the same distance from the root: no loops, so the result is finite,
  /// the demonstrations generalised position by position (the free combination of the choices
  /// of sequences of equal length).
  bool same_depth = false;
  /// The prefix tree is not built beyond this many states (the candidate is then skipped).
  std::size_t max_states = 20'000;
};

/// The language of the merged automaton as an expression in `store`, or nullopt when the prefix
/// tree would exceed options.max_states. The language contains every demonstration of `corpus`.
std::optional<std::uint32_t> merged_language(const grammar::Corpus& corpus,
                                             const StateMergeOptions& options, RegexStore& store);

}  // namespace mpg::induce
