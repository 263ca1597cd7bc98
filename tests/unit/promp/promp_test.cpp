// SPDX-License-Identifier: Apache-2.0
// Unit tests of the ProMP model (runtime/promp/promp.hpp, learn.hpp) against closed forms:
// ridge normal equations (Eq. 2), Eq. 5 with an explicit Phi, conditioning, Eq. 6 vs finite
// differences, sampling moments and learning from demonstrations of different lengths.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "runtime/promp/learn.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/promp/reachability.hpp"
#include "tests/unit/promp/test_helpers.hpp"

using namespace mpg::promp;
using mpg::promp::testing::random_promp;
using mpg::promp::testing::sine_demo;

namespace {

// Explicit block-diagonal Psi = I_D (x) f^T for a per-DOF feature vector f.
Eigen::MatrixXd explicit_psi(const Eigen::VectorXd& f, int D) {
  const Eigen::Index n = f.size();
  Eigen::MatrixXd Psi = Eigen::MatrixXd::Zero(D, D * n);
  for (int d = 0; d < D; ++d) Psi.block(d, d * n, 1, n) = f.transpose();
  return Psi;
}

Eigen::VectorXd phi_at(const Basis& b, double z) {
  Eigen::VectorXd phi(b.n);
  basis_values(b, z, phi);
  return phi;
}

double max_abs(const Eigen::MatrixXd& A) {
  return A.cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("ridge weights solve the normal equations", "[promp][learn]") {
  std::mt19937_64 rng(7);
  auto normal = [](std::mt19937_64& g) { return mpg::promp::standard_normal(g); };
  const Basis b = make_basis(BasisKind::Rbf, 8);
  Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0);
  const Eigen::MatrixXd Phi = basis_matrix(b, z);
  Eigen::MatrixXd tau(40, 3);
  for (Eigen::Index i = 0; i < tau.size(); ++i) tau.data()[i] = normal(rng);
  for (double lambda : {1e-6, 0.1, 3.0}) {
    const Eigen::MatrixXd W = ridge_weights(Phi, tau, lambda);
    const Eigen::MatrixXd A = Phi.transpose() * Phi + lambda * Eigen::MatrixXd::Identity(8, 8);
    const Eigen::MatrixXd expected = A.inverse() * Phi.transpose() * tau;
    CHECK(max_abs(W - expected) < 1e-6 * std::max(1.0, max_abs(expected)));
    // The gradient of ||Phi w - tau||^2 + lambda ||w||^2 vanishes at the optimum.
    CHECK(max_abs(Phi.transpose() * (Phi * W - tau) + lambda * W) <
          1e-8 * std::max(1.0, max_abs(W)));
  }
}

TEST_CASE("learned mu_w is the mean of the per-demonstration ridge weights", "[promp][learn]") {
  std::mt19937_64 rng(11);
  std::vector<Demonstration> demos;
  demos.reserve(6);
  for (int m = 0; m < 6; ++m) demos.push_back(sine_demo(2, 30 + 7 * m, 1.0 + 0.1 * m, 0.01, rng));
  LearnOptions opt;
  opt.basis = make_basis(BasisKind::Rbf, 6);
  opt.ridge_lambda = 0.05;
  auto p = learn_promp("s", demos, opt);
  REQUIRE(p.ok());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(12);
  for (const Demonstration& d : demos) {
    const Eigen::MatrixXd Phi = basis_matrix(opt.basis, phases_of(d.time));
    const Eigen::MatrixXd A =
        Phi.transpose() * Phi + opt.ridge_lambda * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::MatrixXd W = A.inverse() * Phi.transpose() * d.positions;
    mean.head(6) += W.col(0) / 6.0;
    mean.tail(6) += W.col(1) / 6.0;
  }
  CHECK(max_abs(p->mu_w - mean) < 1e-8);
  CHECK(p->n_demos == 6);
  CHECK(p->duration == Approx((1.0 + 1.1 + 1.2 + 1.3 + 1.4 + 1.5) / 6.0));
}

TEST_CASE("learning normalises time and keeps Sigma_w positive definite", "[promp][learn]") {
  std::mt19937_64 rng(3);
  std::vector<Demonstration> demos;
  // 3 demonstrations, 10 basis x 2 DOFs = 20 weights: the sample covariance is rank 2.
  demos.reserve(3);
  for (int m = 0; m < 3; ++m) demos.push_back(sine_demo(2, 25 + 20 * m, 0.8 + 0.6 * m, 0.002, rng));
  auto p = learn_promp("s", demos);
  REQUIRE(p.ok());
  CHECK(Eigen::LLT<Eigen::MatrixXd>(p->Sigma_w).info() == Eigen::Success);
  // The mean trajectory follows the shared shape in phase, whatever the lengths were.
  const Eigen::VectorXd z = linspace_phases(21);
  const Eigen::MatrixXd mean = mean_trajectory(*p, z);
  for (Eigen::Index t = 0; t < z.size(); ++t) {
    CHECK(mean(t, 1) == Approx(std::sin(3.0 * z(t) + 1) * 1.0 + 0.5).margin(0.15));
  }
  // Sigma_obs estimates the white noise (sd 0.002) from the fit residuals.
  CHECK(std::sqrt(p->Sigma_obs(0, 0)) < 0.004);
  CHECK(p->Sigma_obs(0, 1) == 0.0);
}

TEST_CASE("learning rejects bad demonstrations", "[promp][learn]") {
  std::mt19937_64 rng(5);
  CHECK_FALSE(learn_promp("x", {}).ok());
  std::vector<Demonstration> demos{sine_demo(2, 20, 1.0, 0.0, rng),
                                   sine_demo(3, 20, 1.0, 0.0, rng)};
  auto r = learn_promp("x", demos);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("primitive 'x'") && Catch::Contains("demonstration 2"));
  Demonstration one = sine_demo(1, 1, 1.0, 0.0, rng);
  one.time.resize(1);
  one.positions.resize(1, 1);
  one.time << 0.0;
  one.positions << 1.0;
  CHECK_FALSE(learn_promp("x", {one}).ok());
}

