// SPDX-License-Identifier: Apache-2.0
// Shared fixtures of the ProMP unit tests (tests/unit/promp/): seeded random ProMPs and
// demonstrations with known structure.
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>

#include "runtime/promp/learn.hpp"
#include "runtime/promp/promp.hpp"

namespace mpg::promp::testing {

/// A ProMP with random mu_w and a random well-conditioned SPD Sigma_w (seeded).
inline ProMP random_promp(int n_dofs, int n_basis, unsigned seed, std::string name = "p") {
  std::mt19937_64 rng(seed);
  auto normal = [](std::mt19937_64& g) { return mpg::promp::standard_normal(g); };
  ProMP p;
  p.name = std::move(name);
  p.basis = make_basis(BasisKind::Rbf, n_basis);
  p.n_dofs = n_dofs;
  p.duration = 2.0;
  const Eigen::Index K = p.n_weights();
  p.mu_w.resize(K);
  for (Eigen::Index i = 0; i < K; ++i) p.mu_w(i) = normal(rng);
  Eigen::MatrixXd A(K, K);
  for (Eigen::Index i = 0; i < K; ++i)
    for (Eigen::Index j = 0; j < K; ++j) A(i, j) = normal(rng);
  p.Sigma_w =
      0.01 * A * A.transpose() / static_cast<double>(K) + 0.01 * Eigen::MatrixXd::Identity(K, K);
  p.Sigma_obs = 1e-4 * Eigen::MatrixXd::Identity(n_dofs, n_dofs);
  p.n_demos = 10;
  return p;
}

/// A demonstration of `samples` points over `duration` seconds: smooth sinusoids per DOF plus
/// white noise of standard deviation `noise`.
inline Demonstration sine_demo(int n_dofs, int samples, double duration, double noise,
                               std::mt19937_64& rng) {
  auto normal = [](std::mt19937_64& g) { return mpg::promp::standard_normal(g); };
  Demonstration d;
  d.time = Eigen::VectorXd::LinSpaced(samples, 0.0, duration);
  d.positions.resize(samples, n_dofs);
  const double amp = 1.0 + 0.1 * normal(rng);
  for (int t = 0; t < samples; ++t) {
    const double z = d.time(t) / duration;
    for (int k = 0; k < n_dofs; ++k) {
      d.positions(t, k) = amp * std::sin(3.0 * z + k) + 0.5 * k + noise * normal(rng);
    }
  }
  return d;
}

}  // namespace mpg::promp::testing
