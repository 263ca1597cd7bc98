// SPDX-License-Identifier: Apache-2.0
// Internal to grammar/: the probabilistic Earley chart that earley.cpp fills (inside, Viterbi and
// count passes) and inside_outside.cpp walks backwards (outside pass). Not part of the public API;
// callers hold it through ParseWorkspace.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <new>
#include <span>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/earley.hpp"

namespace mpg::grammar::detail {

/// Parse counts saturate at UINT64_MAX (which also stands for infinitely many).
inline std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}
inline std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

/// The allocator of the chart's arrays: whole cache lines (64 bytes), so that no line of a
/// chart, which one thread writes, holds data another thread reads or writes (false sharing made
/// two threads parse at the speed of one).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::size_t kLine = 64;
  CacheLineAllocator() = default;
  template <class U>
  explicit CacheLineAllocator(const CacheLineAllocator<U>& /*other*/) noexcept {}
  /// The bytes allocated for `count` elements: whole lines.
  static constexpr std::size_t bytes_for(std::size_t count) {
    return (count * sizeof(T) + kLine - 1) / kLine * kLine;
  }
  /// Room for `count` elements, from a line boundary to a line boundary.
  T* allocate(std::size_t count) {
    if (count > (SIZE_MAX - kLine) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(::operator new (bytes_for(count), std::align_val_t{kLine}));
  }
  void deallocate(T* p, std::size_t /*count*/) noexcept {
    ::operator delete (p, std::align_val_t{kLine});
  }
  friend bool operator==(CacheLineAllocator /*a*/, CacheLineAllocator /*b*/) { return true; }
};
/// An array of the chart (see CacheLineAllocator).
template <class T>
using ChartArray = std::vector<T, CacheLineAllocator<T>>;

/// An Earley item (production p, dot d ≥ 1, origin k) ending at the position whose item range
/// holds it. Items with d = 0 (predictions) are never stored: the predicted non-terminals of a
/// position are a bitset and their forward mass a vector (Stolcke 1995, Sec. 4.4).
struct Item {
  std::uint32_t state = 0;        ///< first_state(p) + d
  std::uint32_t origin = 0;       ///< k
  double inside = 0.0;            ///< γ̃: inner probability, scaled by 1/∏ c_t over (k, j]
  double viterbi = 0.0;           ///< ln of the best partial derivation (unscaled, nats)
  std::uint64_t count = 0;        ///< number of partial derivations, saturating
  std::uint32_t next = kNone;     ///< next item waiting for the same symbol, or next complete
                                  ///< item of the same origin (an item is one or the other)
  std::uint32_t bp_left = kNone;  ///< Viterbi: item with dot d − 1 (kNone when d = 1)
  /// Viterbi: constituent for β[d−1] (kNone: a terminal; kLeoBit | e: the Leo completion e)
  std::uint32_t bp_child = kNone;
};

/// Marks Item::bp_child as the index of a LeoCompletion rather than a constituent.
inline constexpr std::uint32_t kLeoBit = 0x80000000U;
/// A Leo memo entry: (position, B) is known not to be deterministic.
inline constexpr std::uint32_t kNotLeo = kNone - 1;

/// Leo's (1991) deterministic reduction at position i for a complete non-terminal B: exactly one
/// item w at i can use B (through A ⇒* B by units; no predicted production starts with any such
/// A), and w has A as its last symbol. A complete B over [i, j) then yields exactly one complete
/// item, w advanced over A, and if that item's (origin, lhs) is a link too, the chain goes on.
/// The link stores the product along the chain up to its top T, the first complete item that is
/// not a link: γ̃(T) += inside · β̃'(B) (Stolcke 1995, Eq. 13-14 applied link by link).
struct LeoLink {
  std::uint32_t position = 0;    ///< i
  std::uint32_t lhs = 0;         ///< B
  std::uint32_t via = 0;         ///< A: the symbol w waits for, A ⇒* B by units
  std::uint32_t wait = kNone;    ///< w, the one item at i that waits for A
  std::uint32_t parent = kNone;  ///< link of (origin(w), lhs(w)), kNone at the top
  std::uint32_t top = 0;         ///< the top link of the chain (this one when parent = kNone)
  double inside = 0.0;      ///< Π over the chain of γ̃(w)·R_U[A][B], scaled over (origin(T), i]
  double viterbi = 0.0;     ///< Σ over the chain of ln γ_max(w) + ln (best unit chain A ⇒* B)
  std::uint64_t count = 0;  ///< Π over the chain of count(w)·chains(A ⇒* B), saturating
};

