// SPDX-License-Identifier: Apache-2.0
// The project's task suite (seed 1) for the suite tests (tests/unit/induce/), built once per
// test binary, and its tasks by name.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "bench/suite/task_suite.hpp"

namespace mpg::test {

inline const std::vector<suite::Task>& the_suite() {
  static const std::vector<suite::Task> kTasks = suite::make_suite(1);
  return kTasks;
}

inline const suite::Task& task_named(const std::string& name) {
  for (const suite::Task& t : the_suite())
    if (t.name == name) return t;
  throw std::logic_error("no task " + name);
}

}  // namespace mpg::test
