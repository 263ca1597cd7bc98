// SPDX-License-Identifier: Apache-2.0
// The forward pass of the probabilistic Earley parser (Stolcke 1995) of the PCFG engine
// (grammar/), and the chart's memory budget. Inner probabilities are scaled per position by the
// forward mass c_t (Sec. 4.4's α, Eq. 10 of the paper needs only their product), so 100,000
// terminals neither underflow nor overflow; Viterbi scores are plain log sums. Leo items are in
// leo.cpp, the Viterbi tree in viterbi_tree.cpp.
#include "grammar/earley.hpp"

#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "grammar/chart.hpp"

namespace mpg::grammar {
namespace detail {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

inline std::uint32_t hash_slot(std::uint64_t key, std::uint32_t mask) {
  return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ULL) >> 32) & mask;
}

}  // namespace

std::size_t Chart::table_bytes(const CompiledGrammar& g, std::uint32_t length) const {
  return chart_bytes_estimate(g.nonterminal_count(), g.code_count(), length, leo);
}

void Chart::check_budget(std::size_t extra) const {
  if (budget_ != 0 && memory_bytes() + extra > budget_) throw OverBudget{};
}

void Chart::reset_completion_workspace() {
  if (beta_.size() < nnt_) {
    beta_prime_.resize(nnt_);
    beta_.resize(nnt_);
    vit_prime_.resize(nnt_);
    vit_.resize(nnt_);
    wait_mass_.resize(nnt_);
    count_prime_.resize(nnt_);
    count_.resize(nnt_);
    best_item_.resize(nnt_);
    source_.resize(nnt_);
    leo_of_.resize(nnt_);
    flag_prime_.assign(nnt_, 0);
    flag_.assign(nnt_, 0);
  }
  touched_prime_.clear();
  touched_.clear();
}

void Chart::reset(const CompiledGrammar& g, std::uint32_t length) {
  budget_ = memory_budget();
  if (budget_ != 0 && table_bytes(g, length) > budget_) throw OverBudget{};
  n = length;
  ncode_ = g.code_count();
  nnt_ = g.nonterminal_count();
  words_ = g.bitset_words();
  ok = false;
  fail_position = kNone;
  root = kNone;
  log_scale = 0.0;
  items.clear();
  cons.clear();
  groups.clear();
  edges.clear();
  links.clear();
  completions.clear();
  const std::size_t positions = std::size_t{n} + 1;
  pos_begin.assign(positions + 1, 0);
  step_cons_begin.assign(positions + 1, 0);
  step_group_begin.assign(positions + 1, 0);
  scan_edge_begin.assign(positions, 0);
  scan_edge_end.assign(positions, 0);
  inv_scale.assign(positions, 1.0);
  // heads_ and pmass_ are (n+1) × symbols but sparsely used: undo the previous sequence's
  // writes (kept in the old layout) instead of clearing all of them, then grow.
  for (std::size_t slot : heads_written_) heads_[slot] = kNone;
  for (std::size_t slot : pmass_written_) pmass_[slot] = 0.0;
  for (std::size_t slot : leo_written_) leo_memo_[slot] = kNone;
  heads_written_.clear();
  pmass_written_.clear();
  leo_written_.clear();
  if (heads_.size() < positions * ncode_) heads_.resize(positions * ncode_, kNone);
  if (leo && leo_memo_.size() < positions * nnt_) leo_memo_.resize(positions * nnt_, kNone);
  if (pmass_.size() < positions * nnt_) pmass_.resize(positions * nnt_, 0.0);
  pred_.assign(positions * words_, 0);
  complete_head_.assign(positions, kNone);
  complete_stamp_.assign(positions, 0);
  heap_.clear();
  reset_completion_workspace();
  if (table_key_.empty()) {
    table_key_.assign(1024, 0);
    table_val_.assign(1024, 0);
    table_stamp_.assign(1024, 0);
    table_mask_ = 1023;
  }
  // Stamps of the dedup table and of complete_stamp_ compare against generation_; restart them
  // long before the counter wraps.
  if (generation_ > 0xF0000000U) {
    generation_ = 0;
    std::fill(table_stamp_.begin(), table_stamp_.end(), 0);
  }
  std::fill(complete_stamp_.begin(), complete_stamp_.end(), 0);
}

