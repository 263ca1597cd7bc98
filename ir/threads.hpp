// SPDX-License-Identifier: Apache-2.0
// The worker threads of a command or a Python call (ir/, below every stage that runs on TBB's
// threads: the demonstrations reader, the parser, the inducer, the runtime's batches).
#pragma once

#include <tbb/global_control.h>
#include <tbb/task_group.h>

#include <optional>

namespace mpg {

/// While it lives, TBB uses at most `threads` threads (0 or less: one per core), and with
/// `start` its workers are started at once in the background. A command that parallelises
/// only after some serial work (loading a grammar, reading a file) then finds them started and
/// placed: some kernels start a new thread on its parent's core and move it only milliseconds
/// later, which made a 20 ms parallel parse take up to 33 ms on two cores (measured,
/// docs/pcfg.md). Starting them costs about 0.4 ms, which a small input does not win back.
class WorkerThreads {
 public:
  explicit WorkerThreads(int threads, bool start = true);
  ~WorkerThreads();
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;
  WorkerThreads(WorkerThreads&&) = delete;
  WorkerThreads& operator=(WorkerThreads&&) = delete;

 private:
  std::optional<tbb::global_control> limit_;
  tbb::task_group started_;
};

}  // namespace mpg
