// SPDX-License-Identifier: Apache-2.0
// Re-planning from a moving state (runtime/): the robot runs primitive P at phase z0 with
// position q and velocity v, after executing some primitives of a sequence. The run continues P
// from z0, conditioned on (q, v), and plans the rest of a sentence of the grammar with the
// targets left. docs/runtime.md ("Re-planning from a moving state") has the equations.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "ir/expected.hpp"
#include "runtime/runtime.hpp"

namespace mpg::runtime {

/// The primitive the robot is running and its phase.
struct CurrentPrimitive {
  std::string name;
  double phase = 0.0;  ///< in [0, 1)
};

/// Reads `PRIMITIVE@PHASE` (`--current`, Python's `current=`): a terminal bound to a library
/// primitive, and a phase in [0, 1) (`PRIMITIVE` alone is phase 0).
Expected<CurrentPrimitive> parse_current(std::string_view text, const Executable& exe);

/// Checks the primitives executed before the current one (`--done A,B,…`, Python's `done=`):
/// each a terminal bound to a library primitive. `text` is comma separated.
Expected<std::vector<std::string>> parse_done(std::string_view text, const Executable& exe);
/// The same for a list of names.
Expected<void> check_done(const std::vector<std::string>& names, const Executable& exe);

/// What a re-plan is asked for (`mpgc run --start-velocity --start-acceleration --current
/// --done`, Program.run's `start_velocity`, `start_acceleration`, `current`, `done`).
struct ReplanInput {
  Eigen::VectorXd velocity;       ///< the robot's velocity, units/s, size D (empty: at rest)
  Eigen::VectorXd acceleration;   ///< its acceleration, units/s^2, size D (empty: see below)
  std::string current;            ///< PRIMITIVE@PHASE (empty: none, a new sequence starts)
  std::vector<std::string> done;  ///< the primitives executed before the current one
};

/// Checks `in` (sizes, finite values, the current primitive and the executed ones) and sets it
/// in `settings`. Without a current primitive the plan starts a sentence with the velocity and
/// acceleration given (acceleration 0 when not given); with one, the acceleration is free
/// unless given.
Expected<void> apply_replan(const ReplanInput& in, const Executable& exe, RunSettings& settings);

/// The same request as the command line writes it (empty: not given): `--start-velocity` and
/// `--start-acceleration` as `x1,…,xD`, `--current PRIMITIVE@PHASE`, `--done A,B,…`.
struct ReplanText {
  std::string velocity, acceleration, current, done;
};
/// Reads `text` (points as runtime::parse_point reads them) and applies it as apply_replan.
Expected<void> apply_replan(const ReplanText& text, const Executable& exe, RunSettings& settings);

/// Re-planning in `options` (a current primitive is set): takes the bound `initial` as the
/// robot's position into options.promp.replan_position and binds `initial` to the start of the
/// skipped prefix (the integer 0: how many executed primitives the derivation has passed), and
/// gives every keyword a target list (empty where none is left), since the executed primitives
/// assert their keys. False and `error` when the program has no `initial` or the settings are
/// invalid.
bool prepare_replan(const Executable& exe, RunOptions& options, std::string& error);

/// Per target key of exe.target_bounds (and the total, last) and per k = 0 … |done|: the
/// terminals with that keyword among done[k…] (the executed primitives a derivation has still
/// to pass, which take no target).
std::vector<std::vector<std::int64_t>> done_keyword_counts(const Executable& exe,
                                                           const std::vector<std::string>& done);

/// True when a re-planning derivation placed the current primitive (some terminal started).
bool replan_placed(const TreeNode& tree);

}  // namespace mpg::runtime
