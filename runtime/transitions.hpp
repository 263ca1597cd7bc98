// SPDX-License-Identifier: Apache-2.0
// Executed plan of a run (runtime/): once the search has chosen the sequence, every primitive is
// conditioned on the previous one's end position, velocity and acceleration (through the
// derivative basis), undriven DOFs held at rest on both sides, and time-scaled by its speed.
// The equations are in docs/runtime.md ("Velocity-continuous transitions").
#pragma once

#include <string>

#include "runtime/builtins.hpp"
#include "runtime/state.hpp"

namespace mpg::runtime {

/// Replaces `tree` by a copy whose terminals run the executed primitives: for primitive k with
/// duration T_k = T / speed_k (s), driven DOFs d and its predecessor's end velocity v and
/// acceleration a (units/s, units/s^2; the start state's for k = 0, zero on DOFs the predecessor
/// holds), the shaped primitive conditioned (sigma_y each) at phase 0 on the start position,
/// on dy/dz = v T_k and d^2y/dz^2 = a T_k^2, at phase 1 on the goal and, on the DOFs that
/// primitive k + 1 does not drive (all for the last), on zero velocity and acceleration.
/// Appends a "transition_velocity" conditioning with the distance of v, in sigma, from the
/// primitive's velocity distribution at phase 0 (Eq. 6). Returns false with `error` when that
/// distance exceeds settings.n_std (the velocity is unreachable) or a conditioning fails.
bool execute_plan(const Executable& exe, TreePtr& tree, const PrompSettings& settings,
                  std::string& error);

/// A copy of an executed plan with every primitive's duration divided by `factor` (> 0): the
/// same path, v scaled by factor, a by factor^2 (what execute_plan gives with speed * factor,
/// up to rounding, since it conditions in phase units).
TreePtr scale_plan(const TreeNode& tree, double factor);

/// The speed factor of the primitive named `name` under `settings` (speed times its
/// per-primitive factor, if any).
double primitive_speed(const PrompSettings& settings, const std::string& name);

}  // namespace mpg::runtime
