// SPDX-License-Identifier: Apache-2.0
// The ProMP model (runtime/promp/, Sec. 3.2, Eq. 1-6): an immutable primitive, its trajectory
// and velocity distributions, conditioning on via points and sampling. The runtime and the
// library I/O sit on top of this header; learning lives in learn.hpp.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "runtime/promp/basis.hpp"
#include "runtime/promp/expected.hpp"

namespace mpg::promp {

/// One probabilistic movement primitive theta = (mu_w, Sigma_w) over D DOFs (Eq. 3).
/// The weight vector stacks one block of basis.n weights per DOF: w = [w_0; w_1; ...; w_{D-1}].
/// Treated as immutable: conditioning returns a new ProMP.
struct ProMP {
  std::string name;           ///< primitive (terminal) name
  Basis basis;                ///< per-DOF basis
  int n_dofs = 0;             ///< D
  double duration = 1.0;      ///< seconds for phase 0 -> 1 (mean demonstration length)
  Eigen::VectorXd mu_w;       ///< mean weights, size D n (units of the DOF)
  Eigen::MatrixXd Sigma_w;    ///< weight covariance, D n x D n, symmetric positive definite
  Eigen::MatrixXd Sigma_obs;  ///< observation noise, D x D (units^2), symmetric PSD
  int n_demos = 0;            ///< demonstrations it was learned from (informational)

