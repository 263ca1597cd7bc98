// SPDX-License-Identifier: Apache-2.0
// The ProMP model (runtime/promp/): Eq. 5 and 6 at a phase, via-point conditioning and sampling.
// Psi = I_D (x) phi^T is never formed; its blocks are applied directly to mu_w and Sigma_w.
#include "runtime/promp/promp.hpp"

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace mpg::promp {

Workspace::Workspace(const Basis& basis, int n_dofs)
    : phi(basis.n),
      dphi(basis.n),
      Sigma_PsiT(static_cast<Eigen::Index>(n_dofs) * basis.n, n_dofs),
      S(n_dofs, n_dofs),
      innovation(n_dofs),
      llt(n_dofs),
      phi_r(basis.n, 4) {}

namespace {

// Mean and covariance of Psi w for a per-DOF feature vector f (phi or dphi / duration).
void project(const ProMP& p, const Eigen::VectorXd& f, Workspace& ws, Gaussian& out) {
  const int D = p.n_dofs;
  const Eigen::Index n = p.basis.n;
  out.mean.resize(D);
  out.cov.resize(D, D);
  ws.Sigma_PsiT.resize(p.n_weights(), D);
  for (int d = 0; d < D; ++d) {
    out.mean(d) = p.mu_w.segment(d * n, n).dot(f);
    ws.Sigma_PsiT.col(d).noalias() = p.Sigma_w.middleCols(d * n, n) * f;
  }
  for (int a = 0; a < D; ++a) {
    for (int b = 0; b <= a; ++b) {
      const double v = f.dot(ws.Sigma_PsiT.col(b).segment(a * n, n));
      out.cov(a, b) = v;
      out.cov(b, a) = v;
    }
  }
  out.cov += p.Sigma_obs;
}

}  // namespace

void position_distribution(const ProMP& promp, double z, Workspace& ws, Gaussian& out) {
  basis_values(promp.basis, z, ws.phi);
  project(promp, ws.phi, ws, out);  // Eq. 5
}

Gaussian position_distribution(const ProMP& promp, double z) {
  Workspace ws(promp.basis, promp.n_dofs);
  Gaussian g;
  position_distribution(promp, z, ws, g);
  return g;
}

void velocity_distribution(const ProMP& promp, double z, Workspace& ws, Gaussian& out) {
  basis_values_and_derivatives(promp.basis, z, ws.phi, ws.dphi);
  ws.dphi /= promp.duration;         // d/dt = (d/dz) (dz/dt), z = t / duration
  project(promp, ws.dphi, ws, out);  // Eq. 6
}

Gaussian velocity_distribution(const ProMP& promp, double z) {
  Workspace ws(promp.basis, promp.n_dofs);
  Gaussian g;
  velocity_distribution(promp, z, ws, g);
  return g;
}

Gaussian derivative_distribution(const ProMP& promp, double z, int r) {
  Workspace ws(promp.basis, promp.n_dofs);
  Gaussian g;
  basis_derivatives(promp.basis, z, r, ws.phi_r);
  ws.phi = ws.phi_r.col(r) / std::pow(promp.duration, r);
  project(promp, ws.phi, ws, g);
  if (r > 1) g.cov -= promp.Sigma_obs;
  return g;
}

Eigen::MatrixXd mean_trajectory(const ProMP& promp, const Eigen::VectorXd& phases) {
  const Eigen::MatrixXd Phi = basis_matrix(promp.basis, phases);
  const Eigen::Index n = promp.basis.n;
  Eigen::MatrixXd out(phases.size(), promp.n_dofs);
  for (int d = 0; d < promp.n_dofs; ++d) out.col(d).noalias() = Phi * promp.mu_w.segment(d * n, n);
  return out;
}

bool condition_into(const ProMP& promp, const ViaPoint& via, Workspace& ws, ProMP& out,
                    std::string& error) {
  const int D = promp.n_dofs;
  const Eigen::Index n = promp.basis.n;
  if (!std::isfinite(via.z) || via.z < 0.0 || via.z > 1.0) {
    error = fmt::format("via point for '{}': phase must be in [0, 1], got {}", promp.name, via.z);
    return false;
  }
  const int k = via.dofs.empty() ? D : static_cast<int>(via.dofs.size());
  for (int dof : via.dofs) {
    if (dof < 0 || dof >= D) {
      error =
          fmt::format("via point for '{}': DOF index {} out of range [0, {})", promp.name, dof, D);
      return false;
    }
  }
  if (via.y.size() != k) {
    error =
        fmt::format("via point for '{}': y has size {}, expected {}", promp.name, via.y.size(), k);
    return false;
  }
  if (!via.y.allFinite()) {
    error = fmt::format("via point for '{}': y is not finite", promp.name);
    return false;
  }
  const bool has_cov = via.Sigma_y.size() != 0;
  if (has_cov && (via.Sigma_y.rows() != k || via.Sigma_y.cols() != k)) {
    error = fmt::format("via point for '{}': Sigma_y is {}x{}, expected {}x{}", promp.name,
                        via.Sigma_y.rows(), via.Sigma_y.cols(), k, k);
    return false;
  }
  if (has_cov && !via.Sigma_y.allFinite()) {
    error = fmt::format("via point for '{}': Sigma_y is not finite", promp.name);
    return false;
  }
  if (via.derivative < 0 || via.derivative > 3) {
    error = fmt::format("via point for '{}': derivative order {} is not in [0, 3]", promp.name,
                        via.derivative);
    return false;
  }
  auto dof_at = [&](int i) { return via.dofs.empty() ? i : via.dofs[static_cast<size_t>(i)]; };

  if (via.derivative == 0) {
    basis_values(promp.basis, via.z, ws.phi);
  } else {
    ws.phi_r.resize(n, 4);
    basis_derivatives(promp.basis, via.z, via.derivative, ws.phi_r);
    ws.phi = ws.phi_r.col(via.derivative);
  }
  ws.Sigma_PsiT.resize(promp.n_weights(), k);
  ws.S.resize(k, k);
  ws.innovation.resize(k);
  for (int i = 0; i < k; ++i) {
    const Eigen::Index d = dof_at(i);
    ws.Sigma_PsiT.col(i).noalias() = promp.Sigma_w.middleCols(d * n, n) * ws.phi;
    ws.innovation(i) = via.y(i) - promp.mu_w.segment(d * n, n).dot(ws.phi);
  }
  for (int a = 0; a < k; ++a) {
    for (int b = 0; b <= a; ++b) {
      const double v = ws.phi.dot(ws.Sigma_PsiT.col(b).segment(dof_at(a) * n, n));
      ws.S(a, b) = v;
      ws.S(b, a) = v;
    }
  }
  if (has_cov) ws.S += via.Sigma_y;
  ws.llt.compute(ws.S);
  if (ws.llt.info() != Eigen::Success) {
    error = fmt::format(
        "via point for '{}': Sigma_y + Psi Sigma_w Psi^T is not positive definite (the "
        "primitive is already pinned at phase {})",
        promp.name, via.z);
    return false;
  }
  // K = Sigma_w Psi^T S^-1 (S symmetric, so K^T = S^-1 Psi Sigma_w), then the Joseph form
  // with Psi sparse: C = Sigma_w - K (Psi Sigma_w), Sigma_w' = C - (C Psi^T) K^T + K Sigma_y K^T.
  ws.K = ws.llt.solve(ws.Sigma_PsiT.transpose()).transpose();
  ws.C = promp.Sigma_w;
  ws.C.noalias() -= ws.K * ws.Sigma_PsiT.transpose();
  ws.CPsiT.resize(promp.n_weights(), k);
  for (int i = 0; i < k; ++i)
    ws.CPsiT.col(i).noalias() = ws.C.middleCols(dof_at(i) * n, n) * ws.phi;
  if (&out != &promp) out = promp;
  out.mu_w.noalias() += ws.K * ws.innovation;
  out.Sigma_w = ws.C;
  out.Sigma_w.noalias() -= ws.CPsiT * ws.K.transpose();
  if (has_cov) out.Sigma_w.noalias() += ws.K * (via.Sigma_y * ws.K.transpose());
  // Symmetric by construction up to rounding; keep it exactly symmetric.
  ws.C = out.Sigma_w.transpose();
  out.Sigma_w = 0.5 * (out.Sigma_w + ws.C);
  return true;
}

bool condition_on_rows(const ProMP& promp, const std::vector<Observation>& rows, double sigma_y,
                       ProMP& out, std::string& error) {
  const Eigen::Index n = promp.basis.n;
  const auto m = static_cast<Eigen::Index>(rows.size());
  if (&out != &promp) out = promp;
  if (m == 0) return true;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, promp.n_weights());
  Eigen::VectorXd y(m), R(m);
  Eigen::MatrixXd phi(n, 4);
  for (Eigen::Index i = 0; i < m; ++i) {
    const Observation& o = rows[static_cast<std::size_t>(i)];
    if (o.dof < 0 || o.dof >= promp.n_dofs || !(o.z >= 0.0 && o.z <= 1.0) || o.derivative < 0 ||
        o.derivative > 3 || !std::isfinite(o.y)) {
      error = fmt::format("observation {} of '{}' is invalid (DOF {}, phase {}, derivative {})",
                          i + 1, promp.name, o.dof, o.z, o.derivative);
      return false;
    }
    basis_derivatives(promp.basis, o.z, o.derivative, phi);
    H.row(i).segment(static_cast<Eigen::Index>(o.dof) * n, n) = phi.col(o.derivative).transpose();
    y[i] = o.y;
    R[i] = o.sigma > 0 ? o.sigma * o.sigma : sigma_y * sigma_y;
  }
  const Eigen::MatrixXd Sigma_Ht = promp.Sigma_w * H.transpose();  // D n x m
  Eigen::MatrixXd S = H * Sigma_Ht;
  S.diagonal() += R;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success) {
    error =
        fmt::format("the observations of '{}' have a singular innovation covariance", promp.name);
    return false;
  }
  const Eigen::MatrixXd K = ldlt.solve(Sigma_Ht.transpose()).transpose();  // D n x m
  out.mu_w = promp.mu_w + K * (y - H * promp.mu_w);
  Eigen::MatrixXd I_KH = -K * H;
  I_KH.diagonal().array() += 1.0;
  Eigen::MatrixXd Sigma = I_KH * promp.Sigma_w * I_KH.transpose();
  Sigma.noalias() += K * R.asDiagonal() * K.transpose();
  out.Sigma_w = 0.5 * (Sigma + Sigma.transpose());
  return true;
}