void Chart::grow_table(const CompiledGrammar& g) {
  const std::size_t size = table_key_.size() * 2;
  table_key_.assign(size, 0);
  table_val_.assign(size, 0);
  table_stamp_.assign(size, 0);
  table_mask_ = static_cast<std::uint32_t>(size - 1);
  table_used_ = 0;
  // Re-insert the current step's items of dot ≥ 2 (the only ones ever looked up).
  for (std::uint32_t idx = current_step_begin_; idx < items.size(); ++idx) {
    const Item& it = items[idx];
    const std::uint32_t p = g.state_production(it.state);
    if (it.state - g.first_state(p) < 2) continue;
    const std::uint64_t key = (std::uint64_t{it.state} << 32) | it.origin;
    std::uint32_t slot = hash_slot(key, table_mask_);
    while (table_stamp_[slot] == generation_) slot = (slot + 1) & table_mask_;
    table_stamp_[slot] = generation_;
    table_key_[slot] = key;
    table_val_[slot] = idx;
    ++table_used_;
  }
}

std::uint32_t Chart::push_item(const CompiledGrammar& g, std::uint32_t state,
                               std::uint32_t origin) {
  const auto idx = static_cast<std::uint32_t>(items.size());
  room(items);
  Item& it = items.emplace_back();
  it.state = state;
  it.origin = origin;
  it.viterbi = kNegInf;
  if (g.state_next(state) == kNone) {
    // Complete: joins the list of its origin; a new origin becomes a pending group.
    if (complete_stamp_[origin] != generation_) {
      complete_stamp_[origin] = generation_;
      complete_head_[origin] = kNone;
      heap_.push_back(origin);
      std::push_heap(heap_.begin(), heap_.end());
    }
    it.next = complete_head_[origin];
    complete_head_[origin] = idx;
  }
  return idx;
}

std::uint32_t Chart::find_or_add(const CompiledGrammar& g, std::uint32_t state,
                                 std::uint32_t origin, bool& added) {
  if (2 * (std::size_t{table_used_} + 1) > table_key_.size()) grow_table(g);
  const std::uint64_t key = (std::uint64_t{state} << 32) | origin;
  std::uint32_t slot = hash_slot(key, table_mask_);
  while (table_stamp_[slot] == generation_) {
    if (table_key_[slot] == key) {
      added = false;
      return table_val_[slot];
    }
    slot = (slot + 1) & table_mask_;
  }
  const std::uint32_t idx = push_item(g, state, origin);
  table_stamp_[slot] = generation_;
  table_key_[slot] = key;
  table_val_[slot] = idx;
  ++table_used_;
  added = true;
  return idx;
}

// Completion (Stolcke 1995, Sec. 4.4): item `left` (dot d ≥ 1) moves over a child into
// (p, d + 1, origin) at the current position: γ += γ(left) · β(child).
void Chart::advance(const CompiledGrammar& g, std::uint32_t left, std::uint32_t child,
                    double child_inside, double child_viterbi, std::uint64_t child_count) {
  const Item l = items[left];
  bool added = false;
  const std::uint32_t idx = find_or_add(g, l.state + 1, l.origin, added);
  Item& t = items[idx];
  t.inside += l.inside * child_inside;
  t.count = sat_add(t.count, sat_mul(l.count, child_count));
  const double v = l.viterbi + child_viterbi;
  if (v > t.viterbi) {
    t.viterbi = v;
    t.bp_left = left;
    t.bp_child = child;
  }
  if (record_edges_) {
    room(edges);
    edges.push_back({idx, left, child});
  }
}

