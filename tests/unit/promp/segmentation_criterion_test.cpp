// SPDX-License-Identifier: Apache-2.0
// Unit tests of the segmentation's K criterion (runtime/promp/segmentation_model.hpp): the
// exact start-conditioned ProMP density against a direct multivariate normal, and the Bayesian
// evidence (Normal-inverse-Wishart marginal) against a numeric integral and the chain rule, and
// the composite BIC's Fisher information and score covariance against central differences.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "runtime/promp/basis.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/promp/segmentation_em.hpp"
#include "runtime/promp/segmentation_model.hpp"
#include "runtime/promp/synthesize.hpp"

using namespace mpg::promp;

namespace {

// ln N(x; m, C) by a Cholesky factor of the dense C.
double log_normal(const Eigen::VectorXd& x, const Eigen::VectorXd& m, const Eigen::MatrixXd& C) {
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  REQUIRE(llt.info() == Eigen::Success);
  const Eigen::VectorXd z = llt.matrixL().solve(x - m);
  const Eigen::MatrixXd L = llt.matrixL();
  const double log_det = 2.0 * L.diagonal().array().log().sum();
  return -0.5 * (static_cast<double>(x.size()) * std::log(2.0 * M_PI) + log_det + z.squaredNorm());
}

// The conditional N(y_{1:} | y_0) of y ~ N(mean, C), formed explicitly (Schur complement).
double direct_conditional(const Eigen::VectorXd& y, const Eigen::VectorXd& mean,
                          const Eigen::MatrixXd& C) {
  const Eigen::Index T = y.size();
  const Eigen::VectorXd c = C.col(0).tail(T - 1);
  const Eigen::VectorXd m = mean.tail(T - 1) + c * (y(0) - mean(0)) / C(0, 0);
  const Eigen::MatrixXd S = C.bottomRightCorner(T - 1, T - 1) - c * c.transpose() / C(0, 0);
  return log_normal(y.tail(T - 1), m, S);
}

}  // namespace

TEST_CASE("the exact start-conditioned density is the direct multivariate normal's",
          "[promp][segment]") {
  std::mt19937_64 rng(17);
  for (const int n : {3, 6}) {
    for (const Eigen::Index T : {Eigen::Index{9}, Eigen::Index{40}}) {
      const Basis basis = make_basis(BasisKind::Rbf, n);
      Eigen::VectorXd time(T);
      for (Eigen::Index t = 0; t < T; ++t) time(t) = 0.3 + 0.01 * static_cast<double>(t * t + t);
      const Eigen::MatrixXd Phi = basis_matrix(basis, phases_of(time));
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd mu(n);
      for (int i = 0; i < n; ++i) {
        mu(i) = standard_normal(rng);
        L(i, i) = 0.2 + std::abs(standard_normal(rng));
        for (int j = 0; j < i; ++j) L(i, j) = 0.5 * standard_normal(rng);
      }
      for (const double sigma2 : {1e-6, 0.04}) {
        const Eigen::MatrixXd C =
            Phi * L * L.transpose() * Phi.transpose() + sigma2 * Eigen::MatrixXd::Identity(T, T);
        // A sample of the model, and one far from it (a wrong primitive).
        Eigen::VectorXd w(n), y(T), far(T);
        for (int i = 0; i < n; ++i) w(i) = standard_normal(rng);
        y = Phi * (mu + L * w);
        for (Eigen::Index t = 0; t < T; ++t) {
          y(t) += std::sqrt(sigma2) * standard_normal(rng);
          far(t) = y(t) + 0.3 * std::sin(static_cast<double>(t));
        }
        for (const Eigen::VectorXd& x : {y, far}) {
          const double want = direct_conditional(x, Phi * mu, C);
          // As the second DOF of a recording that has other samples around the segment.
          Eigen::VectorXd t_all(T + 3);
          t_all << 0.0, 0.1, time, time(T - 1) + 0.5;
          Eigen::MatrixXd q = Eigen::MatrixXd::Constant(T + 3, 2, 7.0);
          q.col(1).segment(2, T) = x;
          const auto st =
              segmentation_detail::segment_stats(Demonstration{t_all, q}, 2, T + 1, basis);
          const double got =
              segmentation_detail::conditioned_block_log_density(st, 1, mu, L, sigma2);
          CHECK(got == Approx(want).epsilon(1e-7).margin(1e-6));
        }
      }
    }
  }
}