Expected<ProMP> condition(const ProMP& promp, const ViaPoint& via) {
  Workspace ws(promp.basis, promp.n_dofs);
  ProMP out = promp;
  std::string error;
  if (!condition_into(promp, via, ws, out, error)) return make_error(std::move(error));
  return out;
}

double standard_normal(std::mt19937_64& rng) {
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1.0; };  // [-1, 1)
  while (true) {
    const double u1 = uniform();
    const double u2 = uniform();
    const double s = u1 * u1 + u2 * u2;
    if (s > 0.0 && s < 1.0) return u1 * std::sqrt(-2.0 * std::log(s) / s);
  }
}

Eigen::MatrixXd sample_weights(const ProMP& promp, std::mt19937_64& rng, int count) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(promp.Sigma_w);
  const Eigen::VectorXd sd = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd A = eig.eigenvectors() * sd.asDiagonal();
  Eigen::MatrixXd eps(promp.n_weights(), count);
  for (Eigen::Index j = 0; j < eps.cols(); ++j)
    for (Eigen::Index i = 0; i < eps.rows(); ++i) eps(i, j) = standard_normal(rng);
  Eigen::MatrixXd out = A * eps;
  out.colwise() += promp.mu_w;
  return out;
}

Eigen::MatrixXd sample_trajectory(const ProMP& promp, const Eigen::VectorXd& phases,
                                  std::mt19937_64& rng, bool observation_noise) {
  ProMP sampled = promp;
  sampled.mu_w = sample_weights(promp, rng, 1).col(0);
  Eigen::MatrixXd traj = mean_trajectory(sampled, phases);
  if (observation_noise) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(promp.Sigma_obs);
    const Eigen::MatrixXd A =
        eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    Eigen::VectorXd e(promp.n_dofs);
    for (Eigen::Index t = 0; t < traj.rows(); ++t) {
      for (Eigen::Index d = 0; d < e.size(); ++d) e(d) = standard_normal(rng);
      traj.row(t) += (A * e).transpose();
    }
  }
  return traj;
}

Eigen::VectorXd linspace_phases(int n) {
  return Eigen::VectorXd::LinSpaced(std::max(n, 2), 0.0, 1.0);
}

}  // namespace mpg::promp
