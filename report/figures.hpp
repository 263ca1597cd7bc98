// SPDX-License-Identifier: Apache-2.0
// The figures of mpg's data (report/): a ProMP library (Fig. 5 and 10), psi_vel against the
// category thresholds (Eq. 7-8), the connectivity overlap (Fig. 6) and the induction posteriors
// (Fig. 8 and 11) and a run's trajectory, each as a report::Figure that plot.hpp renders. Used by
// the driver's --plot flags; the driver only parses flags and calls one of these.
#pragma once

#include <string>
#include <vector>

#include "grammar/induce/induce.hpp"
#include "report/plot.hpp"
#include "runtime/output.hpp"
#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::report {

/// Phases at which library_figure samples each primitive: 0, 1/100, ..., 1.
inline constexpr int kLibraryPhases = 101;

/// Fig. 5 / 10: for every category, one panel per DOF of the category, holding every primitive
/// assigned to it (Eq. 8) as its mean position over phase z in [0, 1] and the band mean ± 2σ
/// (σ from the weight and observation covariances); colour = primitive index in the library.
/// Primitives in no category are drawn on every DOF in a last group "no category".
Figure library_figure(const promp::Library& library, const std::string& title);

/// Eq. 7-8: one panel per category, psi_vel (units/s) of every primitive as bars on each DOF
/// of the category, and the category's threshold epsilon as a dashed line.
Figure psi_vel_figure(const promp::Library& library, const std::string& title);

/// Fig. 6: one heat map per category of the overlap (Sec. 6) between its members (rows: from,
/// columns: to), epsilon marked on the colour bar, the demonstrated pairs outlined.
Figure overlap_figure(const promp::Connectivity& relation,
                      const std::vector<std::vector<int>>& demos, const std::string& title);

/// Fig. 8 / 11: one panel per prior and one for the likelihood, each with one line per chain:
/// ln p(D|G) + ln p(G) (nats) of every accepted grammar, over the index of the accepted
/// grammar in its chain; the grammar with the best posterior under `prior` is a marker and
/// its chain is drawn wider.
Figure posterior_figure(const induce::InduceResult& result, induce::PriorKind prior,
                        const std::string& title);

/// A run's trajectory: one panel per DOF over time (s), each primitive of the sequence as its
/// conditioned mean and ±2σ band, coloured by the primitive's index in the library; the
/// targets and via points where they were traversed as markers (on the DOFs the primitive
/// drives), and the transitions as dashed vertical lines. `traj` is build_trajectory(exe, tree,
/// dt).
Figure run_figure(const runtime::Executable& exe, const runtime::TreeNode& tree,
                  const runtime::Trajectory& traj, const std::string& title);

}  // namespace mpg::report
