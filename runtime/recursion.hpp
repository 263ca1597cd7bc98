// SPDX-License-Identifier: Apache-2.0
// Search bounds and static checks of a lowered program (runtime/): the inside mass and Viterbi
// probability of every symbol, cycles from which no derivation can finish, and point literals
// against the library's DOF count. Used by runtime::lower.
#pragma once

#include "ir/diagnostics.hpp"
#include "runtime/executable.hpp"

namespace mpg::runtime {

/// Fills Executable::log_inside and log_viterbi and every Code's rest_inside and rest_viterbi
/// (the bounds of the best-first search, docs/runtime.md).
void compute_search_bounds(Executable& exe);

/// Reports once per cycle, with its productions, every cycle of non-terminals reachable from
/// the start from which no derivation can ever finish (ln Z = -inf: each production evaluates a
/// symbol of the cycle again). A recursion with a way out (`A -> x A | x`, `A -> A x | x`) is
/// never reported. Error or warning (-Wendless-recursion). Needs compute_search_bounds first.
void report_endless_recursion(const Executable& exe, Diagnostics& diagnostics, bool as_error);

/// Reports every `point(…)` literal of the program whose size is not the library's DOF count.
void check_point_literals(const ir::Program& program, const Executable& exe,
                          Diagnostics& diagnostics);

}  // namespace mpg::runtime
