// SPDX-License-Identifier: Apache-2.0
// The simulated robot of the example data generator (tools/gen_promp_data/, mpg::promp_sim):
// minimum-jerk segments of a 7-DOF arm with a 1-DOF hand, and the example learning settings.
#include "tools/gen_promp_data/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "runtime/promp/promp.hpp"

namespace mpg::gen {

const std::vector<std::string>& dof_names() {
  static const std::vector<std::string> kNames = {"arm_1", "arm_2", "arm_3", "arm_4",
                                                  "arm_5", "arm_6", "arm_7", "hand"};
  return kNames;
}

std::vector<promp::Category> categories() {
  return {{"arm", {0, 1, 2, 3, 4, 5, 6}, 0.5}, {"hand", {7}, 0.3}};
}

promp::LearnOptions learn_options() {
  promp::LearnOptions options;
  options.basis = promp::make_basis(promp::BasisKind::Rbf, kBasis);
  return options;
}

double min_jerk(double s) {
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

promp::Segment simulate(const std::string& name, const PrimitiveSpec& spec, Eigen::VectorXd& state,
                        double& clock, std::mt19937_64& rng) {
  auto normal = [](std::mt19937_64& g) { return promp::standard_normal(g); };
  Eigen::VectorXd goal = state;
  if (spec.arm) {
    for (int j = 0; j < 7; ++j) goal(j) = spec.goal(j) + spec.goal_sd * normal(rng);
  } else {
    goal(7) = spec.goal(0) + spec.goal_sd * normal(rng);
  }
  const double duration = spec.duration * std::clamp(1.0 + 0.08 * normal(rng), 0.8, 1.2);
  const int T = static_cast<int>(std::lround(duration * kRate)) + 1;
  const double bump_gain = 1.0 + 0.2 * normal(rng);
  promp::Segment seg;
  seg.primitive = name;
  seg.dof_names = dof_names();
  seg.demo.time.resize(T);
  seg.demo.positions.resize(T, kDofs);
  for (int k = 0; k < T; ++k) {
    const double tau = static_cast<double>(k) / (T - 1);
    Eigen::VectorXd q = state + (goal - state) * min_jerk(tau);
    if (spec.arm) {
      const double sn = std::sin(std::numbers::pi * tau);
      q.head(7) += bump_gain * sn * sn * spec.bump;
    }
    for (int d = 0; d < kDofs; ++d) q(d) += kNoise * normal(rng);
    seg.demo.time(k) = clock + tau * duration;
    seg.demo.positions.row(k) = q.transpose();
  }
  clock += duration;
  state = goal;
  return seg;
}

}  // namespace mpg::gen