  /// D n, the length of mu_w.
  [[nodiscard]] Eigen::Index n_weights() const {
    return static_cast<Eigen::Index>(n_dofs) * basis.n;
  }
};

/// A Gaussian over the D-dimensional state (positions or velocities) at one phase.
struct Gaussian {
  Eigen::VectorXd mean;  ///< size D
  Eigen::MatrixXd cov;   ///< D x D
};

/// Scratch space for the hot paths (Eq. 5, Eq. 6, conditioning) of ProMPs of one shape.
/// Preallocate once per (basis, D) and reuse; not thread-safe, one per thread.
struct Workspace {
  Workspace(const Basis& basis, int n_dofs);
  Eigen::VectorXd phi;         ///< n
  Eigen::VectorXd dphi;        ///< n
  Eigen::MatrixXd Sigma_PsiT;  ///< D n x D_sel: Sigma_w Psi^T
  Eigen::MatrixXd S;           ///< D_sel x D_sel innovation covariance
  Eigen::VectorXd innovation;  ///< D_sel
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::MatrixXd K;      ///< D n x D_sel gain
  Eigen::MatrixXd C;      ///< D n x D n: (I - K Psi) Sigma_w
  Eigen::MatrixXd CPsiT;  ///< D n x D_sel: C Psi^T
  Eigen::MatrixXd phi_r;  ///< n x 4: phi and its phase derivatives (basis_derivatives)
};

/// Eq. 5: the state distribution at phase z in [0, 1],
/// N(Phi_z mu_w, Phi_z Sigma_w Phi_z^T + Sigma_obs). Mean in DOF units, cov in units^2.
void position_distribution(const ProMP& promp, double z, Workspace& ws, Gaussian& out);
/// Convenience overload that allocates.
Gaussian position_distribution(const ProMP& promp, double z);

/// Eq. 6: the velocity distribution at phase z, with the time derivative of the basis
/// (d phi/dz / duration), so the mean is in units/s. As in the paper, Sigma_obs is added to the
/// covariance (units^2; it is the observation noise assumed for the velocities too).
void velocity_distribution(const ProMP& promp, double z, Workspace& ws, Gaussian& out);
/// Convenience overload that allocates.
Gaussian velocity_distribution(const ProMP& promp, double z);

/// The mean trajectory Phi_t mu_w at each phase: phases.size() x D.
Eigen::MatrixXd mean_trajectory(const ProMP& promp, const Eigen::VectorXd& phases);

/// A via point: the state of some DOFs at phase z, with an optional covariance Sigma_y.
/// With `derivative` r > 0 it constrains d^r y / d z^r instead (phase units: a velocity v in
/// units/s is v * duration), through the derivative basis (the paper's Psi-dot for r = 1).
struct ViaPoint {
  double z = 0.0;           ///< phase in [0, 1]
  int derivative = 0;       ///< 0 position, 1 velocity, 2 acceleration (per unit phase^r)
  std::vector<int> dofs;    ///< which DOFs y constrains (empty: all D, in order)
  Eigen::VectorXd y;        ///< desired positions, size |dofs| (or D)
  Eigen::MatrixXd Sigma_y;  ///< |dofs| x |dofs| covariance; empty means exactly zero
};

/// Conditions a ProMP on a via point (Gaussian conditioning of the weights):
///   K = Sigma_w Psi^T (Sigma_y + Psi Sigma_w Psi^T)^-1,
///   mu_w' = mu_w + K (y - Psi mu_w),
///   Sigma_w' = (I - K Psi) Sigma_w (I - K Psi)^T + K Sigma_y K^T   (Joseph form).
/// The Joseph form equals Sigma_w - K Psi Sigma_w in exact arithmetic and is the form that
/// stays symmetric positive semi-definite for any gain K; the result is symmetrised exactly.
/// Returns a new ProMP; an Error names the problem (sizes, phase, non-PD innovation).
Expected<ProMP> condition(const ProMP& promp, const ViaPoint& via);

/// One scalar observation of a ProMP: derivative r (0 position, 1 velocity, 2 acceleration,
/// per unit phase^r) of DOF `dof` at phase z equals y.
struct Observation {
  int dof = 0;
  double z = 0.0;
  int derivative = 0;
  double y = 0.0;
  double sigma = 0.0;  ///< its std. dev. (units / phase^r); 0: the call's sigma_y
};

/// Conditions `promp` on all `rows` at once, row i with variance s_i^2 (its sigma, else
/// sigma_y): with H the m x D n matrix of the rows' basis (derivative) vectors and
/// R = diag(s_i^2), S = H Sigma_w H^T + R, K = Sigma_w H^T S^-1, mu_w' = mu_w + K (y - H mu_w),
/// Sigma_w' = (I - K H) Sigma_w (I - K H)^T + K R K^T. One joint update is accurate where a chain
/// of sequential ones at nearly pinned phases loses the earlier rows to rounding. False and `error`
/// on bad input.
bool condition_on_rows(const ProMP& promp, const std::vector<Observation>& rows, double sigma_y,
                       ProMP& out, std::string& error);

/// The distribution of d^r y / d t^r at phase z, r = 0 (Eq. 5), 1 (Eq. 6), 2 or 3 (units/s^r):
/// the basis derivative over duration^r. Sigma_obs is added for r <= 1 as in Eq. 5 and 6.
Gaussian derivative_distribution(const ProMP& promp, double z, int r);

/// In-place variant for hot loops: `out` must already have the shape of `promp` (it may alias
/// it). Returns false and sets `error` on failure, leaving `out` unspecified.
bool condition_into(const ProMP& promp, const ViaPoint& via, Workspace& ws, ProMP& out,
                    std::string& error);

/// One standard normal draw from `rng`, the same on every standard library (std::
/// normal_distribution is not): Marsaglia's polar method on u = 2 (k >> 11) 2^-53 - 1 for two
/// 64-bit outputs k of `rng`, repeated until 0 < s = u1^2 + u2^2 < 1, giving u1 sqrt(-2 ln s / s).
/// The second normal of the pair is not kept, so every draw uses whole pairs of outputs.
double standard_normal(std::mt19937_64& rng);

/// Draws `count` weight vectors w ~ N(mu_w, Sigma_w): a D n x count matrix.
/// Uses a symmetric eigendecomposition, so conditioned (semi-definite) ProMPs sample too.
Eigen::MatrixXd sample_weights(const ProMP& promp, std::mt19937_64& rng, int count);

/// Draws one trajectory (phases.size() x D) from Eq. 4; with `observation_noise` it adds
/// N(0, Sigma_obs) to every sample as in Eq. 1.
Eigen::MatrixXd sample_trajectory(const ProMP& promp, const Eigen::VectorXd& phases,
                                  std::mt19937_64& rng, bool observation_noise = false);

/// n evenly spaced phases 0, 1/(n-1), ..., 1 (n >= 2).
Eigen::VectorXd linspace_phases(int n);

}  // namespace mpg::promp
