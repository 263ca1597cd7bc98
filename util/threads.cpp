// SPDX-License-Identifier: Apache-2.0
// WorkerThreads and parallel_for (util/threads.hpp) on TBB: a thread limit, TBB's workers
// started early, and a loop over indices.
#include "util/threads.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <cstddef>
#include <optional>

namespace mpg {

struct WorkerThreads::State {
  std::optional<tbb::global_control> limit;
  tbb::task_group started;
};

WorkerThreads::WorkerThreads(int threads, bool start) : state_(std::make_unique<State>()) {
  if (threads > 0)
    state_->limit.emplace(tbb::global_control::max_allowed_parallelism,
                          static_cast<std::size_t>(threads));
  // An empty task: TBB starts its workers to take it. Whoever runs it, the workers are then
  // up, and they wait for the first parallel loop.
  if (start) state_->started.run([] {});
}

WorkerThreads::~WorkerThreads() {
  state_->started.wait();
}

void parallel_for(unsigned count, const std::function<void(unsigned)>& body) {
  tbb::parallel_for(0U, count, [&](unsigned k) { body(k); });
}

}  // namespace mpg
