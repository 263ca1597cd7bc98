// SPDX-License-Identifier: Apache-2.0
// WorkerThreads (ir/threads.hpp): a thread limit, and TBB's workers started early.
#include "ir/threads.hpp"

#include <cstddef>

namespace mpg {

WorkerThreads::WorkerThreads(int threads, bool start) {
  if (threads > 0)
    limit_.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  // An empty task: TBB starts its workers to take it. Whoever runs it, the workers are then
  // up, and they wait for the first parallel loop.
  if (start) started_.run([] {});
}

WorkerThreads::~WorkerThreads() {
  started_.wait();
}

}  // namespace mpg
