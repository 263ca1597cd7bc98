// SPDX-License-Identifier: Apache-2.0
// The probabilistic Earley parser (Stolcke 1995) of the PCFG engine (grammar/): for one terminal
// sequence d, ln p(d|G) summed over all parse trees (the factor of Eq. 10), the Viterbi tree and
// its probability, and the number of parses. Any production form, no CNF, unit cycles allowed.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "ir/demos.hpp"
#include "ir/dot.hpp"
#include "ir/grammar.hpp"

namespace mpg::grammar {

namespace detail {
class Chart;
}

/// A sequence of terminals, as ir symbol ids.
using Sequence = ir::Sequence;

/// A parse tree in one flat array; nodes[0] is the root (START over the whole sequence).
struct ParseTree {
  struct Node {
    ir::SymbolId symbol = ir::kNoSymbol;
    std::uint32_t production = kNone;  ///< flat production index; kNone for a terminal leaf
    std::uint32_t begin = 0, end = 0;  ///< the terminals [begin, end) it spans (0-based)
    /// Its children are child_ids[first_child, first_child + child_count).
    std::uint32_t first_child = 0, child_count = 0;
  };
  std::vector<Node> nodes;
  /// The children of every node end to end: two arrays per tree, not one per node.
  std::vector<std::uint32_t> child_ids;

  /// The children of node `i`: node indices, left to right.
  [[nodiscard]] std::span<const std::uint32_t> children(std::uint32_t i) const {
    const Node& n = nodes[i];
    return std::span<const std::uint32_t>(child_ids).subspan(n.first_child, n.child_count);
  }
};

/// What parse() computes for one sequence.
struct ParseResult {
  bool ok = false;  ///< the sequence is in the language (p > 0)
  /// On failure: the 0-based index of the first terminal that no item can scan, or the length of
  /// the sequence when all of it is a proper prefix of the language (it ends too early).
  std::uint32_t fail_position = kNone;
  /// ln p(d|G) over all parse trees (nats); −∞ on failure. Computed with per-position scaling,
  /// so it neither underflows nor overflows for long sequences.
  double log_prob = -std::numeric_limits<double>::infinity();
  /// ln of the probability of the most probable parse tree (nats).
  double viterbi_log_prob = -std::numeric_limits<double>::infinity();
  /// Number of distinct parse trees, saturating at UINT64_MAX (also for infinitely many, as a
  /// unit cycle gives).
  std::uint64_t parse_count = 0;
  /// The chart would have grown past the memory budget (memory_budget()), so the parse
  /// stopped there without allocating it: ok is false and fail_position is kNone.
  bool over_budget = false;
  /// The Viterbi tree, when ParseOptions::tree was set and the parse succeeded.
  std::optional<ParseTree> tree;
};

struct ParseOptions {
  bool tree = false;  ///< build the Viterbi tree
};

/// A reusable chart. Keep one per thread and pass it to every parse: it grows to the largest
/// sequence seen and is then reused without allocating.
class ParseWorkspace {
 public:
  ParseWorkspace();
  ~ParseWorkspace();
  ParseWorkspace(ParseWorkspace&&) noexcept;
  ParseWorkspace& operator=(ParseWorkspace&&) noexcept;
  ParseWorkspace(const ParseWorkspace&) = delete;
  ParseWorkspace& operator=(const ParseWorkspace&) = delete;

  /// Leo's right-recursion optimization (Leo 1991), on by default. Off, the parser is the plain
  /// probabilistic Earley parser, quadratic in time and memory on right recursion: the
  /// reference path that the tests and bench_grammar compare with. Results agree either way.
  void set_leo(bool on);

  /// Bytes the chart holds now (every array's capacity), for benchmarks and memory budgets.
  [[nodiscard]] std::size_t memory_bytes() const;

  /// The chart (for the engine's own passes).
  [[nodiscard]] detail::Chart& chart() { return *chart_; }

 private:
  std::unique_ptr<detail::Chart> chart_;
};

/// The calling thread's own workspace (one per thread, kept for the thread's lifetime): what
/// the parallel scoring and EM use, so repeated calls from the inducer reuse their charts.
/// score() and reestimate() may run parses on this thread's workspace (as a TBB worker), so a
/// chart is only meaningful until the next engine call on the same thread; ParseResult owns
/// everything it returns.
ParseWorkspace& thread_workspace();

/// The memory budget of one chart, in bytes (0: none), for every parse of the process: a chart
/// that would grow past it stops and reports ParseResult::over_budget, and so does one whose
/// allocation fails (std::bad_alloc never leaves the engine). The chart is freed then.
void set_memory_budget(std::size_t bytes);
[[nodiscard]] std::size_t memory_budget();
/// The default budget: half of physical memory, shared by the worker threads (each has its own
/// chart): physical / 2 / tbb::info::default_concurrency().
[[nodiscard]] std::size_t default_memory_budget();
/// A lower bound of the chart of `length` terminals under a grammar of `nonterminals` and
/// `codes` symbols (terminals included): the tables sized by (n + 1) × symbols and one item
/// per terminal. A linear (Leo or left-recursive) parse needs a small multiple of it.
[[nodiscard]] std::size_t chart_bytes_estimate(std::size_t nonterminals, std::size_t codes,
                                               std::size_t length, bool leo = true);

/// Parses `sequence` (terminal symbol ids; a non-terminal or unknown id fails at its position).
ParseResult parse(const CompiledGrammar& grammar, std::span<const ir::SymbolId> sequence,
                  ParseWorkspace& workspace, const ParseOptions& options = {});

/// The tree as an indented text block, one node per line: `A -> b C  (0.7)` for inner nodes
/// and terminal names for leaves.
std::string format_tree(const CompiledGrammar& grammar, const ParseTree& tree);

/// The tree for the dot writer (ir/dot.hpp): non-terminals as boxes, terminals as ellipses in
/// one bottom row in sequence order, every edge labelled with the probability of its parent's
/// production (as format_tree prints it); node i is tree.nodes[i].
ir::DotGraph tree_graph(const CompiledGrammar& grammar, const ParseTree& tree);

}  // namespace mpg::grammar