TEST_CASE("Eq. 5 matches the explicit feature matrix", "[promp][model]") {
  const ProMP p = random_promp(3, 7, 21);
  for (double z : {0.0, 0.4, 1.0}) {
    const Eigen::MatrixXd Psi = explicit_psi(phi_at(p.basis, z), 3);
    const Gaussian g = position_distribution(p, z);
    CHECK(max_abs(g.mean - Psi * p.mu_w) < 1e-12);
    CHECK(max_abs(g.cov - (Psi * p.Sigma_w * Psi.transpose() + p.Sigma_obs)) < 1e-12);
  }
}

TEST_CASE("velocity mean matches finite differences of the position mean", "[promp][model]") {
  const ProMP p = random_promp(4, 10, 99);
  const double h = 1e-6;
  for (double z : {0.1, 0.37, 0.5, 0.81}) {
    const Gaussian v = velocity_distribution(p, z);
    const Eigen::VectorXd fd =
        (position_distribution(p, z + h).mean - position_distribution(p, z - h).mean) / (2 * h) /
        p.duration;
    CHECK(max_abs(v.mean - fd) < 1e-5 * std::max(1.0, max_abs(fd)));
    // Eq. 6 covariance with the explicit derivative features.
    Eigen::VectorXd phi(p.basis.n), dphi(p.basis.n);
    basis_values_and_derivatives(p.basis, z, phi, dphi);
    const Eigen::MatrixXd dPsi = explicit_psi(dphi / p.duration, 4);
    CHECK(max_abs(v.cov - (dPsi * p.Sigma_w * dPsi.transpose() + p.Sigma_obs)) < 1e-10);
  }
}

