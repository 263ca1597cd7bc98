// SPDX-License-Identifier: Apache-2.0
// bench_promp: timings of the ProMP hot paths (runtime/promp/): conditioning a 7-DOF x 20-basis
// ProMP on one via point, and learning from 100 demonstrations. Median of many repetitions.
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "runtime/promp/learn.hpp"
#include "runtime/promp/promp.hpp"

using namespace mpg::promp;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
double median_us(int reps, F&& f) {
  std::vector<double> t;
  t.reserve(static_cast<size_t>(reps));
  for (int r = 0; r < reps; ++r) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[static_cast<size_t>(reps / 2)];
}

std::vector<Demonstration> make_demos(int count, int dofs, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Demonstration> demos;
  for (int m = 0; m < count; ++m) {
    const int T = 80 + static_cast<int>(rng() % 41);  // 80..120 samples, different lengths
    Demonstration d;
    d.time = Eigen::VectorXd::LinSpaced(T, 0.0, 2.0 + 0.2 * normal(rng));
    d.positions.resize(T, dofs);
    const double gain = 1.0 + 0.1 * normal(rng);
    for (int t = 0; t < T; ++t) {
      const double z = static_cast<double>(t) / (T - 1);
      for (int k = 0; k < dofs; ++k)
        d.positions(t, k) = gain * std::sin(2.0 * z + k) + 0.002 * normal(rng);
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

}  // namespace

int main() {
  std::mt19937_64 rng(42);
  const int D = 7, N = 20;
  LearnOptions opt;
  opt.basis = make_basis(BasisKind::Rbf, N);
  const std::vector<Demonstration> demos = make_demos(100, D, rng);

  ProMP learned;
  const double learn_us =
      median_us(30, [&] { learned = std::move(learn_promp("bench", demos, opt)).value(); });

  ViaPoint via;
  via.z = 0.6;
  via.y = position_distribution(learned, 0.6).mean + Eigen::VectorXd::Constant(D, 0.05);
  via.Sigma_y = 1e-6 * Eigen::MatrixXd::Identity(D, D);
  Workspace ws(learned.basis, D);
  ProMP out = learned;
  std::string error;
  const double cond_ws_us = median_us(2000, [&] {
    if (!condition_into(learned, via, ws, out, error)) std::abort();
  });
  const double cond_alloc_us = median_us(2000, [&] {
    auto c = condition(learned, via);
    if (!c) std::abort();
  });
  Gaussian g;
  const double eq5_us = median_us(20000, [&] { position_distribution(learned, 0.37, ws, g); });

  fmt::print("bench_promp (D = {}, n = {} basis/DOF, {} weights; median of repetitions)\n", D, N,
             D * N);
  fmt::print("  learn from 100 demonstrations (80-120 samples): {:10.1f} us\n", learn_us);
  fmt::print("  condition on one via point (workspace):        {:10.1f} us\n", cond_ws_us);
  fmt::print("  condition on one via point (allocating):       {:10.1f} us\n", cond_alloc_us);
  fmt::print("  Eq. 5 position distribution at one phase:      {:10.2f} us\n", eq5_us);
  return 0;
}
