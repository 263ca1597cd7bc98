// SPDX-License-Identifier: Apache-2.0
// Running evaluation on a stack of known size (runtime/): on the calling thread when its stack
// has the room, else on a POSIX thread with an explicit stack size; and the parse-tree and
// explanation destructors that never recurse.
#include "runtime/stack.hpp"

#include <pthread.h>
#include <cstdint>
#include <exception>

#include "runtime/state.hpp"

namespace mpg::runtime {

namespace {

struct Job {
  const std::function<void()>* fn;
  std::exception_ptr error;
};

void* run_job(void* arg) {
  auto* job = static_cast<Job*>(arg);
  try {
    (*job->fn)();
  } catch (...) {
    job->error = std::current_exception();
  }
  return nullptr;
}

/// The lowest address of the calling thread's stack (0 when unknown), looked up once per thread.
std::uintptr_t stack_low() {
  thread_local const std::uintptr_t kLow = [] {
    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) != 0) return std::uintptr_t{0};
    void* addr = nullptr;
    std::size_t size = 0;
    const bool known = pthread_attr_getstack(&attr, &addr, &size) == 0;
    pthread_attr_destroy(&attr);
    return known ? reinterpret_cast<std::uintptr_t>(addr) : std::uintptr_t{0};
  }();
  return kLow;
}

/// Bytes of the calling thread's stack below the current frame.
std::size_t stack_room() {
  const std::uintptr_t low = stack_low();
  const auto here = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  return low != 0 && here > low ? here - low : 0;
}

}  // namespace

bool run_on_stack(std::size_t bytes, const std::function<void()>& fn) {
  if (stack_room() >= bytes) {  // already on a stack that large: no thread to start
    fn();
    return true;
  }
  Job job{&fn, nullptr};
  pthread_attr_t attr;
  pthread_t thread;
  if (pthread_attr_init(&attr) != 0) return false;
  bool started = pthread_attr_setstacksize(&attr, bytes) == 0 &&
                 pthread_create(&thread, &attr, run_job, &job) == 0;
  pthread_attr_destroy(&attr);
  if (!started) return false;
  pthread_join(thread, nullptr);
  if (job.error) std::rethrow_exception(job.error);
  return true;
}

// Trees are as deep as the depth budget and subtrees are shared (memo table, backtracking
// snapshots), so a node releases its children through a work list: a child whose last owner
// this is gives its own children to the list before it goes.
TreeNode::~TreeNode() {
  std::vector<TreePtr> work = std::move(children);
  while (!work.empty()) {
    TreePtr n = std::move(work.back());
    work.pop_back();
    if (n && n.use_count() == 1) {
      auto& kids = const_cast<TreeNode&>(*n).children;
      for (TreePtr& k : kids) work.push_back(std::move(k));
    }
  }
}

Explanation::~Explanation() {
  std::vector<std::shared_ptr<Explanation>> work;
  for (Failure& f : failures) work.push_back(std::move(f.child));
  while (!work.empty()) {
    std::shared_ptr<Explanation> e = std::move(work.back());
    work.pop_back();
    if (e && e.use_count() == 1)
      for (Failure& f : e->failures) work.push_back(std::move(f.child));
  }
}

}  // namespace mpg::runtime
