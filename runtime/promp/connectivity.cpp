// SPDX-License-Identifier: Apache-2.0
// Connectibility of primitives (runtime/promp/, Sec. 6): the per-DOF interval approximation of
// the ellipsoid overlap, the demonstrated threshold and the Con sets.
#include "runtime/promp/connectivity.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace mpg::promp {

double interval_overlap(double c_a, double s_a, double c_b, double s_b, double n_std) {
  const double lo_a = c_a - n_std * s_a, hi_a = c_a + n_std * s_a;
  const double lo_b = c_b - n_std * s_b, hi_b = c_b + n_std * s_b;
  const double len_a = hi_a - lo_a;
  if (!(len_a > 0.0)) return (c_a >= lo_b && c_a <= hi_b) ? 1.0 : 0.0;
  const double inter = std::max(0.0, std::min(hi_a, hi_b) - std::max(lo_a, lo_b));
  return std::clamp(inter / len_a, 0.0, 1.0);
}

double transition_overlap(const ProMP& from, const ProMP& to, const std::vector<int>& dofs,
                          double n_std) {
  const Gaussian end = position_distribution(from, 1.0);  // E_T(theta_i)
  const Gaussian start = position_distribution(to, 0.0);  // E_1(theta_j)
  double overlap = 1.0;
  for (int d : dofs) {
    const double s_a = std::sqrt(std::max(0.0, end.cov(d, d)));
    const double s_b = std::sqrt(std::max(0.0, start.cov(d, d)));
    overlap = std::min(overlap, interval_overlap(end.mean(d), s_a, start.mean(d), s_b, n_std));
  }
  return overlap;
}

bool Connectivity::subject(int i, int j) const {
  const auto& a = categories[static_cast<size_t>(i)];
  const auto& b = categories[static_cast<size_t>(j)];
  return std::any_of(a.begin(), a.end(),
                     [&](int c) { return std::find(b.begin(), b.end(), c) != b.end(); });
}

bool Connectivity::connectible(int i, int j) const {
  return subject(i, j) && overlap(i, j) >= epsilon;
}

bool Connectivity::sequence_connectible(const std::vector<int>& seq, size_t* bad_from,
                                        size_t* bad_to) const {
  for (size_t c = 0; c < category_names.size(); ++c) {
    std::optional<size_t> prev;
    for (size_t k = 0; k < seq.size(); ++k) {
      const auto& cats = categories[static_cast<size_t>(seq[k])];
      if (std::find(cats.begin(), cats.end(), static_cast<int>(c)) == cats.end()) continue;
      if (prev && !connectible(seq[*prev], seq[k])) {
        if (bad_from) *bad_from = *prev;
        if (bad_to) *bad_to = k;
        return false;
      }
      prev = k;
    }
  }
  return true;
}

std::vector<std::pair<int, int>> demonstrated_pairs(
    const std::vector<std::vector<int>>& demos, const std::vector<std::vector<int>>& categories) {
  std::vector<std::pair<int, int>> out;
  std::set<std::pair<int, int>> seen;
  int n_categories = 0;
  for (const auto& cats : categories)
    for (int c : cats) n_categories = std::max(n_categories, c + 1);
  for (const auto& demo : demos) {
    for (int c = 0; c < n_categories; ++c) {
      int prev = -1;
      for (int p : demo) {
        const auto& cats = categories[static_cast<size_t>(p)];
        if (std::find(cats.begin(), cats.end(), c) == cats.end()) continue;
        if (prev >= 0 && seen.insert({prev, p}).second) out.emplace_back(prev, p);
        prev = p;
      }
    }
  }
  return out;
}

Expected<Connectivity> compute_connectivity(const Library& library,
                                            const std::vector<std::vector<int>>& demos,
                                            const ConnectivityOptions& options) {
  if (library.categories.empty()) {
    return make_error(
        "the library defines no categories, so no primitive is subject to connectivity");
  }
  if (!std::isfinite(options.alpha) || options.alpha <= 0.0) {
    return make_error(fmt::format("alpha must be finite and > 0, got {}", options.alpha));
  }
  if (!std::isfinite(options.n_std) || options.n_std <= 0.0) {
    return make_error(fmt::format("n-std must be finite and > 0, got {}", options.n_std));
  }
  const int P = static_cast<int>(library.primitives.size());
  for (const auto& demo : demos)
    for (int p : demo)
      if (p < 0 || p >= P)
        return make_error(fmt::format("demonstration refers to primitive #{}", p));

  Connectivity rel;
  rel.primitives = library.names();
  rel.alpha = options.alpha;
  rel.n_std = options.n_std;
  for (const Category& c : library.categories) rel.category_names.push_back(c.name);
  for (const ProMP& p : library.primitives) {
    rel.psi_vel.push_back(psi_vel(p));                                                    // Eq. 7
    rel.categories.push_back(assign_categories(rel.psi_vel.back(), library.categories));  // Eq. 8
  }
  rel.overlap = Eigen::MatrixXd::Constant(P, P, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < P; ++i) {
    for (int j = 0; j < P; ++j) {
      if (!rel.subject(i, j)) continue;
      std::set<int> dofs;  // DOFs of every category the two share
      for (int c : rel.categories[static_cast<size_t>(i)]) {
        const auto& cj = rel.categories[static_cast<size_t>(j)];
        if (std::find(cj.begin(), cj.end(), c) == cj.end()) continue;
        const auto& cd = library.categories[static_cast<size_t>(c)].dofs;
        dofs.insert(cd.begin(), cd.end());
      }
      rel.overlap(i, j) = transition_overlap(
          library.primitives[static_cast<size_t>(i)], library.primitives[static_cast<size_t>(j)],
          std::vector<int>(dofs.begin(), dofs.end()), options.n_std);
    }
  }
  if (options.epsilon) {
    rel.epsilon = *options.epsilon;
  } else {
    const auto pairs = demonstrated_pairs(demos, rel.categories);
    if (pairs.empty()) {
      return make_error(
          "the demonstrations contain no consecutive pair of the same category, "
          "so epsilon cannot be derived (give it explicitly)");
    }
    double min_overlap = std::numeric_limits<double>::infinity();
    for (const auto& [i, j] : pairs) {
      if (rel.overlap(i, j) < min_overlap) {
        min_overlap = rel.overlap(i, j);
        rel.min_pair_from = i;
        rel.min_pair_to = j;
      }
    }
    rel.epsilon = options.alpha * min_overlap;
  }
  rel.con_forward.assign(static_cast<size_t>(P), {});
  rel.con_backward.assign(static_cast<size_t>(P), {});
  for (int i = 0; i < P; ++i) {
    for (int j = 0; j < P; ++j) {
      if (!rel.connectible(i, j)) continue;
      rel.con_forward[static_cast<size_t>(i)].push_back(j);
      rel.con_backward[static_cast<size_t>(j)].push_back(i);
    }
  }
  return rel;
}

}  // namespace mpg::promp