namespace {

// ln of a multivariate Student-t density with nu degrees of freedom, location m, scale S.
double log_student_t(const Eigen::VectorXd& x, const Eigen::VectorXd& m, const Eigen::MatrixXd& S,
                     double nu) {
  const auto d = static_cast<double>(x.size());
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const Eigen::MatrixXd L = llt.matrixL();
  const double delta = llt.matrixL().solve(x - m).squaredNorm();
  return std::lgamma((nu + d) / 2.0) - std::lgamma(nu / 2.0) - d / 2.0 * std::log(nu * M_PI) -
         L.diagonal().array().log().sum() - (nu + d) / 2.0 * std::log1p(delta / nu);
}

// The NIW marginal as the product of the posterior predictives p(x_i | x_1..x_{i-1}), each a
// Student-t (the chain rule; the posterior updated one point at a time).
double chain_rule_marginal(const Eigen::MatrixXd& X, Eigen::VectorXd mu, double kappa,
                           Eigen::MatrixXd Lambda, double nu) {
  const auto d = static_cast<double>(X.rows());
  double sum = 0.0;
  for (Eigen::Index i = 0; i < X.cols(); ++i) {
    const double dof = nu - d + 1.0;
    sum += log_student_t(X.col(i), mu, Lambda * (kappa + 1.0) / (kappa * dof), dof);
    const Eigen::VectorXd e = X.col(i) - mu;
    Lambda += kappa / (kappa + 1.0) * e * e.transpose();
    mu = (kappa * mu + X.col(i)) / (kappa + 1.0);
    kappa += 1.0;
    nu += 1.0;
  }
  return sum;
}

}  // namespace

TEST_CASE("the NIW evidence is the numeric integral over mean and variance", "[promp][segment]") {
  // d = 1: p(X) = int int prod_i N(x_i; mu, v) N(mu; mu0, v / kappa0) IG(v; nu0 / 2, Lambda_0 / 2)
  // dmu dv, by the trapezoid rule over mu and ln v, in log space.
  Eigen::MatrixXd X(1, 5);
  X << 0.3, -0.1, 0.45, 0.2, 0.05;
  const double mu0 = 0.5, kappa0 = 0.7, Lambda_0 = 0.2, nu0 = 3.0;
  std::vector<double> logs;
  const int nv = 1500, nm = 1500;
  const double lv_lo = -12.0, lv_hi = 6.0, dlv = (lv_hi - lv_lo) / nv;
  double dmu_sum = 0.0;
  for (int a = 0; a <= nv; ++a) {
    const double lv = lv_lo + a * dlv, v = std::exp(lv), sd = std::sqrt(v);
    const double lo = -0.1 - 12.0 * sd, hi = 0.5 + 12.0 * sd, dmu = (hi - lo) / nm;
    const double log_ig = nu0 / 2.0 * std::log(Lambda_0 / 2.0) - std::lgamma(nu0 / 2.0) -
                          (nu0 / 2.0 + 1.0) * lv - Lambda_0 / (2.0 * v);
    for (int b = 0; b <= nm; ++b) {
      const double mu = lo + b * dmu;
      double l = log_ig + lv + std::log(dmu * dlv);  // dv = v d ln v
      if (a == 0 || a == nv) l += std::log(0.5);
      if (b == 0 || b == nm) l += std::log(0.5);
      l += -0.5 * std::log(2.0 * M_PI * v / kappa0) - 0.5 * kappa0 * (mu - mu0) * (mu - mu0) / v;
      for (Eigen::Index i = 0; i < X.cols(); ++i)
        l += -0.5 * std::log(2.0 * M_PI * v) - 0.5 * (X(0, i) - mu) * (X(0, i) - mu) / v;
      logs.push_back(l);
    }
    dmu_sum += dmu;
  }
  const double top = *std::max_element(logs.begin(), logs.end());
  double sum = 0.0;
  for (double l : logs) sum += std::exp(l - top);
  const double numeric = top + std::log(sum);
  const double closed = segmentation_detail::niw_log_marginal(
      X, Eigen::VectorXd::Constant(1, mu0), kappa0, Eigen::MatrixXd::Constant(1, 1, Lambda_0), nu0);
  CHECK(closed == Approx(numeric).margin(1e-4));
  CHECK(dmu_sum > 0.0);
}

