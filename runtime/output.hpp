// SPDX-License-Identifier: Apache-2.0
// Presenting a run (runtime/): the produced sequence, the Fig. 9-like parse tree, the JSON object
// of `mpgc run --json`, the concatenated trajectory and its CSV, the exit-3 explanation and the
// run-error diagnostic.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ir/diagnostics.hpp"
#include "ir/dot.hpp"
#include "ir/source.hpp"
#include "runtime/runtime.hpp"
#include "runtime/trajectory.hpp"

namespace mpg::runtime {

/// The terminal names of the produced sequence, space separated.
std::string format_sequence(const Executable& exe, const TreeNode& tree);

/// The parse tree like Fig. 9: each non-terminal with its chosen production and probability,
/// each terminal with its keywords and the targets it was conditioned on.
std::string format_tree(const Executable& exe, const TreeNode& tree);

/// The parse tree for the dot writer (ir/dot.hpp; `run --dot`, `--plot-tree`): non-terminals as
/// boxes named by their symbol, each edge labelled with the probability of the parent's
/// production; terminals as ellipses labelled as format_tree labels them (name, keywords,
/// targets, one per line), in one bottom row in sequence order. Nodes in pre-order.
ir::DotGraph tree_graph(const Executable& exe, const TreeNode& tree);

/// Why no sequence satisfies the targets: one line per failed alternative (which assert, where,
/// by how much), children indented under the alternative they made unproducible.
std::string format_explanation(const Executable& exe, const Explanation& why,
                               const SourceManager* sources);

/// What an unsatisfiable run says after the command's name: "no sequence satisfies the targets:
/// REASON" on one line when the targets' counts alone decide it before any search (further
/// reasons on the lines below), else "no sequence satisfies the targets; every alternative
/// failed:" and the explanation's lines. `why` may be null (explanations off).
std::string unsatisfiable_message(const Executable& exe, const Explanation* why,
                                  const SourceManager* sources);

/// The largest jump |end_k - start_{k+1}|_inf over the transitions of the sequence, joint units,
/// one entry per transition (empty for one primitive or without a library).
std::vector<double> transition_jumps(const Executable& exe, const TreeNode& tree);

/// CSV: `t,segment,primitive,<dof>…,<dof>_lo…,<dof>_hi…,<dof>_vel…,<dof>_acc…` with
/// lo/hi = mean -/+ 2 sigma, velocities in units/s and accelerations in units/s^2.
std::string trajectory_csv(const Executable& exe, const TreeNode& tree, const Trajectory& traj);

/// The error that stopped run `seed` as a diagnostic in `diagnostics`: "run failed (seed S):
/// MESSAGE" at its range, with the trace as notes, innermost first; a note repeating one
/// already given (left recursion gives hundreds) is counted instead, in one closing note. What
/// `mpgc run` prints and Python's RunError says.
void report_run_error(Diagnostics& diagnostics, const RunError& error, std::uint64_t seed);

/// One JSON object (no newline): ok, seed, sequence, tree, conditioning, trajectory summary;
/// or ok=false with the explanation lines or the error.
std::string run_json(const Executable& exe, const RunResult& result, std::uint64_t seed,
                     const SourceManager* sources);

}  // namespace mpg::runtime
