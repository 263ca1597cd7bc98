// SPDX-License-Identifier: Apache-2.0
// Learning ProMPs (runtime/promp/, Eq. 2-3): ridge weights per demonstration, their mean and
// regularised covariance, and Sigma_obs from the fit residuals.
#include "runtime/promp/learn.hpp"

#include <fmt/format.h>
#include <cmath>

namespace mpg::promp {

Eigen::VectorXd phases_of(const Eigen::VectorXd& time) {
  const Eigen::Index T = time.size();
  if (T < 2) return Eigen::VectorXd::Zero(T);
  const double t0 = time(0);
  const double span = time(T - 1) - t0;
  return (time.array() - t0) / span;
}

DemoFit fit_demonstration(const Demonstration& demo, const LearnOptions& options) {
  const Eigen::Index D = demo.positions.cols(), n = options.basis.n;
  const Eigen::Index T = demo.positions.rows();
  DemoFit fit;
  fit.duration = demo.time(T - 1) - demo.time(0);
  const Eigen::MatrixXd Phi = basis_matrix(options.basis, phases_of(demo.time));
  const Eigen::MatrixXd w = ridge_weights(Phi, demo.positions, options.ridge_lambda);  // Eq. 2
  fit.w.resize(D * n);
  for (Eigen::Index d = 0; d < D; ++d) fit.w.segment(d * n, n) = w.col(d);
  fit.residual_ss = (demo.positions - Phi * w).colwise().squaredNorm().transpose();
  fit.samples = T;
  return fit;
}

ProMP promp_from_fits(const std::string& name, const std::vector<const DemoFit*>& fits,
                      const LearnOptions& options) {
  const Eigen::Index dn = fits.front()->w.size(), n = options.basis.n;
  const Eigen::Index D = dn / n;
  const auto M = static_cast<Eigen::Index>(fits.size());
  Eigen::MatrixXd W(dn, M);  // column m: stacked weights of demonstration m
  Eigen::VectorXd residual_ss = Eigen::VectorXd::Zero(D);
  Eigen::Index residual_count = 0;
  double duration_sum = 0.0;
  for (Eigen::Index m = 0; m < M; ++m) {
    const DemoFit& fit = *fits[static_cast<size_t>(m)];
    duration_sum += fit.duration;
    W.col(m) = fit.w;
    residual_ss += fit.residual_ss;
    residual_count += fit.samples;
  }
  ProMP p;
  p.name = name;
  p.basis = options.basis;
  p.n_dofs = static_cast<int>(D);
  p.duration = duration_sum / static_cast<double>(M);
  p.n_demos = static_cast<int>(M);
  p.mu_w = W.rowwise().mean();  // Eq. 3
  const Eigen::MatrixXd centred = W.colwise() - p.mu_w;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(dn, dn);
  if (M > 1) S.noalias() = centred * centred.transpose() / static_cast<double>(M - 1);
  const double kappa = std::max(options.sigma_w_shrinkage * S.trace() / static_cast<double>(dn),
                                options.sigma_w_floor);
  p.Sigma_w = S;
  p.Sigma_w.diagonal().array() += kappa;
  p.Sigma_obs = Eigen::MatrixXd::Zero(D, D);
  p.Sigma_obs.diagonal() =
      (residual_ss / static_cast<double>(residual_count)).array() + options.sigma_obs_floor;
  return p;
}

Expected<ProMP> learn_promp(const std::string& name, const std::vector<Demonstration>& demos,
                            const LearnOptions& options) {
  if (auto bad = check_basis(options.basis)) {
    return make_error(fmt::format("primitive '{}': {}", name, *bad));
  }
  if (demos.empty()) return make_error(fmt::format("primitive '{}': no demonstrations", name));
  const Eigen::Index D = demos.front().positions.cols();
  if (D < 1) return make_error(fmt::format("primitive '{}': demonstrations have zero DOFs", name));
  std::vector<DemoFit> fits;
  fits.reserve(demos.size());
  for (size_t m = 0; m < demos.size(); ++m) {
    const Demonstration& demo = demos[m];
    const Eigen::Index T = demo.positions.rows();
    if (demo.positions.cols() != D) {
      return make_error(fmt::format("primitive '{}': demonstration {} has {} DOFs, expected {}",
                                    name, m + 1, demo.positions.cols(), D));
    }
    if (demo.time.size() != T) {
      return make_error(
          fmt::format("primitive '{}': demonstration {} has {} timestamps for {} samples", name,
                      m + 1, demo.time.size(), T));
    }
    if (T < 2) {
      return make_error(fmt::format(
          "primitive '{}': demonstration {} has {} sample(s), needs at least 2", name, m + 1, T));
    }
    if (!demo.positions.allFinite() || !demo.time.allFinite()) {
      return make_error(
          fmt::format("primitive '{}': demonstration {} has non-finite values", name, m + 1));
    }
    for (Eigen::Index t = 1; t < T; ++t) {
      if (!(demo.time(t) > demo.time(t - 1))) {
        return make_error(fmt::format(
            "primitive '{}': demonstration {}: time is not strictly increasing at sample {}", name,
            m + 1, t + 1));
      }
    }
    fits.push_back(fit_demonstration(demo, options));
  }
  std::vector<const DemoFit*> views;
  views.reserve(fits.size());
  for (const DemoFit& f : fits) views.push_back(&f);
  return promp_from_fits(name, views, options);
}

}  // namespace mpg::promp