/// One use of a link: the complete items of B over [i, j) of one group, summed into β̃'(B),
/// added to the chain's top item `target` at j.
struct LeoCompletion {
  std::uint32_t target = 0;     ///< the top item T at j
  std::uint32_t link = 0;       ///< the link (i, B)
  std::uint32_t best_item = 0;  ///< Viterbi: the best complete item of B over [i, j)
};

/// A completed non-terminal A over [origin, end) of one group, after the unit closure:
/// β(A) = Σ_B R_U[A][B] β'(B) (Stolcke 1995, Eq. 22-23).
struct Constituent {
  std::uint32_t nt = 0;
  std::uint32_t origin = 0;
  double inside = 0.0;           ///< β̃(A), scaled like an item
  double inside_prime = 0.0;     ///< β̃'(A): derivations whose top production is not a unit one
  double viterbi = 0.0;          ///< ln of the best derivation of A over the span
  std::uint64_t count = 0;       ///< derivations of A over the span, saturating
  std::uint32_t source = kNone;  ///< Viterbi: B with A ⇒* B by units and the best β'(B)
  std::uint32_t best_item = kNone;  ///< Viterbi: best complete non-unit item of A, if any
};

/// All constituents [origin, end) finalized together, and the edges they fed.
struct Group {
  std::uint32_t origin = 0;
  std::uint32_t cons_begin = 0, cons_end = 0;
  std::uint32_t edge_begin = 0, edge_end = 0;
  std::uint32_t leo_begin = 0, leo_end = 0;  ///< its LeoCompletions
  std::uint32_t complete_head = kNone;       ///< list of the complete items (via Item::next)
};

/// target += left × child (left = kNone: a predicted production, factor ρ; child = kNone: a
/// scanned terminal, factor 1/c_end).
struct Edge {
  std::uint32_t target = 0, left = kNone, child = kNone;
};

/// The parse forest of one sequence: the chart's hypergraph (items, constituents, groups,
/// edges, Leo links and completions) as the parser left it. Which of them exist depends on the
/// sequence and on which productions have ρ > 0, not on ρ, so later E-steps of one EM run
/// recompute the inner probabilities on it (Chart::replay) instead of parsing again. The arrays
/// are exact copies of the chart's (their sizes, not its capacities).
struct Forest {
  std::uint32_t n = 0;
  std::uint32_t root = kNone;
  std::uint64_t parse_count = 0;  ///< the root's, which depends on the structure only
  ChartArray<Item> items;
  ChartArray<std::uint32_t> pos_begin;
  ChartArray<Constituent> cons;
  ChartArray<std::uint32_t> step_cons_begin;
  ChartArray<Group> groups;
  ChartArray<std::uint32_t> step_group_begin;
  ChartArray<Edge> edges;
  ChartArray<std::uint32_t> scan_edge_begin, scan_edge_end;
  ChartArray<LeoLink> links;
  ChartArray<LeoCompletion> completions;
  ChartArray<double> inv_scale;
  /// Per link: the index in unit_column(lhs) of its entry R_U[via][lhs].
  ChartArray<std::uint32_t> link_entry;

  /// Bytes held by the arrays.
  [[nodiscard]] std::size_t memory_bytes() const;
};

/// The chart and every scratch array, reused from sequence to sequence: after the first few
/// sequences the hot path allocates nothing.
class alignas(64) Chart {
 public:
  /// What parse() and expected_counts() share: maps `sequence` to terminal codes, fills the
  /// chart (recording the hypergraph for the outside pass when `edges`) and returns ok, the
  /// failing position, ln p, the Viterbi score and the parse count of the root. The tree and the
  /// outside pass are the callers' own walks over the chart.
  ParseResult parse(const CompiledGrammar& g, std::span<const ir::SymbolId> sequence, bool edges);

  /// Bytes held by every array of the chart (capacities, not sizes).
  [[nodiscard]] std::size_t memory_bytes() const;

  /// Thrown inside the chart when it would grow past its memory budget.
  struct OverBudget {};
  /// Throws OverBudget when `extra` more bytes would take the chart past the budget.
  void check_budget(std::size_t extra) const;
  /// Runs `pass` (a pass over this chart); on OverBudget or std::bad_alloc frees the chart,
  /// keeping the Leo setting, and returns false.
  template <class Pass>
  bool guarded(Pass&& pass) {
    try {
      pass();
      return true;
    } catch (const OverBudget&) {
    } catch (const std::bad_alloc&) {
    }
    const bool keep_leo = leo;
    *this = Chart();
    leo = keep_leo;
    return false;
  }