TEST_CASE("conditioning with Sigma_y -> 0 passes through the via point", "[promp][condition]") {
  const ProMP p = random_promp(3, 8, 5);
  ViaPoint via;
  via.z = 0.63;
  via.y = Eigen::Vector3d(0.3, -1.2, 2.0);
  via.Sigma_y = 1e-12 * Eigen::MatrixXd::Identity(3, 3);
  auto c = condition(p, via);
  REQUIRE(c.ok());
  const Gaussian before = position_distribution(p, via.z);
  const Gaussian after = position_distribution(*c, via.z);
  CHECK(max_abs(after.mean - via.y) < 1e-6);
  for (int d = 0; d < 3; ++d) {
    CHECK(after.cov(d, d) < before.cov(d, d));
    CHECK(after.cov(d, d) - p.Sigma_obs(d, d) < 1e-6);  // only observation noise remains
  }
  // The closed form with an explicit Psi and a full inverse.
  const Eigen::MatrixXd Psi = explicit_psi(phi_at(p.basis, via.z), 3);
  const Eigen::MatrixXd S = via.Sigma_y + Psi * p.Sigma_w * Psi.transpose();
  const Eigen::MatrixXd K = p.Sigma_w * Psi.transpose() * S.inverse();
  CHECK(max_abs(c->mu_w - (p.mu_w + K * (via.y - Psi * p.mu_w))) < 1e-8);
  CHECK(max_abs(c->Sigma_w - (p.Sigma_w - K * Psi * p.Sigma_w)) < 1e-10);
  CHECK(max_abs(c->Sigma_w - c->Sigma_w.transpose()) == 0.0);
  // Far from the via point the variance stays close to the prior.
  CHECK(position_distribution(*c, 0.0).cov(0, 0) > 0.2 * position_distribution(p, 0.0).cov(0, 0));
}

TEST_CASE("conditioning with a covariance moves the mean part-way", "[promp][condition]") {
  const ProMP p = random_promp(2, 6, 8);
  const Gaussian prior = position_distribution(p, 0.5);
  ViaPoint via;
  via.z = 0.5;
  via.y = prior.mean + Eigen::Vector2d(1.0, 1.0);
  via.Sigma_y = prior.cov - p.Sigma_obs;  // equal to the prior spread of Phi w
  auto c = condition(p, via);
  REQUIRE(c.ok());
  const Gaussian post = position_distribution(*c, 0.5);
  // With Sigma_y equal to Psi Sigma_w Psi^T the posterior mean sits half-way (closed form).
  CHECK(max_abs(post.mean - (prior.mean + Eigen::Vector2d(0.5, 0.5))) < 1e-9);
}

TEST_CASE("conditioning on two via points is order independent", "[promp][condition]") {
  const ProMP p = random_promp(3, 10, 13);
  ViaPoint a, b;
  a.z = 0.2;
  a.y = Eigen::Vector3d(1.0, 0.0, -1.0);
  a.Sigma_y = 1e-3 * Eigen::MatrixXd::Identity(3, 3);
  b.z = 0.85;
  b.dofs = {0, 2};
  b.y = Eigen::Vector2d(-0.5, 0.5);
  b.Sigma_y = 1e-4 * Eigen::MatrixXd::Identity(2, 2);
  auto ab = condition(*condition(p, a), b);
  auto ba = condition(*condition(p, b), a);
  REQUIRE(ab.ok());
  REQUIRE(ba.ok());
  CHECK(max_abs(ab->mu_w - ba->mu_w) < 1e-8);
  CHECK(max_abs(ab->Sigma_w - ba->Sigma_w) < 1e-10);
}

