// SPDX-License-Identifier: Apache-2.0
// The worker threads of a command or a Python call (util/, below every stage that runs on TBB's
// threads: the demonstrations reader, the parser, the inducer, the runtime's batches). TBB stays
// behind this header: a stage that only needs a parallel loop over indices calls parallel_for.
#pragma once

#include <functional>
#include <memory>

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
  struct State;
  std::unique_ptr<State> state_;
};

/// Calls `body(k)` for every k in [0, count), on TBB's threads in any order; returns when all
/// have returned. `body` must not throw.
void parallel_for(unsigned count, const std::function<void(unsigned)>& body);

}  // namespace mpg
