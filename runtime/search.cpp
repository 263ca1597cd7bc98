// SPDX-License-Identifier: Apache-2.0
// The derivation search of a run (runtime/runtime.hpp): best-first over partial derivations,
// each a chain of production activations whose statements have run up to the Eval point of the
// next non-terminal. A sample run orders them by top-down Gumbel perturbation (the first
// complete derivation is a draw from the satisfying derivations in proportion to their
// probability); --best orders them by A* with Viterbi bounds (the first is the most probable).
// Complete within the budgets, lazy, and iterative (no recursion per level).
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "runtime/interpreter.hpp"
#include "runtime/replan.hpp"
#include "runtime/stack.hpp"
#include "runtime/targets.hpp"
#include "runtime/transitions.hpp"
#include "util/mix.hpp"

namespace mpg::runtime {

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();

/// One activation of a production inside a partial derivation: its frame and the index of its
/// next top-level statement. A caller waits at the Eval point of the callee's symbol
/// (`code.top[ip]`); callers are shared by the partial derivations that branch below them and
/// are never changed once shared (a caller is copied when a callee returns into it, or taken
/// over when nothing else holds it).
struct Activation {
  Activation() = default;
  Activation(const Activation&) = default;
  Activation& operator=(const Activation&) = delete;
  /// Releases the caller chain without recursion (chains are as deep as the depth budget).
  ~Activation() {
    std::shared_ptr<Activation> next = std::move(caller);
    while (next && next.use_count() == 1) {
      std::shared_ptr<Activation> after = std::move(next->caller);
      next.reset();
      next = std::move(after);
    }
  }
  std::uint32_t code = 0;
  std::uint32_t ip = 0;
  int depth = 0;
  /// The bound of the non-terminals that the callers evaluate after this activation returns:
  /// sum of ln Z (sample) or ln V (best), nats.
  double outer = 0.0;
  /// Per target key (Executable::target_bounds), the fewest and the most terminals with that
  /// keyword that the callers evaluate after this activation returns (empty without bounds).
  std::vector<std::int64_t> outer_min, outer_max;
  Frame frame;
  std::shared_ptr<Activation> caller;
};

/// A partial derivation in the queue: `code` is to start below `caller`'s Eval point.
struct Open {
  double key = 0.0;         ///< priority: G (sample) or ln p + bound (best), nats
  double log_p = 0.0;       ///< sum of ln rho of the productions chosen so far, nats
  std::uint64_t node = 0;   ///< identity of the path of choices (seeds its children's noise)
  std::uint64_t order = 0;  ///< insertion count: equal keys leave in insertion order
  std::shared_ptr<Activation> caller;
  std::uint32_t code = 0;
};

/// Larger key first; equal keys in insertion order.
bool later(const Open& a, const Open& b) {
  return a.key < b.key || (a.key == b.key && a.order > b.order);
}

/// A standard Gumbel variate from the 64-bit hash `h`.
double gumbel(std::uint64_t h) {
  const double u = (static_cast<double>(mix64(h) >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
  return -std::log(-std::log(u));
}

/// ln(1 - e^x) for x <= 0, accurate near 0 and for very negative x.
double log1mexp(double x) {
  return x > -0.6931471805599453 ? std::log(-std::expm1(x)) : std::log1p(-std::exp(x));
}

/// A Gumbel `g` with location phi, conditioned on the maximum of its siblings (`z`, the largest
/// unconditioned one) being the parent's value `t`: -ln(e^-t - e^-z + e^-g), computed stably
/// (Kool, van Hoof and Welling 2019, "Stochastic beams and where to find them", App. B.3).
double truncated_gumbel(double t, double g, double z) {
  const double v = t - g + log1mexp(g - z);
  return t - std::max(0.0, v) - std::log1p(std::exp(-std::abs(v)));
}

/// What the search found: the completed start block, or nothing (every partial failed).
struct Found {
  std::shared_ptr<Activation> start;
  double log_p = 0.0;
};

class Search {
 public:
  Search(const Executable& exe, Interpreter& in, State& st, const RunOptions& opts)
      : exe_(exe), in_(in), st_(st), best_(opts.best), replan_(!opts.promp.current.empty()) {
    if (replan_) done_counts_ = done_keyword_counts(exe, opts.promp.done);
  }

  /// Runs the search to the first complete derivation; throws EvalError at a budget.
  Found run() {
    const Code& start = exe_.codes[exe_.start_code];
    current_ = std::make_shared<Activation>();
    current_->code = exe_.start_code;
    current_->frame = in_.make_frame(start, nullptr);
    current_->outer_min.assign(exe_.target_bounds.min.size(), 0);
    current_->outer_max.assign(exe_.target_bounds.min.size(), 0);
    const double phi = rest(start, 0);
    if (phi == kNever) return {};
    log_p_ = 0.0;
    node_ = mix64(st_.seed ^ 0x243f6a8885a308d3ULL);
    key_ = best_ ? phi : phi + gumbel(node_);
    in_.step(start.range);
    while (true) {
      if (advance()) return {std::move(current_), log_p_};
      if (queue_.empty()) return {};
      std::pop_heap(queue_.begin(), queue_.end(), later);
      Open next = std::move(queue_.back());
      queue_.pop_back();
      begin(next);
    }
  }

  /// The Eval points that the current activation and its callers wait at, outermost first.
  [[nodiscard]] std::vector<std::pair<SourceRange, std::string>> trace() const {
    return trace(current_ ? current_->caller.get() : nullptr);
  }

  std::uint64_t cut = 0;       ///< partial derivations dropped at the depth budget
  std::string first_cut;       ///< the cycle that the first of them repeated, or ""
  std::uint64_t expanded = 0;  ///< partial derivations taken from the queue

 private:
  /// The Eval points that `a` and its callers wait at, outermost first.
  [[nodiscard]] std::vector<std::pair<SourceRange, std::string>> trace(const Activation* a) const {
    std::vector<std::pair<SourceRange, std::string>> out;
    for (; a; a = a->caller.get()) {
      const Code& c = exe_.codes[a->code];
      const Instr& in = exe_.instrs[c.top[a->ip]];
      out.emplace_back(in.range, exe_.symbols[c.occurrences[in.index]].name);
    }
    std::reverse(out.begin(), out.end());
    return out;
  }

  [[nodiscard]] double rest(const Code& c, std::size_t ip) const {
    return best_ ? c.rest_viterbi[ip] : c.rest_inside[ip];
  }

  /// Makes `o` the current partial derivation: a fresh activation of its production.
  void begin(Open& o) {
    ++expanded;
    const Activation& caller = *o.caller;
    const Code& cc = exe_.codes[caller.code];
    const Instr& at = exe_.instrs[cc.top[caller.ip]];
    const Code& c = exe_.codes[o.code];
    auto act = std::make_shared<Activation>();
    act->code = o.code;
    act->depth = caller.depth + 1;
    act->outer = caller.outer + rest(cc, caller.ip + 1);
    const TargetBounds& tb = exe_.target_bounds;
    for (std::size_t q = 0; q < tb.min.size(); ++q) {
      act->outer_min.push_back(caller.outer_min[q] + tb.rest_min[q][caller.code][caller.ip + 1]);
      act->outer_max.push_back(
          std::min(TargetBounds::kUnbounded,
                   caller.outer_max[q] + tb.rest_max[q][caller.code][caller.ip + 1]));
    }
    act->frame = in_.make_frame(c, caller.frame.slots.data() + cc.offset[at.index]);
    act->caller = std::move(o.caller);
    current_ = std::move(act);
    log_p_ = o.log_p;
    key_ = o.key;
    node_ = o.node;
    in_.step(c.range);
    in_.log_event("enter", exe_.symbols[c.lhs].name, c, current_->depth, nullptr);
  }

  /// Runs the current partial derivation until it completes (true), fails or branches at the
  /// Eval point of a non-terminal (false; its children are queued).
  bool advance() {
    while (true) {
      Activation& a = *current_;
      const Code& c = exe_.codes[a.code];
      if (a.ip == c.top.size()) {
        if (c.lhs != ir::kNoSymbol)
          in_.log_event("producible", exe_.symbols[c.lhs].name, c, a.depth, &a.frame);
        // Re-planning: a sentence that never reached the current primitive does not count.
        if (!a.caller) return !replan_ || replan_placed(*a.frame.children[1]);
        ResultSet rs = in_.result_of(a.code, a.frame);
        std::shared_ptr<Activation> up = a.caller.use_count() == 1
                                             ? std::move(a.caller)
                                             : std::make_shared<Activation>(*a.caller);
        const Code& uc = exe_.codes[up->code];
        in_.apply(uc, up->frame, exe_.instrs[uc.top[up->ip]].index, rs);
        ++up->ip;
        current_ = std::move(up);
        continue;
      }
      const Instr& in = exe_.instrs[c.top[a.ip]];
      if (in.op == InstrOp::Eval && !exe_.symbols[c.occurrences[in.index]].terminal) {
        in_.step(in.range);
        if (expand(in)) continue;
        return false;
      }
      if (!in_.exec_or_fail(c, a.code, in, a.frame, nullptr)) {
        if (c.lhs != ir::kNoSymbol)
          in_.log_event("unproducible", exe_.symbols[c.lhs].name, c, a.depth, nullptr);
        return false;
      }
      ++a.ip;
    }
  }

  /// Branches the current partial derivation over the productions of the non-terminal it
  /// evaluates at `in`. Queues every child but the best one; true when the best one beats the
  /// queue and has become the current partial derivation.
  bool expand(const Instr& in) {
    const Activation& a = *current_;
    const Code& c = exe_.codes[a.code];
    const SymbolInfo& info = exe_.symbols[c.occurrences[in.index]];
    if (a.depth + 1 > st_.limits.max_depth) {
      if (cut++ == 0) first_cut = cycle_text(trace(current_.get()));
      return false;
    }
    const double outer = a.outer + rest(c, a.ip + 1);
    children_.clear();
    double z = kNever;
    for (std::size_t i = 0; i < info.productions.size(); ++i) {
      const Code& p = exe_.codes[info.productions[i]];
      if (!can_hand_over(a, c, in, info.productions[i])) continue;
      Open o;
      o.log_p = log_p_ + p.log_prob;
      o.key = o.log_p + rest(p, 0) + outer;  // phi: ln of the mass (sample) or bound (best)
      if (o.key == kNever) continue;
      o.node = mix64(node_ ^ (0x9e3779b97f4a7c15ULL * (i + 1)));
      o.code = info.productions[i];
      if (!best_) {
        o.key += gumbel(o.node);
        z = std::max(z, o.key);
      }
      children_.push_back(std::move(o));
    }
    if (children_.empty()) return false;
    std::shared_ptr<Activation> caller = std::move(current_);
    std::size_t top = 0;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      Open& o = children_[i];
      if (!best_) o.key = truncated_gumbel(key_, o.key, z);
      o.caller = caller;
      if (o.key > children_[top].key) top = i;
    }
    for (std::size_t i = 0; i < children_.size(); ++i)
      if (i != top) push(std::move(children_[i]));
    Open& first = children_[top];
    if (!queue_.empty() && !later(queue_.front(), first)) {
      push(std::move(first));
      return false;
    }
    begin(first);
    return true;
  }

  /// False when production `cid` of the symbol that `a` evaluates at `in` cannot hand over
  /// exactly the targets left: for some key, the derivation would contain fewer or more
  /// terminals with that keyword than targets of that key are left (each such terminal
  /// traverses one target or fails, and the start block requires all to be traversed).
  [[nodiscard]] bool can_hand_over(const Activation& a, const Code& c, const Instr& in,
                                   std::uint32_t cid) const {
    const TargetBounds& tb = exe_.target_bounds;
    const int slot = exe_.symbols[c.occurrences[in.index]].targets_slot;
    if (tb.keys.empty() || slot < 0) return true;
    const Value& left = a.frame.slots[c.offset[in.index] + static_cast<std::uint32_t>(slot)];
    // Re-planning: the executed primitives still to pass (the integer transition) take none.
    std::size_t passed = SIZE_MAX;
    if (const int ts = exe_.symbols[c.occurrences[in.index]].transition_slot; replan_ && ts >= 0)
      if (const Value& t = a.frame.slots[c.offset[in.index] + static_cast<std::uint32_t>(ts)];
          t.kind == Value::Kind::Int)
        passed = static_cast<std::size_t>(std::max<std::int64_t>(t.integer, 0));
    std::size_t known = 0;
    std::int64_t total = 0;
    for (std::size_t q = 0; q < tb.min.size(); ++q) {
      const Value* points = q < tb.keys.size() ? left.find(tb.keys[q]) : nullptr;
      const auto listed = static_cast<std::int64_t>(points ? points->list.size() : 0);
      const std::int64_t n = q < tb.keys.size() ? listed : total;
      known += points ? 1 : 0;
      total += n;
      const std::int64_t lo =
          tb.rest_min[q][cid][0] + tb.rest_min[q][a.code][a.ip + 1] + a.outer_min[q];
      const std::int64_t hi = tb.rest_max[q][cid][0] + tb.rest_max[q][a.code][a.ip + 1] +
                              a.outer_max[q];  // at most 3 kUnbounded: no overflow
      const std::int64_t skip =
          passed < SIZE_MAX ? done_counts_[q][std::min(passed, done_counts_[q].size() - 1)] : 0;
      if (n < lo - skip || n > hi - skip) return false;
    }
    // Keys that no terminal has: only their empty lists can be handed over.
    if (known < left.map.size())
      for (const auto& [key, points] : left.map)
        if (!points.list.empty() && !std::binary_search(tb.keys.begin(), tb.keys.end(), key))
          return false;
    return true;
  }

  void push(Open&& o) {
    o.order = order_++;
    queue_.push_back(std::move(o));
    std::push_heap(queue_.begin(), queue_.end(), later);
    if (queue_.size() > st_.limits.max_open)
      throw EvalError{fmt::format("the search's budget of {} open partial derivations is "
                                  "exhausted before a derivation satisfied every assert (raise "
                                  "--max-open, or bound the recursion with an assert)",
                                  st_.limits.max_open),
                      {}};
  }

  const Executable& exe_;
  Interpreter& in_;
  State& st_;
  const bool best_;
  const bool replan_;  ///< a current primitive is given (runtime/replan.hpp)
  /// Re-planning: [key][k], the keyword terminals among the executed primitives from k on.
  std::vector<std::vector<std::int64_t>> done_counts_;
  std::vector<Open> queue_;  ///< a heap under `later`
  std::vector<Open> children_;
  std::uint64_t order_ = 0;
  // The current partial derivation.
  std::shared_ptr<Activation> current_;
  double log_p_ = 0.0, key_ = 0.0;
  std::uint64_t node_ = 0;
};

/// The run's State from its options.
State make_state(const RunOptions& opts, bool explain) {
  State st;
  st.seed = opts.seed;
  st.limits = opts.limits;
  st.memoise = opts.memoise;
  st.explain = explain;
  st.log = explain ? nullptr : opts.log;
  return st;
}

/// The error of a search that ended without a derivation but dropped some at the depth budget.
std::string depth_cut_message(const Search& s, int max_depth) {
  return fmt::format(
      "no derivation satisfied every assert within the depth budget of {}: {} partial "
      "derivation{} reached it and {} dropped{}; raise --max-depth, or bound the recursion "
      "with an assert",
      max_depth, s.cut, s.cut == 1 ? "" : "s", s.cut == 1 ? "was" : "were", s.first_cut);
}

/// The search for one seed: the tree, or unsatisfiable, or a run error.
RunResult search_once(const Executable& exe, const RunOptions& opts) {
  RunResult result;
  State st = make_state(opts, false);
  Interpreter in(exe, st, opts);
  std::string error;
  if (!in.bind_params(error)) {
    result.error = RunError{error, {}, {}};
    return result;
  }
  Search search(exe, in, st, opts);
  try {
    Found found = search.run();
    result.ok = found.start != nullptr;
    if (result.ok) {
      result.tree = found.start->frame.children[1];
      result.log_probability = found.log_p;
      std::string plan_error;
      if (!execute_plan(exe, result.tree, opts.promp, plan_error)) {
        result.ok = false;
        result.tree = nullptr;
        result.error = RunError{std::move(plan_error), {}, {}};
      }
    } else if (search.cut > 0) {
      result.error = RunError{depth_cut_message(search, st.limits.max_depth), {}, {}};
    }
  } catch (const EvalError& e) {
    result.error = RunError{e.message, e.range, search.trace()};
  }
  result.steps = st.steps;
  result.expanded = search.expanded;
  return result;
}

/// Why no sequence satisfies the targets: every production evaluated recursively from the
/// start, each failure recorded (interpreter.cpp).
RunResult explain_once(const Executable& exe, const RunOptions& opts, std::size_t stack_budget) {
  RunResult result;
  char base = 0;
  State st = make_state(opts, true);
  Interpreter in(exe, st, opts);
  in.stack_base_ = reinterpret_cast<std::uintptr_t>(&base);
  in.stack_budget_ = stack_budget;
  std::string error;
  if (!in.bind_params(error)) {
    result.error = RunError{error, {}, {}};
    return result;
  }
  const Code& start = exe.codes[exe.start_code];
  try {
    Frame f = in.make_frame(start, nullptr);
    std::vector<Failure> failures;
    in.run_code(start, exe.start_code, f, 0x243f6a8885a308d3ULL, 0, &failures);
    result.explanation = std::make_shared<Explanation>();
    result.explanation->failures = std::move(failures);
    if (in.leftover_ != SIZE_MAX)
      result.explanation->notes.push_back(
          fmt::format("the closest sequence left {} target{} or via point{} over", in.leftover_,
                      in.leftover_ == 1 ? "" : "s", in.leftover_ == 1 ? "" : "s"));
  } catch (const EvalError& e) {
    result.error = RunError{e.message, e.range, in.trace_};
  }
  return result;
}

}  // namespace

std::size_t evaluation_stack_bytes(int max_depth) {
  return kStackReserve + static_cast<std::size_t>(std::max(max_depth, 0)) * kStackPerLevel;
}

RunResult run(const Executable& exe, const RunOptions& given) {
  RunResult r;
  RunOptions replanned;
  if (!given.promp.current.empty() || !given.promp.done.empty()) {
    replanned = given;
    std::string error;
    if (!prepare_replan(exe, replanned, error)) {
      r.error = RunError{std::move(error), {}, {}};
      return r;
    }
  }
  const RunOptions& options = given.promp.current.empty() ? given : replanned;
  if (options.limits.max_depth < 0 || options.limits.max_depth > Limits::kMaxDepth) {
    r.error = RunError{fmt::format("the depth budget {} is outside [0, {}], the documented "
                                   "maximum",
                                   options.limits.max_depth, Limits::kMaxDepth),
                       {},
                       {}};
    return r;
  }
  // Under the targets contract, counts that no sequence can meet need no search.
  if (!exe.target_bounds.keys.empty()) {
    if (std::vector<std::string> conflicts = target_count_conflicts(exe, options);
        !conflicts.empty()) {
      if (options.explain) {
        r.explanation = std::make_shared<Explanation>();
        r.explanation->notes = std::move(conflicts);
        r.explanation->before_search = true;
      }
      return r;
    }
  }
  r = search_once(exe, options);
  if (r.ok || r.error || !options.explain) return r;
  // The explanation evaluates recursively, once per nested non-terminal, so it runs on a
  // thread whose stack is sized for the depth budget, and stops cleanly before that runs out.
  std::size_t bytes = evaluation_stack_bytes(options.limits.max_depth);
  std::size_t budget = bytes - kStackReserve / 2;
  bool started = run_on_stack(bytes, [&] {
    RunResult why = explain_once(exe, options, budget);
    // The search has proved that no derivation exists; an explanation that stops at a budget
    // (it evaluates every production, without the search's pruning) says so in a note.
    r.explanation = why.explanation ? std::move(why.explanation) : std::make_shared<Explanation>();
    if (why.error)
      r.explanation->notes.push_back("the explanation of every alternative stopped early: " +
                                     why.error->message);
    add_target_notes(exe, options, *r.explanation);
  });
  if (!started)
    r.error = RunError{fmt::format("cannot start an evaluation thread with a {} MiB stack for the "
                                   "depth budget {} (lower --max-depth)",
                                   bytes >> 20, options.limits.max_depth),
                       {},
                       {}};
  return r;
}

std::vector<const TreeNode*> leaves(const TreeNode& tree) {
  std::vector<const TreeNode*> out;
  std::vector<const TreeNode*> stack{&tree};
  while (!stack.empty()) {
    const TreeNode* n = stack.back();
    stack.pop_back();
    if (n->code < 0) {
      out.push_back(n);
      continue;
    }
    for (auto it = n->children.rbegin(); it != n->children.rend(); ++it)
      if (*it) stack.push_back(it->get());
  }
  return out;
}

}  // namespace mpg::runtime
