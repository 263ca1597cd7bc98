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

struct RunInputs {
  std::string start, start_file;
  std::vector<std::string> targets, viapoints, params;
  std::uint64_t seed = 0;
  double dt = 0.01;    ///< trajectory sample period, s
  double n_std = 2.0;  ///< reachability radius in standard deviations
  bool free_end = false;
  int max_depth = 200;
  std::uint64_t max_steps = 5'000'000;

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

/// The options of run k (seed in.seed + k) with the bound parameters.
runtime::RunOptions run_options(const RunInputs& in,
                                const std::vector<std::optional<runtime::Value>>& params,
                                const SourceManager* sources, std::size_t k);

/// Checks --max-depth against the documented maximum; false and `error` set when outside.
bool check_depth(const RunInputs& in, std::string& error);

}  // namespace mpg::cli