// Prediction followed by one completion or scan: every predicted production q at `position`
// whose β starts with `code` becomes (q, 1, position), γ = ρ_q · β(child). Each is created once.
void Chart::predict_advance(const CompiledGrammar& g, std::uint32_t position, std::uint32_t code,
                            std::uint32_t child, double child_inside, double child_viterbi,
                            std::uint64_t child_count) {
  for (std::uint32_t q : g.starting_with(code)) {
    if (!predicted(position, g.lhs(q))) continue;
    const std::uint32_t idx = push_item(g, g.first_state(q) + 1, position);
    Item& t = items[idx];
    t.inside = g.prob(q) * child_inside;
    t.count = child_count;
    t.viterbi = g.log_prob(q) + child_viterbi;
    t.bp_child = child;
    if (record_edges_) {
      room(edges);
      edges.push_back({idx, kNone, child});
    }
  }
}

// β̃'(A), the best item and the count of every left-hand side A of the complete items `head`.
void Chart::sum_complete(const CompiledGrammar& g, std::uint32_t head) {
  for (std::uint32_t idx = head; idx != kNone; idx = items[idx].next) {
    const Item& it = items[idx];
    const std::uint32_t a = g.lhs(g.state_production(it.state));
    if (!flag_prime_[a]) {
      flag_prime_[a] = 1;
      touched_prime_.push_back(a);
      beta_prime_[a] = 0.0;
      count_prime_[a] = 0;
      vit_prime_[a] = kNegInf;
      best_item_[a] = kNone;
      leo_of_[a] = kNone;
    }
    beta_prime_[a] += it.inside;
    count_prime_[a] = sat_add(count_prime_[a], it.count);
    if (it.viterbi > vit_prime_[a]) {
      vit_prime_[a] = it.viterbi;
      best_item_[a] = idx;
    }
  }
}

// β = R_U β' over the left-hand sides that Leo links did not take (Stolcke 1995, Eq. 22), with
// the best unit chain and the chain counts.
void Chart::close_units(const CompiledGrammar& g) {
  for (std::uint32_t b : touched_prime_) {
    if (leo_of_[b] != kNone) continue;
    for (const ClosureEntry& e : g.unit_column(b)) {
      const std::uint32_t a = e.other;
      if (!flag_[a]) {
        flag_[a] = 1;
        touched_.push_back(a);
        beta_[a] = 0.0;
        count_[a] = 0;
        vit_[a] = kNegInf;
        source_[a] = kNone;
      }
      beta_[a] += e.value * beta_prime_[b];
      count_[a] = sat_add(count_[a], sat_mul(e.chains, count_prime_[b]));
      const double v = e.viterbi_log + vit_prime_[b];
      if (v > vit_[a]) {
        vit_[a] = v;
        source_[a] = b;
      }
    }
  }
}