TEST_CASE("conditioning a subset of DOFs pins only those DOFs", "[promp][condition]") {
  const ProMP p = random_promp(3, 8, 17);
  ViaPoint via;
  via.z = 1.0;
  via.dofs = {1};
  via.y = Eigen::VectorXd::Constant(1, 4.0);
  auto c = condition(p, via);  // Sigma_y empty: exactly zero
  REQUIRE(c.ok());
  const Gaussian post = position_distribution(*c, 1.0);
  CHECK(post.mean(1) == Approx(4.0).margin(1e-9));
  CHECK(post.cov(0, 0) > p.Sigma_obs(0, 0) + 1e-4);  // DOF 0 keeps most of its spread
}

TEST_CASE("in-place conditioning agrees with the allocating version", "[promp][condition]") {
  const ProMP p = random_promp(7, 20, 1);
  ViaPoint via;
  via.z = 0.5;
  via.y = Eigen::VectorXd::Constant(7, 0.25);
  via.Sigma_y = 1e-6 * Eigen::MatrixXd::Identity(7, 7);
  Workspace ws(p.basis, p.n_dofs);
  ProMP out = p;
  std::string error;
  REQUIRE(condition_into(p, via, ws, out, error));
  auto ref = condition(p, via);
  REQUIRE(ref.ok());
  CHECK(max_abs(out.mu_w - ref->mu_w) < 1e-12);
  ProMP aliased = p;
  REQUIRE(condition_into(aliased, via, ws, aliased, error));
  CHECK(max_abs(aliased.Sigma_w - ref->Sigma_w) < 1e-12);
}

TEST_CASE("conditioning reports bad via points", "[promp][condition]") {
  const ProMP p = random_promp(2, 5, 2, "pick_near");
  ViaPoint via;
  via.z = 0.5;
  via.y = Eigen::Vector3d(1, 2, 3);
  auto r = condition(p, via);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("pick_near") && Catch::Contains("size 3, expected 2"));
  via.y = Eigen::Vector2d(1, 2);
  via.z = 1.5;
  CHECK_FALSE(condition(p, via).ok());
  via.z = 0.5;
  via.dofs = {0, 5};
  CHECK_FALSE(condition(p, via).ok());
  via.dofs = {};
  via.y(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(condition(p, via).ok());
  // Pinning the same point twice with zero noise leaves a singular innovation.
  via.y = Eigen::Vector2d(1, 2);
  ProMP q = p;
  q.Sigma_obs.setZero();
  auto once = condition(q, via);
  REQUIRE(once.ok());
  CHECK_FALSE(condition(*once, via).ok());
}

TEST_CASE("sampled weights have the ProMP's moments", "[promp][sample]") {
  const ProMP p = random_promp(2, 4, 31);
  std::mt19937_64 rng(2024);
  const int N = 40000;
  const Eigen::MatrixXd W = sample_weights(p, rng, N);
  const Eigen::VectorXd mean = W.rowwise().mean();
  const Eigen::MatrixXd centred = W.colwise() - mean;
  const Eigen::MatrixXd cov = centred * centred.transpose() / (N - 1);
  const double sd = std::sqrt(p.Sigma_w.diagonal().maxCoeff());
  CHECK(max_abs(mean - p.mu_w) < 5.0 * sd / std::sqrt(N));
  CHECK(max_abs(cov - p.Sigma_w) < 0.05 * p.Sigma_w.diagonal().maxCoeff());
  const Eigen::MatrixXd traj = sample_trajectory(p, linspace_phases(11), rng, true);
  CHECK(traj.rows() == 11);
  CHECK(traj.cols() == 2);
  CHECK(traj.allFinite());
}

