// SPDX-License-Identifier: Apache-2.0
// The effective number of parameters of the segmentation's tempered likelihood, per label
// (runtime/promp/): the composite-likelihood dimension d* = tr(H^+ J) of Varin, Reid & Firth
// (2011) and Gao & Song (2010), for the composite BIC that chooses K (docs/segmentation.md,
// "Choosing K").
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "runtime/promp/segmentation_em.hpp"
#include "util/threads.hpp"

namespace mpg::promp::segmentation_detail {

namespace {

// d(phi^T Sigma psi) / d theta for the coordinates theta of a symmetric n x n Sigma: one per
// (a <= b), the basis matrix e_a e_b^T + e_b e_a^T off the diagonal and e_a e_a^T on it.
void add_sym_grad(const Eigen::VectorXd& phi, const Eigen::VectorXd& psi, double scale,
                  Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index n = phi.size();
  Eigen::Index i = 0;
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = a; b < n; ++b, ++i)
      out(i) += scale * (a == b ? phi(a) * psi(a) : phi(a) * psi(b) + phi(b) * psi(a));
}

// One DOF of one label at one phase m >= 1: the conditional mean's derivatives E = mu_m +
// g_m (tau_0 - mu_0) = P + c Q (c = tau_0 - mu_0) and the log-variance's derivative B, over
// theta = (mu_w,d [n], Sigma_w,dd [n (n + 1) / 2], Sigma_obs,dd [1]); and the phase's variance.
struct PhaseGrad {
  Eigen::VectorXd P, Q, B;
  double var = 1.0;
};

// The derivatives of the model of fit_model (segmentation_model.cpp) for DOF block (mu, Sigma,
// sigma2) at phase z_m, with phi0 the basis at phase 0.
PhaseGrad phase_grad(const Eigen::VectorXd& phi, const Eigen::VectorXd& phi0,
                     const Eigen::MatrixXd& Sigma, double sigma2) {
  const Eigen::Index n = phi.size(), q = n + n * (n + 1) / 2 + 1;
  PhaseGrad g{Eigen::VectorXd::Zero(q), Eigen::VectorXd::Zero(q), Eigen::VectorXd::Zero(q), 1.0};
  const double S_00 = phi0.dot(Sigma * phi0) + sigma2, S_z0 = phi.dot(Sigma * phi0),
               S_zz = phi.dot(Sigma * phi);
  const double raw = S_z0 / S_00, gain = std::clamp(raw, 0.0, 1.0);
  const bool free_gain = raw > 0.0 && raw < 1.0;  // clamped: d gain = 0
  g.var = std::max(S_zz - 2.0 * gain * S_z0 + gain * gain * S_00 + sigma2, 1e-12);
  // E: d/d mu = phi - gain phi0; d/d (Sigma, sigma2) = c d gain.
  g.P.head(n) = phi - gain * phi0;
  auto sig = [n](Eigen::VectorXd& v) { return v.segment(n, n * (n + 1) / 2); };
  if (free_gain) {
    Eigen::VectorXd dg = Eigen::VectorXd::Zero(n * (n + 1) / 2);
    add_sym_grad(phi, phi0, 1.0 / S_00, dg);
    add_sym_grad(phi0, phi0, -gain / S_00, dg);
    sig(g.Q) = dg;
    g.Q(q - 1) = -gain / S_00;
  }
  // var = S_zz - 2 gain S_z0 + gain^2 S_00 + sigma2; d var / d gain = 0 where the gain is free
  // (it minimises var), and d gain = 0 where it is clamped, so in both cases:
  Eigen::VectorXd dv = Eigen::VectorXd::Zero(n * (n + 1) / 2);
  add_sym_grad(phi, phi, 1.0, dv);
  add_sym_grad(phi, phi0, -2.0 * gain, dv);
  add_sym_grad(phi0, phi0, gain * gain, dv);
  sig(g.B) = dv / g.var;
  g.B(q - 1) = (gain * gain + 1.0) / g.var;
  return g;
}

// tr(H^+ J) for symmetric H (pseudo-inverse over eigenvalues above 1e-10 of the largest).
double trace_pinv_product(const Eigen::MatrixXd& H, const Eigen::MatrixXd& J) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double cut = 1e-10 * std::max(lambda.maxCoeff(), 0.0);
  const Eigen::MatrixXd& U = eig.eigenvectors();
  double tr = 0.0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (lambda(i) > cut) tr += U.col(i).dot(J * U.col(i)) / lambda(i);
  return tr;
}

// The label's segments at the M phases (Y, M x D) and their weights w_s = samples / (M - 1).
void label_segments(const Context& ctx, const Solution& s, int label,
                    std::vector<Eigen::MatrixXd>& Y, std::vector<double>& w) {
  const Eigen::Index M = ctx.phases.size();
  for (size_t r = 0; r < s.labels.size(); ++r)
    for (size_t i = 0; i < s.labels[r].size(); ++i) {
      if (s.labels[r][i] != label) continue;
      const Eigen::Index a = s.bounds[r][i], b = s.bounds[r][i + 1];
      Eigen::MatrixXd y(M, ctx.D);
      for (Eigen::Index m = 0; m < M; ++m)
        y.row(m) = interpolate(*ctx.recs[r].demo, a, b, ctx.phases(m));
      Y.push_back(std::move(y));
      w.push_back(static_cast<double>(b - a) / static_cast<double>(M - 1));
    }
}

