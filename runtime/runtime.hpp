// SPDX-License-Identifier: Apache-2.0
// The runtime's entry point (runtime/): runs a lowered program for one seed with the evaluation
// semantics of docs/language.md ("Evaluation semantics") and returns the parse tree, or the
// explanation of why no sequence satisfies the targets. ir::lower -> runtime::lower -> run.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ir/source.hpp"
#include "runtime/executable.hpp"
#include "runtime/state.hpp"
#include "runtime/value.hpp"

namespace mpg::runtime {

/// How to run.
struct RunOptions {
  std::uint64_t seed = 0;
  /// One entry per start parameter (Executable::param_names); nullopt takes the default.
  std::vector<std::optional<Value>> params;
  Limits limits;
  PrompSettings promp;  ///< reachability radius, conditioning sigma_y, phases scanned
  /// The most probable satisfying derivation (A* with Viterbi bounds; the seed plays no part),
  /// instead of a sample from the satisfying derivations (docs/runtime.md).
  bool best = false;
  bool memoise = true;  ///< the explanation's memo of (position, symbol, incoming values)
  /// A value error in an alternative (index out of range, missing key, division by zero,
  /// integer overflow) stops the run instead of failing that alternative.
  bool strict = false;
  /// When the start is unproducible, run again recording why every alternative failed.
  bool explain = true;
  std::string* log = nullptr;              ///< JSON lines of every evaluation step (--log)
  const SourceManager* sources = nullptr;  ///< for source text and positions in logs
};

/// The settings of runs that `mpgc run` (its flags) and the Python module (`Program.run`'s
/// arguments) share, with the same defaults; options() makes the RunOptions of one run.
struct RunSettings {
  double dt = 0.01;                              ///< trajectory sample period, s
  double n_std = PrompSettings{}.n_std;          ///< reachability radius in standard deviations
  bool free_end = false;                         ///< the end follows the start (pin_end off)
  int max_depth = Limits{}.max_depth;            ///< nested non-terminal evaluations
  std::uint64_t max_steps = Limits{}.max_steps;  ///< statements and production starts
  std::uint64_t max_open = Limits{}.max_open;    ///< open partial derivations of the search
  bool best = false;                             ///< the most probable satisfying derivation
  bool strict = false;                           ///< value errors stop the run
  /// Phase-rate factor of every primitive (--speed F) and per primitive (--speed NAME=F).
  double speed = 1.0;
  std::vector<std::pair<std::string, double>> speeds;
  Eigen::VectorXd start_velocity;      ///< the robot's velocity at the start, units/s (empty: 0)
  Eigen::VectorXd start_acceleration;  ///< its acceleration, units/s^2 (empty: 0, or free on
                                       ///< a current primitive)
  /// Re-planning (runtime/replan.hpp): the primitive running at the start state (empty: none),
  /// its phase in [0, 1) and the primitives executed before it.
  std::string current;
  double current_phase = 0.0;
  std::vector<std::string> done;

  /// The options of a run with `seed` and the bound start parameters (one per
  /// Executable::param_names; nullopt takes the default).
  [[nodiscard]] RunOptions options(std::uint64_t seed, std::vector<std::optional<Value>> params,
                                   const SourceManager* sources) const {
    RunOptions ro;
    ro.seed = seed;
    ro.params = std::move(params);
    ro.limits.max_depth = max_depth;
    ro.limits.max_steps = max_steps;
    ro.limits.max_open = max_open;
    ro.best = best;
    ro.strict = strict;
    ro.promp.n_std = n_std;
    ro.promp.pin_end = !free_end;
    ro.promp.speed = speed;
    ro.promp.speeds = speeds;
    ro.promp.start_velocity = start_velocity;
    ro.promp.start_acceleration = start_acceleration;
    ro.promp.current = current;
    ro.promp.current_phase = current_phase;
    ro.promp.done = done;
    ro.sources = sources;
    return ro;
  }
};

/// An error that stopped the run (not unsatisfiability): message and the stack of evaluation
/// points (innermost last) that led there.
struct RunError {
  std::string message;
  SourceRange range;
  std::vector<std::pair<SourceRange, std::string>> trace;
};

/// The outcome of one run.
struct RunResult {
  bool ok = false;                           ///< a sequence satisfies the targets
  TreePtr tree;                              ///< the start symbol's parse tree (ok only)
  std::shared_ptr<Explanation> explanation;  ///< why not (!ok, no error, explain on)
  std::optional<RunError> error;
  std::uint64_t steps = 0;
  double log_probability = 0.0;  ///< ln of the found derivation's probability (ok only), nats
  std::uint64_t expanded = 0;    ///< partial derivations the search took from its queue
};

/// Runs the program once. Never throws for bad input; errors come back in RunResult::error.
RunResult run(const Executable& exe, const RunOptions& options);

/// The terminals of a tree, left to right: the produced sequence.
std::vector<const TreeNode*> leaves(const TreeNode& tree);

}  // namespace mpg::runtime