TEST_CASE("reachability uses n standard deviations of Eq. 5", "[promp][reachable]") {
  const ProMP p = random_promp(2, 6, 77);
  const Gaussian g = position_distribution(p, 0.3);
  const Eigen::Vector2d sd(std::sqrt(g.cov(0, 0)), std::sqrt(g.cov(1, 1)));
  CHECK(reachable_at(p, 0.3, g.mean));
  CHECK(reachable_at(p, 0.3, g.mean + 1.9 * sd));
  CHECK_FALSE(reachable_at(p, 0.3, g.mean + Eigen::Vector2d(2.1 * sd(0), 0.0)));
  CHECK(reachable_at(p, 0.3, g.mean + Eigen::Vector2d(2.1 * sd(0), 0.0), {}, 3.0));
  CHECK(reachable_at(p, 0.3, Eigen::VectorXd::Constant(1, g.mean(1)), {1}));
  // The best phase of a point on the mean trajectory is where it was taken.
  const auto z = best_reachable_phase(p, position_distribution(p, 0.7).mean);
  REQUIRE(z.has_value());
  CHECK(*z == Approx(0.7).margin(0.011));
  CHECK_FALSE(best_reachable_phase(p, Eigen::Vector2d(1e3, 1e3)).has_value());
}

TEST_CASE("pinning one ProMP 1,000 times keeps Sigma_w positive definite", "[promp][condition]") {
  // sigma_y = 1e-6 as in the runtime; the pins cycle over five phases on both DOFs, so most of
  // them add almost no information and Sigma_w shrinks towards sigma_y^2 / pins there.
  ProMP p = random_promp(2, 8, 21);
  Workspace ws(p.basis, p.n_dofs);
  ViaPoint via;
  via.Sigma_y = 1e-12 * Eigen::MatrixXd::Identity(2, 2);
  std::mt19937_64 rng(4);
  const double phases[] = {0.0, 1.0, 0.5, 0.25, 0.75};
  std::string error;
  int indefinite = 0;
  for (int pin = 0; pin < 1000; ++pin) {
    via.z = phases[pin % 5];
    via.y = Eigen::Vector2d(0.1 * (pin % 7), -0.2);
    REQUIRE(condition_into(p, via, ws, p, error));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(p.Sigma_w, Eigen::EigenvaluesOnly);
    if (!(eig.eigenvalues().minCoeff() > 0.0)) ++indefinite;
  }
  CHECK(indefinite == 0);
  CHECK(p.Sigma_w.allFinite());
  CHECK(max_abs(p.Sigma_w - p.Sigma_w.transpose()) == 0.0);
  // Still conditioned where it was pinned last (phase 0.75 on 0.1 (999 % 7), -0.2).
  const Gaussian g = position_distribution(p, 0.75);
  CHECK(std::abs(g.mean(1) + 0.2) < 1e-4);
}

TEST_CASE("standard_normal is the polar method on the raw 64-bit outputs", "[promp][sample]") {
  // mt19937_64's output sequence is fixed by the C++ standard, so the draws are too: the same
  // transform computed here from the raw outputs gives the same numbers, on any library.
  std::mt19937_64 a(99), b(99);
  for (int draw = 0; draw < 1000; ++draw) {
    double expect = 0.0;
    while (true) {
      const double u1 = std::ldexp(static_cast<double>(b() >> 11), -52) - 1.0;
      const double u2 = std::ldexp(static_cast<double>(b() >> 11), -52) - 1.0;
      const double s = u1 * u1 + u2 * u2;
      if (s > 0.0 && s < 1.0) {
        expect = u1 * std::sqrt(-2.0 * std::log(s) / s);
        break;
      }
    }
    REQUIRE(standard_normal(a) == expect);
  }
  // Moments of 200,000 draws: mean 0 and variance 1, within 5 standard errors.
  std::mt19937_64 rng(7);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = standard_normal(rng);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  CHECK(std::abs(sum / n) < 5.0 / std::sqrt(n));
  CHECK(std::abs(sum2 / n - 1.0) < 5.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(sum4 / n - 3.0) < 5.0 * std::sqrt(96.0 / n));  // Var(x^4) = 105 - 9
}

