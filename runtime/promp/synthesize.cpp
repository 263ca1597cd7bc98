// SPDX-License-Identifier: Apache-2.0
// Synthetic continuous recordings (runtime/promp/): conditioned ProMP samples joined end to start.
#include "runtime/promp/synthesize.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace mpg::promp {

SyntheticRecording synthesize_recording(const Library& library, const std::vector<int>& sequence,
                                        const SynthesisOptions& options, std::mt19937_64& rng) {
  if (sequence.empty()) throw std::invalid_argument("synthesize_recording: empty sequence");
  const auto D = static_cast<Eigen::Index>(library.dof_names.size());
  std::vector<Eigen::MatrixXd> parts;
  SyntheticRecording out;
  Eigen::VectorXd state;
  Eigen::Index total = 1;
  out.boundaries.push_back(0);
  for (int k : sequence) {
    if (k < 0 || k >= static_cast<int>(library.primitives.size()))
      throw std::invalid_argument("synthesize_recording: primitive index out of range");
    const ProMP& p = library.primitives[static_cast<size_t>(k)];
    const double jitter =
        std::clamp(1.0 + options.duration_jitter * standard_normal(rng), 0.8, 1.2);
    const int T =
        std::max(2, static_cast<int>(std::lround(p.duration * jitter * options.rate)) + 1);
    if (state.size() == 0) state = position_distribution(p, 0.0).mean;
    ViaPoint via;
    via.z = 0.0;
    via.y = state;
    via.Sigma_y = 1e-12 * Eigen::MatrixXd::Identity(D, D);
    auto start_here = condition(p, via);
    const ProMP& q = start_here ? *start_here : p;
    Eigen::MatrixXd traj = sample_trajectory(q, linspace_phases(T), rng, false);
    traj.row(0) = state.transpose();
    state = traj.row(T - 1).transpose();
    total += T - 1;
    out.boundaries.push_back(total - 1);
    out.labels.push_back(k);
    parts.push_back(std::move(traj));
  }
  Segment& rec = out.recording;
  rec.primitive = "recording";
  rec.dof_names = library.dof_names;
  rec.demo.time =
      Eigen::VectorXd::LinSpaced(total, 0.0, static_cast<double>(total - 1) / options.rate);
  rec.demo.positions.resize(total, D);
  Eigen::Index at = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    const Eigen::Index skip = i == 0 ? 0 : 1;  // the join sample is the previous end
    const Eigen::Index n = parts[i].rows() - skip;
    rec.demo.positions.middleRows(at, n) = parts[i].bottomRows(n);
    at += n;
  }
  for (Eigen::Index t = 0; t < total; ++t)
    for (Eigen::Index d = 0; d < D; ++d)
      rec.demo.positions(t, d) += options.noise * standard_normal(rng);
  return out;
}

double adjusted_rand_index(const std::vector<int>& a, const std::vector<int>& b) {
  // The contingency table n_ij and its margins; C(n, 2) pairs of each.
  std::map<std::pair<int, int>, double> nij;
  std::map<int, double> ai, bj;
  for (std::size_t i = 0; i < a.size(); ++i) {
    nij[{a[i], b[i]}] += 1;
    ai[a[i]] += 1;
    bj[b[i]] += 1;
  }
  auto c2 = [](double n) { return n * (n - 1) / 2; };
  double index = 0, sa = 0, sb = 0;
  for (const auto& [k, v] : nij) index += c2(v);
  for (const auto& [k, v] : ai) sa += c2(v);
  for (const auto& [k, v] : bj) sb += c2(v);
  const double expected = sa * sb / c2(static_cast<double>(a.size()));
  const double max = (sa + sb) / 2;
  return max == expected ? 1.0 : (index - expected) / (max - expected);
}

}  // namespace mpg::promp
