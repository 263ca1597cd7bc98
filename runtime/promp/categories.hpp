// SPDX-License-Identifier: Apache-2.0
// Primitive categories (runtime/promp/, Sec. 5): the maximum-velocity feature psi_vel of Eq. 7
// and the multi-label assignment of Eq. 8. Connectivity (connectivity.hpp) is decided per category.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "runtime/promp/promp.hpp"

namespace mpg::promp {

/// A category C_i: a kinematic chain (e.g. "arm", "hand") given by its DOFs and threshold.
struct Category {
  std::string name;       ///< e.g. "arm"
  std::vector<int> dofs;  ///< dof(C_i): DOF indices, 0-based, unique
  double threshold = 0;   ///< epsilon_i of Eq. 8, in DOF units per second
};

/// Eq. 7: psi_vel_d = max_t |dPhi_t mu_w|_d + 2 sqrt(diag(dPhi_t Sigma_w dPhi_t^T + Sigma_obs))_d,
/// evaluated at `n_phases` evenly spaced phases. Size D, DOF units per second.
Eigen::VectorXd psi_vel(const ProMP& promp, int n_phases = 200);

/// Eq. 8: the indices of every category C_i with some d in dof(C_i) and psi_vel_d > epsilon_i.
std::vector<int> assign_categories(const Eigen::VectorXd& psi_vel,
                                   const std::vector<Category>& categories);

/// The default when no categories are given: one category "all" with every one of n_dofs DOFs
/// and threshold 0, so every moving primitive is compared (`mpgc promp learn`, `mpgc segment`).
std::vector<Category> all_dofs_category(int n_dofs);

/// Describes what is wrong with a category list for D DOFs (empty or duplicate names, DOF out
/// of range or repeated, no DOFs, bad threshold); nullopt when valid.
std::optional<std::string> check_categories(const std::vector<Category>& categories, int n_dofs);

}  // namespace mpg::promp
