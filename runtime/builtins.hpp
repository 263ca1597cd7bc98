// SPDX-License-Identifier: Apache-2.0
// Builtins of the runtime (runtime/): the intrinsics (producible, empty, len, point, min, max,
// range, append, remove) and the ProMP builtins of `use sequencing` (reachable, traverse, the
// endpoint of a terminal), bound by name at lowering. Semantics and tolerances: docs/runtime.md.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/executable.hpp"
#include "runtime/state.hpp"

namespace mpg::runtime {

/// Everything a builtin sees of its call: its arguments and the frame's terminal states.
class CallContext {
 public:
  const Executable& exe;
  Frame& frame;
  std::vector<Value> values;              ///< per argument (by value; None for inout/symbolic)
  std::vector<Value*> refs;               ///< per argument: the l-value of inout arguments
  std::vector<std::uint32_t> occurrence;  ///< per argument: the occurrence of symbolic arguments
  std::string label;                      ///< traverse: the target key or attribute of arg 1
  std::string* detail = nullptr;          ///< why a check failed, for explanations
  /// empty_all, none_left: the fewest targets or via points left over by any attempt so far
  /// (the closest the grammar came), for explanations.
  std::size_t* leftover = nullptr;
  const PrompSettings* settings = nullptr;

  /// The terminal state of symbolic argument `i`.
  TerminalState& terminal(std::size_t i) { return frame.terminals[occurrence[i]]; }
  /// The symbol of symbolic argument `i`.
  [[nodiscard]] ir::SymbolId symbol(std::size_t i) const {
    return code->occurrences[occurrence[i]];
  }
  const Code* code = nullptr;  ///< the production the call is in
};

/// The builtin called `name`, or nullptr.
BuiltinFn find_builtin(std::string_view name);

/// The primitive of terminal occurrence `state` as it runs: conditioned on its start and via
/// points once evaluated, else on its via points so far, else the library's.
const promp::ProMP& current_promp(const SymbolInfo& info, const TerminalState& state);
/// Evaluating a terminal: conditions the via-point-shaped primitive on its start (if started)
/// and, with settings.pin_end, on its goal: the end of the shaped mean (unless a target or via
/// point already fixed phase 1). Appends the goal to state.conditionings as "goal".
void finish_terminal(const SymbolInfo& info, TerminalState& state, const PrompSettings& settings);
/// The DOFs a started primitive does not drive (outside its categories) stay where its start
/// was: replaces those entries of a D-vector `mean` by the start point's.
void hold_undriven(const SymbolInfo& info, const TerminalState& state, Eigen::VectorXd& mean);
/// The endpoint of a terminal: the end (phase 1) of its conditioned mean on the DOFs it drives,
/// its start on the others. Size D.
Eigen::VectorXd terminal_endpoint(const SymbolInfo& info, const TerminalState& state);

}  // namespace mpg::runtime