TEST_CASE("the NIW evidence is the chain rule of its Student-t predictives", "[promp][segment]") {
  std::mt19937_64 rng(3);
  for (const int d : {1, 2, 4}) {
    Eigen::MatrixXd X(d, 7);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = 1.0 + 0.3 * standard_normal(rng);
    Eigen::VectorXd mu0(d);
    Eigen::MatrixXd A(d, d);
    for (int i = 0; i < d; ++i) mu0(i) = standard_normal(rng);
    for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = standard_normal(rng);
    const Eigen::MatrixXd Lambda_0 =
        0.1 * A * A.transpose() + 0.05 * Eigen::MatrixXd::Identity(d, d);
    const double nu0 = d + 1.5, kappa0 = 0.01;
    CHECK(segmentation_detail::niw_log_marginal(X, mu0, kappa0, Lambda_0, nu0) ==
          Approx(chain_rule_marginal(X, mu0, kappa0, Lambda_0, nu0)).epsilon(1e-10));
  }
}

namespace {

// Model `base` with DOF d's block of theta (dof_sandwich's coordinates) moved by h along
// coordinate j: mu_w,d, then Sigma_w,dd along e_a e_b^T + e_b e_a^T (e_a e_a^T for a = b), then
// Sigma_obs,dd.
segmentation_detail::Model moved(const segmentation_detail::Context& ctx,
                                 const segmentation_detail::Model& base, Eigen::Index d,
                                 Eigen::Index j, double h) {
  const Basis& basis = ctx.options->learn.basis;
  const Eigen::Index n = basis.n, D = ctx.D;
  ProMP p;
  p.basis = basis;
  p.n_dofs = static_cast<int>(D);
  p.mu_w = base.mu_w;
  p.Sigma_w = Eigen::MatrixXd::Zero(D * n, D * n);
  for (Eigen::Index e = 0; e < D; ++e) {
    const Eigen::MatrixXd& L = base.chol_w[static_cast<size_t>(e)];
    p.Sigma_w.block(e * n, e * n, n, n) = L * L.transpose();
  }
  p.Sigma_obs = base.sigma_obs.asDiagonal();
  if (j < n) {
    p.mu_w(d * n + j) += h;
  } else if (j == n + n * (n + 1) / 2) {
    p.Sigma_obs(d, d) += h;
  } else {
    Eigen::Index i = n;
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = a; b < n; ++b, ++i)
        if (i == j) {
          p.Sigma_w(d * n + a, d * n + b) += h;
          if (a != b) p.Sigma_w(d * n + b, d * n + a) += h;
        }
  }
  segmentation_detail::Model m = base;
  segmentation_detail::set_phase_model(ctx, p, m);
  return m;
}

}  // namespace

