// SPDX-License-Identifier: Apache-2.0
// Primitive categories (runtime/promp/, Sec. 5): psi_vel (Eq. 7) and the assignment (Eq. 8).
#include "runtime/promp/categories.hpp"

#include <fmt/format.h>
#include <cmath>
#include <set>

namespace mpg::promp {

Eigen::VectorXd psi_vel(const ProMP& promp, int n_phases) {
  Workspace ws(promp.basis, promp.n_dofs);
  Gaussian vel;
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(promp.n_dofs);
  const Eigen::VectorXd z = linspace_phases(n_phases);
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    velocity_distribution(promp, z(k), ws, vel);  // Eq. 6
    const Eigen::VectorXd value =
        vel.mean.cwiseAbs() + 2.0 * vel.cov.diagonal().cwiseMax(0.0).cwiseSqrt();  // Eq. 7
    psi = psi.cwiseMax(value);
  }
  return psi;
}

std::vector<int> assign_categories(const Eigen::VectorXd& psi,
                                   const std::vector<Category>& categories) {
  std::vector<int> out;
  for (size_t i = 0; i < categories.size(); ++i) {
    bool active = false;  // Eq. 8: any DOF of the category above its threshold
    for (int d : categories[i].dofs) {
      if (d >= 0 && d < psi.size() && psi(d) > categories[i].threshold) active = true;
    }
    if (active) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::optional<std::string> check_categories(const std::vector<Category>& categories, int n_dofs) {
  std::set<std::string> names;
  for (size_t i = 0; i < categories.size(); ++i) {
    const Category& c = categories[i];
    if (c.name.empty()) return fmt::format("category #{}: empty name", i + 1);
    if (!names.insert(c.name).second) return fmt::format("category '{}': duplicate name", c.name);
    if (c.dofs.empty()) return fmt::format("category '{}': field 'dofs' is empty", c.name);
    std::set<int> seen;
    for (int d : c.dofs) {
      if (d < 0 || d >= n_dofs) {
        return fmt::format("category '{}': field 'dofs': DOF {} out of range [0, {})", c.name, d,
                           n_dofs);
      }
      if (!seen.insert(d).second) {
        return fmt::format("category '{}': field 'dofs': DOF {} listed twice", c.name, d);
      }
    }
    if (!std::isfinite(c.threshold) || c.threshold < 0.0) {
      return fmt::format("category '{}': field 'threshold' must be finite and >= 0, got {}", c.name,
                         c.threshold);
    }
  }
  return std::nullopt;
}

std::vector<Category> all_dofs_category(int n_dofs) {
  Category all{"all", {}, 0.0};
  for (int d = 0; d < n_dofs; ++d) all.dofs.push_back(d);
  return {std::move(all)};
}

}  // namespace mpg::promp
