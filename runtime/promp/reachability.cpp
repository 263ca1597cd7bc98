// SPDX-License-Identifier: Apache-2.0
// Reachability of points by a ProMP (runtime/promp/, Sec. 8): standardised distances to Eq. 5.
#include "runtime/promp/reachability.hpp"

#include <cmath>
#include <limits>

namespace mpg::promp {

namespace {

// max over the selected DOFs of |y_k - mean_d| / sd_d at one phase.
double standardised_distance(const ProMP& p, double z, const Eigen::VectorXd& y,
                             const std::vector<int>& dofs, Workspace& ws, Gaussian& g) {
  position_distribution(p, z, ws, g);
  const Eigen::Index k = dofs.empty() ? p.n_dofs : static_cast<Eigen::Index>(dofs.size());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index d = dofs.empty() ? i : dofs[static_cast<size_t>(i)];
    const double diff = std::abs(y(i) - g.mean(d));
    const double sd = std::sqrt(std::max(0.0, g.cov(d, d)));
    const double dist =
        sd > 0.0 ? diff / sd : (diff == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    worst = std::max(worst, dist);
  }
  return worst;
}

}  // namespace

bool reachable_at(const ProMP& promp, double z, const Eigen::VectorXd& y,
                  const std::vector<int>& dofs, double n_std) {
  Workspace ws(promp.basis, promp.n_dofs);
  Gaussian g;
  return standardised_distance(promp, z, y, dofs, ws, g) <= n_std;
}

std::optional<double> best_reachable_phase(const ProMP& promp, const Eigen::VectorXd& y,
                                           const std::vector<int>& dofs, double n_std,
                                           int n_phases) {
  Workspace ws(promp.basis, promp.n_dofs);
  Gaussian g;
  const Eigen::VectorXd z = linspace_phases(n_phases);
  double best = std::numeric_limits<double>::infinity();
  double best_z = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double d = standardised_distance(promp, z(i), y, dofs, ws, g);
    if (d < best) {
      best = d;
      best_z = z(i);
    }
  }
  if (!(best <= n_std)) return std::nullopt;
  return best_z;
}

}  // namespace mpg::promp
