// SPDX-License-Identifier: Apache-2.0
// The mutable side of a run (runtime/): per-terminal-occurrence ProMP conditioning, frames,
// result sets and parse-tree nodes, and runtime::State with the memo table, counters and log.
// The Executable stays immutable; every run owns one State (runs in parallel own one each).
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "runtime/executable.hpp"
#include "runtime/promp/promp.hpp"

namespace mpg::runtime {

/// One conditioning applied to a terminal occurrence's primitive.
struct Conditioning {
  std::string label;      ///< "transition", a target key ("stone"), or "viapoints"
  double phase = 0.0;     ///< z in [0, 1]
  Eigen::VectorXd point;  ///< the full D-dimensional point (only `dofs` of it were used)
  double distance = 0.0;  ///< max over the DOFs of |y - mean| / sigma before conditioning

  /// A target or via point it traversed: not its transition point, its kept goal or the
  /// velocity it starts with ("transition_velocity", units/s).
  [[nodiscard]] bool is_traversed() const {
    return label != "transition" && label != "goal" && label != "transition_velocity";
  }
};

/// The primitive of one terminal occurrence as conditioned so far. Copy-on-write: conditioning
/// replaces a pointer with a new object, so frame snapshots share unchanged primitives.
struct TerminalState {
  /// Conditioned on the via points and targets traversed so far, not on the start: what
  /// reachable() and traverse() check against. Null: the library primitive as it is.
  std::shared_ptr<const promp::ProMP> shaped;
  /// `shaped` conditioned on the start as well: what runs. Set when the terminal is evaluated.
  std::shared_ptr<const promp::ProMP> promp;
  Eigen::VectorXd start;  ///< the transition point it starts from (once started)
  std::vector<Conditioning> conditionings;
  bool started = false;  ///< its start has been conditioned on a transition point
  /// The phase it starts at: 0, or the current primitive's phase when re-planning
  /// (runtime/replan.hpp), which it continues from there to 1.
  double phase0 = 0.0;
  /// Re-planning: its index among the primitives executed before the current one (it is not
  /// part of the plan); -1 otherwise.
  int skipped = -1;
};

struct TreeNode;
using TreePtr = std::shared_ptr<const TreeNode>;

/// A node of the parse tree: a non-terminal with its chosen production, or a terminal with its
/// final conditioning and endpoint.
struct TreeNode {
  TreeNode() = default;
  TreeNode(const TreeNode&) = default;
  TreeNode& operator=(const TreeNode&) = default;
  /// Releases the subtree without recursion (trees are as deep as the depth budget).
  ~TreeNode();
  ir::SymbolId symbol = ir::kNoSymbol;
  int code = -1;  ///< Code id of the chosen production (-1 for terminals)
  std::vector<TreePtr> children;
  TerminalState terminal;         ///< terminals only
  std::vector<Value> attributes;  ///< the symbol's attribute values when it was evaluated
};

/// What one producible production returns: the left-hand side's attribute values (synthesized
/// and threaded ones are what the parent reads) and its subtree.
struct ResultSet {
  std::vector<Value> lhs;
  TreePtr tree;
};

/// The activation of one production: attribute slots, locals, terminal states, subtrees.
struct Frame {
  std::vector<Value> slots;
  std::vector<Value> locals;
  std::vector<TerminalState> terminals;  ///< by occurrence (unused for non-terminals)
  std::vector<TreePtr> children;         ///< by occurrence, once evaluated
};

/// One failed alternative, for the exit-3 explanation.
struct Failure;
/// The evaluation of one non-terminal in explain mode: why each production failed.
struct Explanation {
  Explanation() = default;
  Explanation(const Explanation&) = delete;
  Explanation& operator=(const Explanation&) = delete;
  /// Releases the child explanations without recursion.
  ~Explanation();
  ir::SymbolId symbol = ir::kNoSymbol;
  std::vector<Failure> failures;  ///< one per unproducible production (at most a few each)
  /// Whole-run findings printed before the failures (targets the grammar cannot hand over,
  /// the closest attempt).
  std::vector<std::string> notes;
  /// The notes are a proof found before any search (the targets' counts cannot be met under
  /// the targets contract, docs/runtime.md), and there are no failures.
  bool before_search = false;
};
struct Failure {
  std::uint32_t code = 0;  ///< the production
  SourceRange range;       ///< the failed assert (or the Eval point of an unproducible child)
  std::string message;     ///< "assert reachable(…) failed: …"
  std::shared_ptr<Explanation> child;  ///< why the child was unproducible, if that was the cause
};

/// Budgets and numeric settings of a run.
struct Limits {
  /// The largest depth budget a run accepts (docs/runtime.md): each level needs stack, and the
  /// run's thread is given kStackPerLevel bytes per level (runtime/stack.hpp).
  static constexpr int kMaxDepth = 20000;
  int max_depth = 200;                  ///< nested non-terminal evaluations, at most kMaxDepth
  std::uint64_t max_steps = 5'000'000;  ///< statements and production starts
  /// Partial derivations waiting in the search's queue at once (each holds a frame or shares
  /// one: about 1 KiB apiece for the examples).
  std::uint64_t max_open = 1'000'000;
};

/// Numeric settings of the ProMP builtins.
struct PrompSettings {
  double n_std = 2.0;     ///< reachability radius in standard deviations (paper: 2 sigma)
  double sigma_y = 1e-6;  ///< std. dev. of every conditioning observation, joint units
  int n_phases = 101;     ///< phases scanned by traverse for the best phase (0, 0.01, …, 1)
  /// Pinning the start keeps the goal: a started primitive is also conditioned at phase 1 on
  /// the end of its target-shaped mean, so where it started does not move where it ends.
  /// false: the end follows the start through Sigma_w's start/end covariance (--free-end).
  bool pin_end = true;
  /// Velocity- and acceleration-continuous transitions (runtime/transitions.hpp). false: the
  /// primitives as the search conditioned them, joined in position only.
  bool smooth = true;
  /// A transition velocity farther than this from the primitive's start velocity distribution
  /// (Eq. 6, in standard deviations) stops the run; infinity: it is only reported.
  double velocity_n_std = std::numeric_limits<double>::infinity();
  double speed = 1.0;  ///< phase-rate factor of every primitive: duration / speed (> 0)
  /// Per-primitive phase-rate factors by primitive name, applied on top of `speed`.
  std::vector<std::pair<std::string, double>> speeds;
  Eigen::VectorXd start_velocity;      ///< the robot's velocity at the start, units/s; empty: 0
  Eigen::VectorXd start_acceleration;  ///< its acceleration, units/s^2; empty: 0
  /// Re-planning from a moving state (runtime/replan.hpp): the primitive the robot is running
  /// (empty: none; the plan starts a new sequence), the phase it is at, in [0, 1), and the
  /// primitives of the sequence it executed before it, in order.
  std::string current;
  double current_phase = 0.0;
  std::vector<std::string> done;
  /// The radius, in standard deviations of the current primitive's position distribution at
  /// its phase (Eq. 5), within which the robot's position counts as reachable when
  /// re-planning. Wider than n_std: the executed plan itself leaves the library primitive's
  /// band (velocity-continuous transitions bend it; docs/runtime.md, "Re-planning").
  double current_n_std = 20.0;
  /// Set by runtime::run when re-planning: the robot's position (the bound `initial`), units.
  Eigen::VectorXd replan_position;
};

/// The mutable state of one run: RNG seed, memo table, counters, log sink, explain switch.
struct State {
  std::uint64_t seed = 0;
  Limits limits;
  std::uint64_t steps = 0;
  bool memoise = true;
  bool explain = false;
  std::string* log = nullptr;  ///< JSON lines are appended when set
  std::unordered_map<std::string, std::vector<ResultSet>> memo;
};

}  // namespace mpg::runtime

namespace mpg::runtime {

/// A run-time error inside an expression or builtin (wrong index, missing key, missing
/// library, budget exceeded). Carries the position of the failing node when known.
struct EvalError {
  std::string message;
  SourceRange range;
  /// A value error of one alternative (an index out of range, a missing key, a division or
  /// modulo by zero, an integer overflow): it fails that alternative as a false assert would,
  /// unless the run is strict (RunOptions::strict). Other errors stop the run.
  bool fails_alternative = false;
};

}  // namespace mpg::runtime
