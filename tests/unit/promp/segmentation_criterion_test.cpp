// SPDX-License-Identifier: Apache-2.0
// Unit tests of the segmentation's K criterion (runtime/promp/segmentation_model.hpp): the
// exact start-conditioned ProMP density against a direct multivariate normal, and the Bayesian
// evidence (Normal-inverse-Wishart marginal) against a numeric integral and the chain rule.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "runtime/promp/basis.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/promp/segmentation_model.hpp"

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