  /// Copies the hypergraph of the last successful parse with edges into `forest` (forest.cpp).
  void save(const CompiledGrammar& g, Forest& forest) const;
  /// Exchanges the hypergraph arrays (and n, root) of the chart with those of `forest`, in
  /// O(1): swapped in, the chart holds the forest for replay() and the outside pass; swapped
  /// back, the forest has its arrays again and the chart its own.
  void swap(Forest& forest) noexcept;
  /// Recomputes the inner probabilities (γ̃ of the items, β̃ and β̃' of the constituents, the Leo
  /// links' products), the scales c_j and log_scale of the hypergraph the chart holds under
  /// g's current ρ, with the forward pass's arithmetic in its order, so every value is
  /// bit-identical to that of a new parse. g must have the support the hypergraph was built
  /// with. Sets ok (false when the root's inner probability underflows, as run() would).
  void replay(const CompiledGrammar& g, std::span<const std::uint32_t> link_entry);

  // Results of run().
  bool ok = false;
  std::uint32_t fail_position = kNone;
  std::uint32_t root = kNone;  ///< constituent of START over [0, n)
  double log_scale = 0.0;      ///< Σ ln c_t

  std::uint32_t n = 0;
  ChartArray<Item> items;
  ChartArray<std::uint32_t> pos_begin;  ///< items of position j: [pos_begin[j], pos_begin[j+1])
  ChartArray<Constituent> cons;
  ChartArray<std::uint32_t> step_cons_begin;  ///< constituents ending at j
  ChartArray<Group> groups;
  ChartArray<std::uint32_t> step_group_begin;  ///< groups of step j (in creation order)
  ChartArray<Edge> edges;
  ChartArray<std::uint32_t> scan_edge_begin, scan_edge_end;  ///< per step
  ChartArray<LeoLink> links;                                 ///< Leo links, created on first use
  ChartArray<LeoCompletion> completions;                     ///< per group: [leo_begin, leo_end)
  ChartArray<double> inv_scale;                              ///< 1/c_j per position
  ChartArray<std::uint32_t> codes;                           ///< input buffer of parse()

  // Scratch for the outside pass (inside_outside.cpp).
  ChartArray<double> outside_item, outside_cons, outside_prime;
  ChartArray<std::uint32_t> nt_cons, nt_stamp, prime_stamp, touched;
  std::uint32_t stamp = 0;
  ChartArray<double> link_mass, leo_value;  ///< posterior mass through each link; per-nt value
  ChartArray<std::uint32_t> link_order, link_at;     ///< links by position (counting sort)
  ChartArray<std::uint32_t> leo_stamp, leo_link_of;  ///< per nt: the group's Leo lhs

  /// Leo's optimization on (the default) or off: the reference path of the tests, with the
  /// quadratic right recursion of the plain Earley parser.
  bool leo = true;

