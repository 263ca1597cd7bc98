// SPDX-License-Identifier: Apache-2.0
// Batches of runs on a TBB pipeline: a serial source of run indices, the runs in parallel, and
// a serial, in-order sink, on workers whose stack fits the depth budget.
#include "runtime/batch.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_pipeline.h>

#include "runtime/stack.hpp"
#include "util/threads.hpp"

namespace mpg::runtime {

namespace {

/// Stack of a batch's threads beyond what a run's evaluation needs (the caller's formatting of
/// a result), bytes.
constexpr std::size_t kWorkerStackBytes = 8u << 20;

std::string stack_error(std::size_t stack, int max_depth) {
  return fmt::format(
      "cannot start a thread with a {} MiB stack for the depth budget {}: lower it (--max-depth, "
      "max_depth=)",
      stack >> 20, max_depth);
}

}  // namespace

bool run_batch_in_slots(std::size_t count, int max_depth, int threads,
                        const std::function<void(std::size_t)>& evaluate,
                        const std::function<void(std::size_t)>& deliver, std::string& error) {
  const std::size_t stack = evaluation_stack_bytes(max_depth) + kWorkerStackBytes;
  if (count <= 1) {
    // One run needs no pool: it runs here, or on one thread of the stack it needs, which ends
    // with it. A pool's workers would outlive the call with their stacks (Program.run called
    // in a loop grew the RSS by 8.8 MB in 1,000 calls on a loaded machine).
    const bool started = run_on_stack(stack, [&] {
      for (std::size_t k = 0; k < count; ++k) {
        evaluate(k);
        deliver(k);
      }
    });
    if (!started) error = stack_error(stack, max_depth);
    return started;
  }
  tbb::global_control worker_stack(tbb::global_control::thread_stack_size, stack);
  const WorkerThreads workers(threads);  // after the stack size, which they start with
  std::size_t next = 0;
  auto indices = [&](tbb::flow_control& fc) {
    if (next == count) fc.stop();
    return next++;
  };
  auto run = [&](std::size_t k) {
    evaluate(k);
    return k;
  };
  // A token is released only when its run leaves the in-order sink, so with kBatchSlots tokens
  // run k + kBatchSlots enters after run k was delivered: slot k % kBatchSlots is free.
  const bool started = run_on_stack(stack, [&] {
    tbb::parallel_pipeline(
        kBatchSlots,
        tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order, indices) &
            tbb::make_filter<std::size_t, std::size_t>(tbb::filter_mode::parallel, run) &
            tbb::make_filter<std::size_t, void>(tbb::filter_mode::serial_in_order, deliver));
  });
  if (!started) error = stack_error(stack, max_depth);
  return started;
}

}  // namespace mpg::runtime