// H and J of DOF d (dof_sandwich) from the label's resampled segments.
void sandwich(const Context& ctx, const Model& model, const std::vector<Eigen::MatrixXd>& Y,
              const std::vector<double>& w, Eigen::Index d, Eigen::MatrixXd& H,
              Eigen::MatrixXd& J) {
  const Basis& basis = ctx.options->learn.basis;
  const Eigen::Index n = basis.n, M = ctx.phases.size(), q = n + n * (n + 1) / 2 + 1;
  const auto ds = static_cast<size_t>(d);
  Eigen::VectorXd phi0(n), phi(n);
  basis_values(basis, 0.0, phi0);
  const Eigen::MatrixXd Sigma = model.chol_w[ds] * model.chol_w[ds].transpose();
  std::vector<PhaseGrad> grads;
  for (Eigen::Index m = 1; m < M; ++m) {
    basis_values(basis, ctx.phases(m), phi);
    grads.push_back(phase_grad(phi, phi0, Sigma, model.sigma_obs(d)));
  }
  // Fisher H = sum_s w_s sum_m (a a^T / var + B B^T / 2) with a = P + c_s Q: the sums over the
  // segments enter as s_j = sum_s w_s c_s^j. The scores g_s for J.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  std::vector<Eigen::VectorXd> scores;
  for (size_t k = 0; k < Y.size(); ++k) {
    const double c = Y[k](0, d) - model.mean(0, d);
    s0 += w[k];
    s1 += w[k] * c;
    s2 += w[k] * c * c;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(q);
    for (Eigen::Index m = 1; m < M; ++m) {
      const PhaseGrad& pg = grads[static_cast<size_t>(m - 1)];
      const double r = Y[k](m, d) - model.mean(m, d) - model.G[static_cast<size_t>(m)](d) * c;
      g += (r / pg.var) * (pg.P + c * pg.Q) + 0.5 * (r * r / pg.var - 1.0) * pg.B;
    }
    scores.push_back(w[k] * g);
  }
  H = Eigen::MatrixXd::Zero(q, q);
  for (const PhaseGrad& pg : grads)
    H += (s0 * pg.P * pg.P.transpose() + s1 * (pg.P * pg.Q.transpose() + pg.Q * pg.P.transpose()) +
          s2 * pg.Q * pg.Q.transpose()) /
             pg.var +
         0.5 * s0 * pg.B * pg.B.transpose();
  J = Eigen::MatrixXd::Zero(q, q);
  const auto N = static_cast<double>(scores.size());
  if (scores.size() < 2) return;
  Eigen::VectorXd mean_score = Eigen::VectorXd::Zero(q);
  for (const auto& g : scores) mean_score += g / N;
  for (const auto& g : scores) J += (g - mean_score) * (g - mean_score).transpose();
  J *= N / (N - 1.0);
}

// d* of one label: per DOF block tr(H^+ J), plus 3 (the duration's mean and spread, an
// untempered likelihood, and pi). One segment: J cannot be estimated; w rank(H) per block, the
// value for a correctly specified likelihood.
double label_dimension(const Context& ctx, const Solution& s, const Model& model, int label) {
  std::vector<Eigen::MatrixXd> Y;
  std::vector<double> w;
  label_segments(ctx, s, label, Y, w);
  double dim = 3.0;
  Eigen::MatrixXd H, J;
  for (Eigen::Index d = 0; d < ctx.D; ++d) {
    sandwich(ctx, model, Y, w, d, H, J);
    if (Y.size() >= 2) {
      dim += trace_pinv_product(H, J);
      continue;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
    const double cut = 1e-10 * std::max(eig.eigenvalues().maxCoeff(), 0.0);
    dim += w.front() * static_cast<double>((eig.eigenvalues().array() > cut).count());
  }
  return dim;
}

}  // namespace

void dof_sandwich(const Context& ctx, const Solution& s, const Model& model, int label,
                  Eigen::Index d, Eigen::MatrixXd& H, Eigen::MatrixXd& J) {
  std::vector<Eigen::MatrixXd> Y;
  std::vector<double> w;
  label_segments(ctx, s, label, Y, w);
  sandwich(ctx, model, Y, w, d, H, J);
}

std::vector<double> effective_parameters(const Context& ctx, const Solution& s,
                                         const std::vector<Model>& models) {
  std::vector<char> used(models.size(), 0);
  for (const auto& row : s.labels)
    for (int l : row) used[static_cast<size_t>(l)] = 1;
  std::vector<double> dims(models.size(), 0.0);
  parallel_for(static_cast<unsigned>(models.size()), [&](unsigned k) {
    if (used[k]) dims[k] = label_dimension(ctx, s, models[k], static_cast<int>(k));
  });
  return dims;
}

}  // namespace mpg::promp::segmentation_detail
