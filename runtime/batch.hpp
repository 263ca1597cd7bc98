// SPDX-License-Identifier: Apache-2.0
// Batches of runs (runtime/): runs 0 … n−1 of one executable evaluated in parallel and delivered
// in order, for `mpgc run -n` and Python's Program.run_many. TBB stays in batch.cpp.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace mpg::runtime {

/// Runs of a batch in flight at once: evaluated, or waiting to be delivered.
inline constexpr std::size_t kBatchSlots = 16;

/// The untyped core of run_batch: `evaluate(k)` for k = 0 … count−1 in parallel and
/// `deliver(k)` serially in the order of k, with at most kBatchSlots of them in flight, so that
/// run k + kBatchSlots is evaluated only after run k was delivered.
bool run_batch_in_slots(std::size_t count, int max_depth, int threads,
                        const std::function<void(std::size_t)>& evaluate,
                        const std::function<void(std::size_t)>& deliver, std::string& error);

/// Runs 0 … count−1 of a batch: `evaluate(k)` (a run, and whatever the caller makes of it) on
/// up to `threads` threads (0: all cores), and `deliver(result)` in the order of k as they end,
/// so what is delivered does not depend on `threads`. The batch runs on a thread, and TBB
/// workers, whose stack fits a run with depth budget `max_depth`, so runtime::run starts no
/// thread of its own per run; a batch of one runs without a pool. At most kBatchSlots results are
/// held at once. Returns false, with `error` saying why, when that thread cannot be started;
/// nothing was evaluated then.
template <class Result, class Evaluate, class Deliver>
bool run_batch(std::size_t count, int max_depth, int threads, Evaluate&& evaluate,
               Deliver&& deliver, std::string& error) {
  std::vector<Result> slots(kBatchSlots);
  return run_batch_in_slots(
      count, max_depth, threads, [&](std::size_t k) { slots[k % kBatchSlots] = evaluate(k); },
      [&](std::size_t k) { deliver(std::move(slots[k % kBatchSlots])); }, error);
}

}  // namespace mpg::runtime