// All complete items over [origin, current position) are known: sum them into β', send the
// deterministic ones up their Leo chains, close the others over unit productions, record the
// constituents and advance every item at `origin` waiting for them.
void Chart::finalize_group(const CompiledGrammar& g, std::uint32_t origin) {
  Group grp;
  grp.origin = origin;
  grp.complete_head = complete_head_[origin];
  sum_complete(g, grp.complete_head);
  // Leo (1991): a deterministic B goes straight to the top of its chain, with no constituents.
  grp.leo_begin = static_cast<std::uint32_t>(completions.size());
  if (leo)
    for (std::uint32_t b : touched_prime_) {
      leo_of_[b] = leo_link(g, origin, b);
      if (leo_of_[b] != kNone)
        leo_complete(g, leo_of_[b], beta_prime_[b], vit_prime_[b], count_prime_[b], best_item_[b]);
    }
  grp.leo_end = static_cast<std::uint32_t>(completions.size());
  close_units(g);
  grp.cons_begin = static_cast<std::uint32_t>(cons.size());
  for (std::uint32_t a : touched_) {
    room(cons);
    Constituent& c = cons.emplace_back();
    c.nt = a;
    c.origin = origin;
    c.inside = beta_[a];
    c.viterbi = vit_[a];
    c.count = count_[a];
    c.source = source_[a];
    if (flag_prime_[a] && leo_of_[a] == kNone) {
      c.inside_prime = beta_prime_[a];
      c.best_item = best_item_[a];
    }
    flag_[a] = 0;
  }
  for (std::uint32_t b : touched_prime_) flag_prime_[b] = 0;
  touched_prime_.clear();
  touched_.clear();
  grp.cons_end = static_cast<std::uint32_t>(cons.size());
  grp.edge_begin = static_cast<std::uint32_t>(edges.size());
  for (std::uint32_t ci = grp.cons_begin; ci < grp.cons_end; ++ci) {
    const Constituent c = cons[ci];
    for (std::uint32_t left = heads_[std::size_t{origin} * ncode_ + c.nt]; left != kNone;
         left = items[left].next)
      advance(g, left, ci, c.inside, c.viterbi, c.count);
    predict_advance(g, origin, c.nt, ci, c.inside, c.viterbi, c.count);
  }
  grp.edge_end = static_cast<std::uint32_t>(edges.size());
  room(groups);
  groups.push_back(grp);
}

double Chart::add_waiting_mass(const CompiledGrammar& g, const Item& it, std::uint32_t next) {
  const std::uint32_t lhs = g.lhs(g.state_production(it.state));
  const double alpha = pmass_[std::size_t{it.origin} * nnt_ + lhs] * it.inside;
  if (next < nnt_) {
    if (!flag_[next]) {
      flag_[next] = 1;
      touched_.push_back(next);
      wait_mass_[next] = 0.0;
    }
    wait_mass_[next] += alpha;
  }
  return alpha;
}

double Chart::rescale_position(std::uint32_t j, double c, std::uint32_t item_begin,
                               std::uint32_t item_end, std::size_t cons_end) {
  if (!(c > 0.0) || !std::isfinite(c)) c = 1.0;
  const double scale = 1.0 / c;
  for (std::uint32_t idx = item_begin; idx < item_end; ++idx) items[idx].inside *= scale;
  for (std::size_t ci = step_cons_begin[j]; ci < cons_end; ++ci) {
    cons[ci].inside *= scale;
    cons[ci].inside_prime *= scale;
  }
  inv_scale[j] = scale;
  log_scale += std::log(c);
  return scale;
}

// Position j is complete: link its waiting items, pick the scale c_j = Σ α̃ of the waiting items
// (α = a_origin[lhs] · γ, Stolcke's forward probability), rescale everything ending at j, and
// predict for j: the bitset of predicted non-terminals and a_j = Σ_Y α(waiting for Y) R_L[Y].
void Chart::end_step(const CompiledGrammar& g, std::uint32_t j) {
  const std::uint32_t begin = pos_begin[j];
  const auto end = static_cast<std::uint32_t>(items.size());
  double c = 0.0;
  for (std::uint32_t idx = begin; idx < end; ++idx) {
    Item& it = items[idx];
    const std::uint32_t next = g.state_next(it.state);
    if (next == kNone) continue;
    const std::size_t slot = std::size_t{j} * ncode_ + next;
    std::uint32_t& head = heads_[slot];
    if (head == kNone) {
      room(heads_written_);
      heads_written_.push_back(slot);
    }
    it.next = head;
    head = idx;
    c += add_waiting_mass(g, it, next);
  }
  const double scale = rescale_position(j, c, begin, end, cons.size());
  if (j < n) {
    std::uint64_t* bits = pred_.data() + std::size_t{j} * words_;
    const std::size_t row = std::size_t{j} * nnt_;
    for (std::uint32_t y : touched_) {
      const std::uint64_t* lc = g.left_corner_bits(y);
      for (std::uint32_t w = 0; w < words_; ++w) bits[w] |= lc[w];
      const double wy = wait_mass_[y] * scale;
      for (const ClosureEntry& e : g.left_corner_row(y)) {
        double& m = pmass_[row + e.other];
        if (m == 0.0) {
          room(pmass_written_);
          pmass_written_.push_back(row + e.other);
        }
        m += wy * e.value;
      }
    }
  }
  for (std::uint32_t y : touched_) flag_[y] = 0;
  touched_.clear();
}

