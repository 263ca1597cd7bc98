// SPDX-License-Identifier: Apache-2.0
// Running evaluation on a stack of known size (runtime/): the interpreter recurses once per
// nested non-terminal, so runtime::run gives each run a thread whose stack fits its depth budget.
#pragma once

#include <cstddef>
#include <functional>

namespace mpg::runtime {

/// Stack bytes reserved per level of the depth budget (evaluate -> run_code -> evaluate, with
/// the frames of exec and the builtins it calls). Sanitizers make frames several times larger.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr std::size_t kStackPerLevel = std::size_t{64} * 1024;
#else
inline constexpr std::size_t kStackPerLevel = std::size_t{8} * 1024;
#endif
/// Stack bytes beyond the levels: the run's setup, expression evaluation and ProMP algebra.
inline constexpr std::size_t kStackReserve = std::size_t{4} * 1024 * 1024;

/// The stack size runtime::run gives a run with depth budget `max_depth`, bytes.
std::size_t evaluation_stack_bytes(int max_depth);

/// Runs `fn` with at least `bytes` of stack: on the calling thread when its stack has that much
/// room below the current frame (a batch's workers, sized for it, start no thread per run),
/// else on a new thread with a stack of `bytes`, waiting for it. An exception thrown by `fn` is
/// rethrown here. Returns false, without running `fn`, when no such thread can be created (the
/// calling thread's stack may be too small for it).
bool run_on_stack(std::size_t bytes, const std::function<void()>& fn);

}  // namespace mpg::runtime
