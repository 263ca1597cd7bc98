// SPDX-License-Identifier: Apache-2.0
// Simulated tasks of the example data generator (tools/gen_promp_data/): key poses of a 7-DOF
// arm with a 1-DOF hand for the paper's tic-tac-toe and toolbox assembly primitives.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tools/gen_promp_data/simulate.hpp"

namespace mpg::gen {

/// A task: its primitives and the designed facts the example library must reproduce.
struct Task {
  std::string name;                                 ///< "tictactoe" / "assembly"
  std::map<std::string, PrimitiveSpec> primitives;  ///< by terminal name
  /// Designed-incompatible pairs of the same category (must not connect).
  std::vector<std::pair<std::string, std::string>> incompatible;
  /// Designed-compatible pairs that the demonstrations never show (must connect).
  std::vector<std::pair<std::string, std::string>> compatible_unseen;
};

/// The tic-tac-toe task (Sec. 9.1).
Task tictactoe_task();
/// The toolbox assembly task (Sec. 9.2).
Task assembly_task();

}  // namespace mpg::gen