void Chart::run(const CompiledGrammar& g, std::span<const std::uint32_t> input, bool with_edges) {
  reset(g, static_cast<std::uint32_t>(input.size()));
  record_edges_ = with_edges;
  // Position 0: START is predicted, with forward mass a_0 = R_L[START].
  {
    const std::uint64_t* lc = g.left_corner_bits(g.start());
    std::copy(lc, lc + words_, pred_.begin());
    for (const ClosureEntry& e : g.left_corner_row(g.start())) {
      pmass_[e.other] = e.value;
      pmass_written_.push_back(e.other);
    }
  }
  if (n == 0) {
    fail_position = 0;
    return;
  }
  for (std::uint32_t j = 1; j <= n; ++j) {
    const std::uint32_t i = j - 1;
    const std::uint32_t t = input[i];
    ++generation_;
    table_used_ = 0;
    current_step_begin_ = static_cast<std::uint32_t>(items.size());
    pos_begin[j] = current_step_begin_;
    step_cons_begin[j] = static_cast<std::uint32_t>(cons.size());
    step_group_begin[j] = static_cast<std::uint32_t>(groups.size());
    scan_edge_begin[j] = static_cast<std::uint32_t>(edges.size());
    if (t == kNone || g.is_nonterminal(t)) {
      fail_position = i;
      return;
    }
    // Scanning (Stolcke 1995, Sec. 4.4): waiting items move over w_i, and predicted
    // productions that start with it begin.
    for (std::uint32_t left = heads_[std::size_t{i} * ncode_ + t]; left != kNone;
         left = items[left].next)
      advance(g, left, kNone, 1.0, 0.0, 1);
    predict_advance(g, i, t, kNone, 1.0, 0.0, 1);
    scan_edge_end[j] = static_cast<std::uint32_t>(edges.size());
    if (items.size() == current_step_begin_) {
      fail_position = i;
      return;
    }
    // Completion, latest origin first: constituents over [k, j) only feed items of origin < k
    // (no ε), so each group is final when it is popped.
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end());
      const std::uint32_t k = heap_.back();
      heap_.pop_back();
      finalize_group(g, k);
    }
    end_step(g, j);
  }
  pos_begin[n + 1] = static_cast<std::uint32_t>(items.size());
  step_cons_begin[n + 1] = static_cast<std::uint32_t>(cons.size());
  step_group_begin[n + 1] = static_cast<std::uint32_t>(groups.size());
  // START over [0, n) lives in the group of origin 0 of the last step, popped last.
  if (!groups.empty() && step_group_begin[n] < groups.size() && groups.back().origin == 0) {
    const Group& grp = groups.back();
    for (std::uint32_t ci = grp.cons_begin; ci < grp.cons_end; ++ci)
      if (cons[ci].nt == g.start()) root = ci;
  }
  if (root == kNone || !(cons[root].inside > 0.0)) {
    root = kNone;
    fail_position = n;
    return;
  }
  ok = true;
}

namespace {
template <class... V>
std::size_t capacity_bytes(const V&... v) {
  return ((v.capacity() * sizeof(typename V::value_type)) + ...);
}
}  // namespace

