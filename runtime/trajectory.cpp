// SPDX-License-Identifier: Apache-2.0
// The executed trajectory (runtime/): the primitives of a sequence in time, on one global grid,
// with derivatives from the basis derivatives d^r phi / d z^r over T^r and the Eq. 5 band.
#include "runtime/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "runtime/builtins.hpp"
#include "runtime/output.hpp"
#include "runtime/runtime.hpp"

namespace mpg::runtime {

PlanSampler::PlanSampler(const Executable& exe, const TreeNode& tree) : n_dofs_(exe.n_dofs) {
  int n = 1;
  for (const TreeNode* leaf : leaves(tree)) {
    const SymbolInfo& info = exe.symbols[leaf->symbol];
    if (!info.primitive) continue;
    Segment s;
    s.promp = &current_promp(info, leaf->terminal);
    s.dofs = &info.dofs;
    s.driven.assign(static_cast<std::size_t>(n_dofs_), !leaf->terminal.started);
    for (int d : info.dofs) s.driven[static_cast<std::size_t>(d)] = true;
    s.held = leaf->terminal.started ? leaf->terminal.start : Eigen::VectorXd::Zero(n_dofs_);
    s.t0 = duration_;
    s.z0 = leaf->terminal.phase0;
    duration_ += (1.0 - s.z0) * s.promp->duration;
    n = std::max(n, s.promp->basis.n);
    segments_.push_back(std::move(s));
  }
  phi_.resize(n, 4);
  tmp_.resize(n);
}

std::size_t PlanSampler::segment_at(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double x, const Segment& s) { return x < s.t0; });
  return it == segments_.begin() ? 0 : static_cast<std::size_t>(it - segments_.begin()) - 1;
}

void PlanSampler::sample(std::size_t k, double t, int order, Eigen::Ref<Eigen::MatrixXd> out) {
  const Segment& s = segments_[k];
  const promp::ProMP& p = *s.promp;
  const Eigen::Index n = p.basis.n;
  const double T = p.duration;
  const double z = std::clamp(s.z0 + (t - s.t0) / T, 0.0, 1.0);
  auto phi = phi_.topRows(n);
  promp::basis_derivatives(p.basis, z, order, phi);
  double scale[4] = {1.0, 1.0 / T, 1.0 / (T * T), 1.0 / (T * T * T)};  // dz/dt = 1 / T
  for (int d = 0; d < n_dofs_; ++d) {
    if (!s.driven[static_cast<std::size_t>(d)]) {
      out(d, 0) = s.held[d];
      for (int r = 1; r <= order; ++r) out(d, r) = 0.0;
      continue;
    }
    const auto w = p.mu_w.segment(static_cast<Eigen::Index>(d) * n, n);
    for (int r = 0; r <= order; ++r) out(d, r) = phi.col(r).dot(w) * scale[r];
  }
}

void PlanSampler::band(std::size_t k, double t, Eigen::Ref<Eigen::VectorXd> sigma) {
  const Segment& s = segments_[k];
  const promp::ProMP& p = *s.promp;
  const Eigen::Index n = p.basis.n;
  const double z = std::clamp(s.z0 + (t - s.t0) / p.duration, 0.0, 1.0);
  auto phi = phi_.col(0).head(n);
  promp::basis_values(p.basis, z, phi);
  auto tmp = tmp_.head(n);
  for (int d = 0; d < n_dofs_; ++d) {
    if (!s.driven[static_cast<std::size_t>(d)]) {
      sigma[d] = 0.0;  // held exactly: no spread
      continue;
    }
    const Eigen::Index o = static_cast<Eigen::Index>(d) * n;
    tmp.noalias() = p.Sigma_w.block(o, o, n, n) * phi;
    sigma[d] = std::sqrt(std::max(phi.dot(tmp) + p.Sigma_obs(d, d), 0.0));  // Eq. 5
  }
}

std::vector<double> time_grid(double duration, double dt) {
  std::vector<double> t;
  if (!(dt > 0.0) || !(duration >= 0.0)) return t;
  const auto n = static_cast<std::size_t>(std::floor(duration / dt + 1e-9));
  t.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i) t.push_back(static_cast<double>(i) * dt);
  if (t.back() < duration - 1e-9 * dt) t.push_back(duration);
  return t;
}

Trajectory build_trajectory(const Executable& exe, const TreeNode& tree, double dt, bool bands) {
  Trajectory tr;
  PlanSampler plan(exe, tree);
  const int D = exe.n_dofs;
  tr.duration = plan.duration();
  for (std::size_t k = 0; k < plan.segments(); ++k)
    tr.segment_start.push_back(plan.segment_start(k));
  if (plan.segments() > 0) tr.t = time_grid(plan.duration(), dt);
  const auto rows = static_cast<Eigen::Index>(tr.t.size());
  tr.mean.resize(rows, D);
  tr.velocity.resize(rows, D);
  tr.acceleration.resize(rows, D);
  if (bands) tr.sigma.resize(rows, D);
  tr.segment.resize(tr.t.size());
  Eigen::MatrixXd state(D, 3);
  Eigen::VectorXd sigma(D);
  std::size_t k = 0;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double t = tr.t[static_cast<std::size_t>(i)];
    while (k + 1 < plan.segments() && t >= plan.segment_start(k + 1)) ++k;
    plan.sample(k, t, 2, state);
    tr.mean.row(i) = state.col(0).transpose();
    tr.velocity.row(i) = state.col(1).transpose();
    tr.acceleration.row(i) = state.col(2).transpose();
    if (bands) {
      plan.band(k, t, sigma);
      tr.sigma.row(i) = sigma.transpose();
    }
    tr.segment[static_cast<std::size_t>(i)] = static_cast<int>(k);
  }
  tr.jumps = transition_jumps(exe, tree);
  return tr;
}

}  // namespace mpg::runtime
