// SPDX-License-Identifier: Apache-2.0
// Connectibility of primitives (runtime/promp/, Sec. 6): per-DOF interval overlap of the end of
// one ProMP and the start of the next, the threshold from the demonstrations, Con-> and Con<-.
// runtime/library_relation turns the result into the inducer's induce::ConnectivityRelation
// (names and index sets, no Eigen).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "runtime/promp/expected.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::promp {

/// |[c_a +- n s_a] intersect [c_b +- n s_b]| / |c_a +- n s_a|, in [0, 1]. A zero-width
/// interval a counts as 1 when c_a lies inside b and 0 otherwise.
double interval_overlap(double c_a, double s_a, double c_b, double s_b, double n_std);

/// Sec. 6: min over d in `dofs` of the interval overlap of E_T(from) (phase 1) with E_1(to)
/// (phase 0), with centres Phi mu_w and standard deviations sqrt(diag(Phi Sigma_w Phi^T +
/// Sigma_obs)). Both ProMPs must have the same number of DOFs. Returns 1 for empty `dofs`.
double transition_overlap(const ProMP& from, const ProMP& to, const std::vector<int>& dofs,
                          double n_std);

/// Parameters of Sec. 6.
struct ConnectivityOptions {
  double alpha = 0.95;  ///< epsilon = alpha * min overlap over the demonstrated pairs
  double n_std = 2.0;   ///< interval half-width in standard deviations
  /// Use this epsilon instead of deriving it from the demonstrations.
  std::optional<double> epsilon;
};

/// The connectivity of a library (Sec. 6): the overlaps, epsilon and the Con sets, by primitive
/// index (library order). The inducer sees it as an induce::ConnectivityRelation.
struct Connectivity {
  std::vector<std::string> primitives;       ///< names
  std::vector<std::string> category_names;   ///< library categories
  std::vector<std::vector<int>> categories;  ///< per primitive: category indices (Eq. 8)
  std::vector<Eigen::VectorXd> psi_vel;      ///< per primitive: Eq. 7, size D, units/s
  /// overlap(i, j) for i -> j over the DOFs of their shared categories; NaN when they share
  /// none (disjoint categories are not subject to connectivity).
  Eigen::MatrixXd overlap;
  double epsilon = 0.0;  ///< epsilon_overlap
  double alpha = 0.95;
  double n_std = 2.0;
  /// The demonstrated pair with the smallest overlap (defines epsilon), by index; -1 if none.
  int min_pair_from = -1, min_pair_to = -1;
  std::vector<std::vector<int>> con_forward;   ///< Con->(i): j with i con-> j
  std::vector<std::vector<int>> con_backward;  ///< Con<-(i): j with j con-> i

  /// True when i and j share at least one category.
  [[nodiscard]] bool subject(int i, int j) const;
  /// i con-> j: they share a category and overlap(i, j) >= epsilon.
  [[nodiscard]] bool connectible(int i, int j) const;
  /// Checks a whole sequence: for every category, the consecutive members of that category
  /// (skipping primitives of other categories) must be connectible. On failure, returns false
  /// and the positions in `seq` of the offending pair.
  [[nodiscard]] bool sequence_connectible(const std::vector<int>& seq, size_t* bad_from = nullptr,
                                          size_t* bad_to = nullptr) const;
};

/// The consecutive same-category pairs of the demonstrations (Sec. 6, pairs(D)): for every
/// category, the subsequence of its members, pair by pair. Each pair once, first-seen order.
std::vector<std::pair<int, int>> demonstrated_pairs(
    const std::vector<std::vector<int>>& demos, const std::vector<std::vector<int>>& categories);

/// Computes categories (Eq. 7-8), the overlap matrix, epsilon and the Con sets. Errors: no
/// categories in the library, no demonstrated pairs and no explicit epsilon, indices out of range.
Expected<Connectivity> compute_connectivity(const Library& library,
                                            const std::vector<std::vector<int>>& demos,
                                            const ConnectivityOptions& options = {});

}  // namespace mpg::promp
