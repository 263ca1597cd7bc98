// SPDX-License-Identifier: Apache-2.0
// What a run is asked for on the command line (tools/): the start parameters (--start,
// --target, --viapoint, --param), the seed and the budgets. `mpgc run` and `mpgc report` share
// the flags and the code that binds them (cmd_run.cpp), so one run is asked for the same way.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "runtime/runtime.hpp"

namespace mpg::cli {

struct RunInputs : runtime::RunSettings {
  std::string start, start_file;
  std::vector<std::string> targets, viapoints, params;
  std::uint64_t seed = 0;

  /// Adds the flags above to `app`.
  void add_to(CLI::App& app);
  /// True when a start parameter is given (--start, --start-file, --target, --viapoint, --param).
  [[nodiscard]] bool any_start() const;
  /// The flags as a command line shows them, in a fixed order, starting with a space.
  [[nodiscard]] std::string arguments() const;
};

/// The start parameters of `exe` bound from `in` (defaults where not given); nullopt and
/// `error` set for a usage error (a malformed point, an unknown parameter or keyword, a missing
/// value without default).
std::optional<std::vector<std::optional<runtime::Value>>> bind_start(const RunInputs& in,
                                                                     const runtime::Executable& exe,
                                                                     std::string& error);

/// Checks --max-depth against the documented maximum; false and `error` set when outside.
bool check_depth(const RunInputs& in, std::string& error);

}  // namespace mpg::cli