TEST_CASE("conditioning a 1-DOF ProMP on a velocity: closed form and Eq. 6 after it",
          "[promp][condition]") {
  // One DOF, three weights: Sigma_w = diag(s), the row h = dphi/dz(z) is a vector of three, so
  // the posterior mean is mu + s .* h (y - h mu) / (sum s h^2 + sigma^2), written out here.
  ProMP p;
  p.name = "one";
  p.basis = make_basis(BasisKind::Rbf, 3);
  p.n_dofs = 1;
  p.duration = 2.0;
  p.mu_w = Eigen::Vector3d(0.1, 0.4, -0.2);
  p.Sigma_w = Eigen::Vector3d(0.3, 0.2, 0.5).asDiagonal();
  p.Sigma_obs = Eigen::MatrixXd::Constant(1, 1, 1e-8);
  const double z = 0.25, y = 0.7, sigma = 1e-3;  // y: dq/dz, i.e. 0.35 units/s at T = 2 s
  Eigen::MatrixXd d(3, 4);
  basis_derivatives(p.basis, z, 1, d);
  const Eigen::Vector3d h = d.col(1);
  const Eigen::Vector3d s(0.3, 0.2, 0.5);
  const double innovation = y - h.dot(p.mu_w);
  const double S = (s.array() * h.array() * h.array()).sum() + sigma * sigma;
  const Eigen::Vector3d expected = p.mu_w + (s.array() * h.array()).matrix() * (innovation / S);
  ProMP joint;
  std::string error;
  REQUIRE(condition_on_rows(p, {{0, z, 1, y}}, sigma, joint, error));
  CHECK(max_abs(joint.mu_w - expected) < 1e-12);
  // The same through the single via point path with derivative = 1.
  ViaPoint via;
  via.z = z;
  via.derivative = 1;
  via.y = Eigen::VectorXd::Constant(1, y);
  via.Sigma_y = Eigen::MatrixXd::Constant(1, 1, sigma * sigma);
  auto single = condition(p, via);
  REQUIRE(single.ok());
  CHECK(max_abs(single->mu_w - expected) < 1e-12);
  CHECK(max_abs(single->Sigma_w - joint.Sigma_w) < 1e-12);
  // Eq. 6 of the result: the velocity at z is y / T with a variance near sigma^2 / T^2.
  const Gaussian v = derivative_distribution(joint, z, 1);
  CHECK(v.mean[0] == Approx(y / p.duration).margin(1e-5));
  CHECK(v.cov(0, 0) - p.Sigma_obs(0, 0) < 2 * sigma * sigma / (p.duration * p.duration));
}

TEST_CASE("joint conditioning on several rows equals conditioning on them one by one",
          "[promp][condition]") {
  const ProMP p = random_promp(2, 8, 21);
  const std::vector<Observation> rows = {
      {0, 0.0, 0, 0.3}, {0, 0.0, 1, -0.2}, {1, 0.0, 2, 0.5}, {1, 1.0, 0, -0.4}, {0, 1.0, 1, 0.0}};
  const double sigma = 1e-2;
  ProMP joint;
  std::string error;
  REQUIRE(condition_on_rows(p, rows, sigma, joint, error));
  ProMP chain = p;
  Workspace ws(p.basis, p.n_dofs);
  for (const Observation& o : rows) {
    ViaPoint via;
    via.z = o.z;
    via.derivative = o.derivative;
    via.dofs = {o.dof};
    via.y = Eigen::VectorXd::Constant(1, o.y);
    via.Sigma_y = Eigen::MatrixXd::Constant(1, 1, sigma * sigma);
    REQUIRE(condition_into(chain, via, ws, chain, error));
  }
  CHECK(max_abs(joint.mu_w - chain.mu_w) < 1e-8);
  CHECK(max_abs(joint.Sigma_w - chain.Sigma_w) < 1e-10);
  CHECK_FALSE(condition_on_rows(p, {{2, 0.5, 0, 0.0}}, sigma, joint, error));  // DOF 2 of 2
  CHECK(error.find("invalid") != std::string::npos);
  CHECK_FALSE(condition_on_rows(p, {{0, 1.5, 0, 0.0}}, sigma, joint, error));  // phase > 1
}