std::size_t Chart::memory_bytes() const {
  return capacity_bytes(items, pos_begin, cons, step_cons_begin, groups, step_group_begin, edges,
                        scan_edge_begin, scan_edge_end, links, completions, inv_scale, codes) +
         capacity_bytes(outside_item, outside_cons, outside_prime, nt_cons, nt_stamp, prime_stamp,
                        touched, link_mass, leo_value, link_order, link_at, leo_stamp,
                        leo_link_of) +
         capacity_bytes(heads_, pred_, pmass_, leo_memo_, heads_written_, pmass_written_,
                        leo_written_, leo_pending_, table_key_, table_val_, table_stamp_,
                        complete_head_, complete_stamp_, heap_) +
         capacity_bytes(beta_prime_, beta_, vit_prime_, vit_, wait_mass_, count_prime_, count_,
                        best_item_, source_, touched_prime_, touched_, leo_of_, flag_prime_, flag_);
}

void Chart::set_input(const CompiledGrammar& g, std::span<const ir::SymbolId> sequence) {
  codes.resize(sequence.size());
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const std::uint32_t code = g.code_of(sequence[i]);
    codes[i] = (code == kNone || g.is_nonterminal(code)) ? kNone : code;
  }
}

ParseResult Chart::parse(const CompiledGrammar& g, std::span<const ir::SymbolId> sequence,
                         bool with_edges) {
  ParseResult result;
  if (!guarded([&] {
        set_input(g, sequence);
        run(g, codes, with_edges);
      })) {
    result.over_budget = true;
    return result;
  }
  result.ok = ok;
  result.fail_position = fail_position;
  if (!ok) return result;
  // ln p = ln β̃(START, 0, n) + Σ_j ln c_j (the scaled inner probability and the scales).
  const Constituent& top = cons[root];
  result.log_prob = std::log(top.inside) + log_scale;
  result.viterbi_log_prob = top.viterbi;
  result.parse_count = top.count;
  return result;
}

}  // namespace detail

namespace {
std::atomic<std::size_t>& budget_setting() {
  static std::atomic<std::size_t> bytes{default_memory_budget()};
  return bytes;
}
}  // namespace

std::size_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  const auto threads = static_cast<std::size_t>(std::max(1, tbb::info::default_concurrency()));
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 2 / threads;
}

void set_memory_budget(std::size_t bytes) {
  budget_setting().store(bytes);
}

std::size_t memory_budget() {
  return budget_setting().load(std::memory_order_relaxed);
}

std::size_t chart_bytes_estimate(std::size_t nonterminals, std::size_t codes, std::size_t length,
                                 bool leo) {
  const std::size_t words = (nonterminals + 63) / 64;
  // heads_ (4 B per code), pmass_ (8 B per non-terminal), the prediction bitsets, Leo's memo
  // (4 B per non-terminal), and ten per-position arrays of 4-8 bytes.
  const std::size_t per_position = 4 * codes + 8 * nonterminals +
                                   8 * std::max<std::size_t>(words, 1) +
                                   (leo ? 4 * nonterminals : 0) + 64;
  // At least one item of 48 bytes per terminal.
  return (length + 1) * per_position + length * sizeof(detail::Item);
}

ParseWorkspace::ParseWorkspace() : chart_(std::make_unique<detail::Chart>()) {}
ParseWorkspace::~ParseWorkspace() = default;
ParseWorkspace::ParseWorkspace(ParseWorkspace&&) noexcept = default;
ParseWorkspace& ParseWorkspace::operator=(ParseWorkspace&&) noexcept = default;
void ParseWorkspace::set_leo(bool on) {
  chart_->leo = on;
}
std::size_t ParseWorkspace::memory_bytes() const {
  return chart_->memory_bytes();
}

ParseWorkspace& thread_workspace() {
  thread_local ParseWorkspace workspace;
  return workspace;
}

ParseResult parse(const CompiledGrammar& grammar, std::span<const ir::SymbolId> sequence,
                  ParseWorkspace& workspace, const ParseOptions& options) {
  detail::Chart& chart = workspace.chart();
  ParseResult result = chart.parse(grammar, sequence, false);
  if (result.ok && options.tree) result.tree = detail::build_tree(grammar, chart);
  return result;
}

}  // namespace mpg::grammar