 private:
  /// Fills the chart for `codes` (terminal codes; kNone for a symbol unknown to the grammar).
  /// `edges` records the hypergraph for the outside pass.
  void run(const CompiledGrammar& g, std::span<const std::uint32_t> codes, bool edges);
  /// Maps a sequence of ir ids to terminal codes in `codes` (kNone for non-terminals and
  /// symbols the grammar does not know).
  void set_input(const CompiledGrammar& g, std::span<const ir::SymbolId> sequence);
  void reset(const CompiledGrammar& g, std::uint32_t length);
  std::uint32_t find_or_add(const CompiledGrammar& g, std::uint32_t state, std::uint32_t origin,
                            bool& added);
  void grow_table(const CompiledGrammar& g);
  std::uint32_t push_item(const CompiledGrammar& g, std::uint32_t state, std::uint32_t origin);
  void advance(const CompiledGrammar& g, std::uint32_t left, std::uint32_t child,
               double child_inside, double child_viterbi, std::uint64_t child_count);
  void predict_advance(const CompiledGrammar& g, std::uint32_t position, std::uint32_t code,
                       std::uint32_t child, double child_inside, double child_viterbi,
                       std::uint64_t child_count);
  void sum_complete(const CompiledGrammar& g, std::uint32_t head);
  void close_units(const CompiledGrammar& g);
  void finalize_group(const CompiledGrammar& g, std::uint32_t origin);
  /// The link of (position, B), created with its whole chain on first use; kNone when B is not
  /// deterministic at `position` (leo.cpp).
  std::uint32_t leo_link(const CompiledGrammar& g, std::uint32_t position, std::uint32_t b);
  /// The one item at `position` that a complete B can advance, or kNone; `entry` gets the unit
  /// closure entry of the symbol it waits for.
  std::uint32_t leo_wait(const CompiledGrammar& g, std::uint32_t position, std::uint32_t b,
                         const ClosureEntry*& entry) const;
  /// Adds a group's β̃'(B) (with its Viterbi score, count and best item) to the top of `link`.
  void leo_complete(const CompiledGrammar& g, std::uint32_t link, double inside, double viterbi,
                    std::uint64_t count, std::uint32_t best_item);
  void end_step(const CompiledGrammar& g, std::uint32_t j);
  /// Sizes the per-non-terminal completion arrays (β', β, Viterbi, counts, flags) to
  /// nonterminal_count() and empties the touched lists; for a parse and a replay alike.
  void reset_completion_workspace();
  /// Adds the forward probability α = a_origin[lhs] · γ of an item waiting for `next` to the
  /// waiting mass of `next` (a non-terminal) and returns it.
  double add_waiting_mass(const CompiledGrammar& g, const Item& it, std::uint32_t next);
  /// Rescales position j by 1 / c_j (c_j = 1 when it is 0 or not finite): its items
  /// [item_begin, item_end) and constituents [step_cons_begin[j], cons_end); records the scale
  /// and adds ln c_j to log_scale. Returns 1 / c_j.
  double rescale_position(std::uint32_t j, double c, std::uint32_t item_begin,
                          std::uint32_t item_end, std::size_t cons_end);
  // replay()'s steps (forest.cpp).
  void replay_prepare(const CompiledGrammar& g);
  void replay_edges(const CompiledGrammar& g, std::uint32_t begin, std::uint32_t end);
  void replay_group(const CompiledGrammar& g, const Group& grp,
                    std::span<const std::uint32_t> link_entry, std::uint32_t& links_done);
  void replay_end_step(const CompiledGrammar& g, std::uint32_t j);
  [[nodiscard]] bool predicted(std::uint32_t position, std::uint32_t nt) const {
    return (pred_[std::size_t{position} * words_ + nt / 64] >> (nt % 64)) & 1U;
  }

  /// Room for one more element of `v`: the arrays that grow with the input grow through here,
  /// by doubling, and only within the budget.
  template <class V>
  void room(V& v) {
    if (v.size() < v.capacity()) [[likely]]
      return;
    const std::size_t more = std::max<std::size_t>(v.capacity(), 64);
    check_budget(more * sizeof(typename V::value_type));
    v.reserve(v.capacity() + more);
  }
  /// Bytes of the tables that reset() sizes by (n + 1) × symbols.
  [[nodiscard]] std::size_t table_bytes(const CompiledGrammar& g, std::uint32_t length) const;

  std::size_t budget_ = 0;  // bytes; 0: none (memory_budget() at the start of each parse)
  bool record_edges_ = false;
  std::uint32_t ncode_ = 0, nnt_ = 0, words_ = 1;
  std::uint32_t generation_ = 0;
  std::uint32_t current_step_begin_ = 0;
  ChartArray<std::uint32_t> heads_;     // (n+1) × ncode: items waiting for a code at a position
  ChartArray<std::uint64_t> pred_;      // (n+1) × words
  ChartArray<double> pmass_;            // (n+1) × nnt: forward mass a_j[X] of predicted X
  ChartArray<std::uint32_t> leo_memo_;  // (n+1) × nnt: kNone unknown, kNotLeo, or a link
  ChartArray<std::size_t> heads_written_, pmass_written_, leo_written_;  // slots to clear
  struct LeoStep {
    std::uint32_t position, lhs, wait;
    const ClosureEntry* entry;
  };
  ChartArray<LeoStep> leo_pending_;
  // Dedup of (state, origin) for items of the current step (dot ≥ 2 only).
  ChartArray<std::uint64_t> table_key_;
  ChartArray<std::uint32_t> table_val_, table_stamp_;
  std::uint32_t table_mask_ = 0, table_used_ = 0;
  // Complete items per origin in the current step.
  ChartArray<std::uint32_t> complete_head_, complete_stamp_;
  ChartArray<std::uint32_t> heap_;
  // Per-non-terminal scratch of finalize_group / end_step.
  ChartArray<double> beta_prime_, beta_, vit_prime_, vit_, wait_mass_;
  ChartArray<std::uint64_t> count_prime_, count_;
  ChartArray<std::uint32_t> best_item_, source_, touched_prime_, touched_, leo_of_;
  ChartArray<std::uint8_t> flag_prime_, flag_;
};

/// The Viterbi tree of a successful parse: START over [0, n), following the back-pointers of
/// items, constituents and Leo completions (viterbi_tree.cpp).
ParseTree build_tree(const CompiledGrammar& g, const Chart& chart);

}  // namespace mpg::grammar::detail