TEST_CASE("the composite BIC's H and J are the numeric Fisher information and score covariance",
          "[promp][segment]") {
  auto lib = load_library(std::string(MPG_SOURCE_DIR) + "/examples/tictactoe/tictactoe.promp.json");
  REQUIRE(lib.ok());
  std::mt19937_64 rng(3);
  SynthesisOptions so;
  so.noise = 0.002;
  std::vector<Segment> in;
  for (const auto& turn : {std::vector<std::string>{"pick_far", "close", "place_right", "open"},
                           std::vector<std::string>{"pick_near", "close", "place_left", "open"}})
    for (int copy = 0; copy < 3; ++copy) {
      std::vector<int> seq(turn.size());
      std::transform(turn.begin(), turn.end(), seq.begin(),
                     [&](const std::string& name) { return lib->index_of(name); });
      in.push_back(synthesize_recording(*lib, seq, so, rng).recording);
    }
  SegmentationOptions options;
  auto ctx = segmentation_detail::prepare(in, options);
  REQUIRE(ctx.ok());
  std::mt19937_64 starts(1);
  segmentation_detail::Solution s = segmentation_detail::initial_solution(*ctx, 4, starts);
  std::vector<segmentation_detail::Model> models;
  REQUIRE(segmentation_detail::m_step(*ctx, s, 4, models));
  // The label with the most segments; its segments and weights w_s = samples / (M - 1).
  std::vector<int> count(4, 0);
  for (const auto& row : s.labels)
    for (int l : row) ++count[static_cast<size_t>(l)];
  const int label = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  REQUIRE(count[static_cast<size_t>(label)] >= 3);
  const Eigen::Index n = options.learn.basis.n, q = n + n * (n + 1) / 2 + 1, M = ctx->phases.size();
  const segmentation_detail::Model& model = models[static_cast<size_t>(label)];
  for (const Eigen::Index d : {Eigen::Index{0}, ctx->D - 1}) {
    Eigen::MatrixXd H, J;
    segmentation_detail::dof_sandwich(*ctx, s, model, label, d, H, J);
    REQUIRE(H.rows() == q);
    // Central differences of the model's per-phase mean and variance (for H) and of
    // segment_score, the EM's own score (for J), per coordinate.
    std::vector<Eigen::MatrixXd> dE;     // per segment: (M - 1) x q
    Eigen::MatrixXd dlogv(M - 1, q);     // d ln var
    std::vector<Eigen::VectorXd> grads;  // per segment: q
    std::vector<double> w;
    std::vector<std::pair<size_t, size_t>> members;
    for (size_t r = 0; r < s.labels.size(); ++r)
      for (size_t i = 0; i < s.labels[r].size(); ++i)
        if (s.labels[r][i] == label) members.emplace_back(r, i);
    for (const auto& [r, i] : members) {
      dE.emplace_back(M - 1, q);
      grads.emplace_back(q);
      w.push_back(static_cast<double>(s.bounds[r][i + 1] - s.bounds[r][i]) /
                  static_cast<double>(M - 1));
    }
    for (Eigen::Index j = 0; j < q; ++j) {
      // Steps: 1e-6 units for the means, 1e-6 of the mean weight variance for Sigma_w,dd and
      // 1e-4 of Sigma_obs,dd for the noise.
      const double h = j < n       ? 1e-6
                       : j < q - 1 ? 1e-6 * model.chol_w[static_cast<size_t>(d)].squaredNorm() /
                                         static_cast<double>(n)
                                   : 1e-4 * model.sigma_obs(d);
      const auto up = moved(*ctx, model, d, j, h), down = moved(*ctx, model, d, j, -h);
      for (Eigen::Index m = 1; m < M; ++m)
        dlogv(m - 1, j) = (std::log(down.inv_var(m, d)) - std::log(up.inv_var(m, d))) / (2 * h);
      for (size_t k = 0; k < members.size(); ++k) {
        const auto [r, i] = members[k];
        const Eigen::Index a = s.bounds[r][i], b = s.bounds[r][i + 1];
        const double c_up =
            segmentation_detail::interpolate(*ctx->recs[r].demo, a, b, 0.0)(d) - up.mean(0, d);
        const double c_down =
            segmentation_detail::interpolate(*ctx->recs[r].demo, a, b, 0.0)(d) - down.mean(0, d);
        for (Eigen::Index m = 1; m < M; ++m)
          dE[k](m - 1, j) = (up.mean(m, d) + up.G[static_cast<size_t>(m)](d) * c_up -
                             down.mean(m, d) - down.G[static_cast<size_t>(m)](d) * c_down) /
                            (2 * h);
        grads[k](j) = (segmentation_detail::segment_score(*ctx, up, r, a, b, false) -
                       segmentation_detail::segment_score(*ctx, down, r, a, b, false)) /
                      (2 * h);
      }
    }
    Eigen::MatrixXd H_num = Eigen::MatrixXd::Zero(q, q), J_num = Eigen::MatrixXd::Zero(q, q);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(q);
    const auto N = static_cast<double>(members.size());
    for (size_t k = 0; k < members.size(); ++k) {
      for (Eigen::Index m = 1; m < M; ++m) {
        const double var = 1.0 / model.inv_var(m, d);
        H_num += w[k] * (dE[k].row(m - 1).transpose() * dE[k].row(m - 1) / var +
                         0.5 * dlogv.row(m - 1).transpose() * dlogv.row(m - 1));
      }
      mean += grads[k] / N;
    }
    for (const auto& g : grads) J_num += (g - mean) * (g - mean).transpose() * N / (N - 1.0);
    CHECK((H - H_num).norm() <= 1e-4 * H_num.norm());
    CHECK((J - J_num).norm() <= 1e-4 * J_num.norm());
    CHECK(J_num.norm() > 0.0);
  }
}
