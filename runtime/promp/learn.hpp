// SPDX-License-Identifier: Apache-2.0
// Learning ProMPs from demonstrations (runtime/promp/, Eq. 2-3): per-demonstration ridge
// weights, then mu_w, a regularised Sigma_w and Sigma_obs. Input comes from csv.hpp segments.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "runtime/promp/basis.hpp"
#include "runtime/promp/expected.hpp"
#include "runtime/promp/promp.hpp"

namespace mpg::promp {

/// One recorded segment: T samples of D DOFs. Demonstrations may differ in T and duration;
/// learning normalises time to the phase z = (t - t_0) / (t_{T-1} - t_0).
struct Demonstration {
  Eigen::VectorXd time;       ///< T timestamps in seconds, strictly increasing
  Eigen::MatrixXd positions;  ///< T x D, DOF units (rad, m, or normalised gripper opening)
};

/// Knobs of learn_promp, with the defaults documented in docs/promp-library.md.
struct LearnOptions {
  Basis basis = make_basis(BasisKind::Rbf, 10);  ///< per-DOF basis
  /// Ridge factor lambda of Eq. 2: w = (Phi^T Phi + lambda I)^-1 Phi^T tau. It is the prior
  /// precision N(0, lambda^-1 I) relative to unit observation noise; dimensionless.
  double ridge_lambda = 1e-6;
  /// Sigma_w = S + kappa I with kappa = shrinkage * trace(S) / (D n), floored at sigma_w_floor.
  /// Keeps Sigma_w positive definite when there are fewer demonstrations than weights.
  double sigma_w_shrinkage = 1e-3;
  double sigma_w_floor = 1e-9;    ///< units^2
  double sigma_obs_floor = 1e-8;  ///< units^2, added to each diagonal entry of Sigma_obs
};

/// Phases of a demonstration: (t - t_0) / (t_{T-1} - t_0), in [0, 1].
Eigen::VectorXd phases_of(const Eigen::VectorXd& time);

/// Eq. 2 with the prior N(0, lambda^-1 I): ridge regression of every DOF column of `tau`
/// (T x D) onto the per-DOF design matrix Phi (T x n). Returns n x D (column d = w_d),
/// i.e. the solution of the normal equations (Phi^T Phi + lambda I) W = Phi^T tau.
template <class DesignMatrix, class Trajectory>
Eigen::MatrixXd ridge_weights(const Eigen::MatrixBase<DesignMatrix>& Phi,
                              const Eigen::MatrixBase<Trajectory>& tau, double lambda) {
  const Eigen::Index n = Phi.cols();
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) * lambda;
  A.noalias() += Phi.transpose() * Phi;
  Eigen::MatrixXd rhs = Phi.transpose() * tau;
  return A.ldlt().solve(rhs);
}

/// One demonstration's Eq. 2 fit, what learn_promp keeps of it.
struct DemoFit {
  Eigen::VectorXd w;            ///< D n stacked ridge weights, DOF-major (w_1 ... w_D)
  Eigen::VectorXd residual_ss;  ///< per DOF: sum over samples of (tau - Phi w)^2, units^2
  Eigen::Index samples = 0;     ///< T
  double duration = 0.0;        ///< s, t_{T-1} - t_0
};

/// Eq. 2 for one demonstration that learn_promp would accept (checked by the caller).
DemoFit fit_demonstration(const Demonstration& demo, const LearnOptions& options);

/// Eq. 3 and Sigma_obs from the fits of the demonstrations (at least one, all of one D):
/// learn_promp after its per-demonstration fits, the same numbers. The segmentation caches
/// the fits of its candidate segments and re-learns primitives from them.
ProMP promp_from_fits(const std::string& name, const std::vector<const DemoFit*>& fits,
                      const LearnOptions& options);

/// Learns one primitive from its demonstrations (Eq. 2-3). Every demonstration must have the
/// same D >= 1, at least 2 samples, finite values and strictly increasing time. The duration
/// is the mean demonstration length. An Error names the primitive and the demonstration.
Expected<ProMP> learn_promp(const std::string& name, const std::vector<Demonstration>& demos,
                            const LearnOptions& options = {});

}  // namespace mpg::promp
