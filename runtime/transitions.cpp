// SPDX-License-Identifier: Apache-2.0
// The executed plan (runtime/): velocity- and acceleration-continuous transitions through the
// derivative basis, undriven DOFs at rest on both sides of a transition, and time scaling by
// phase rate. Runs once after the search has chosen the sequence; docs/runtime.md has the
// equations.
#include "runtime/transitions.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "runtime/runtime.hpp"

namespace mpg::runtime {

namespace {

/// Std. dev. of the plan's observations (phase units): tighter than the search's sigma_y,
/// because a 500 Hz controller differentiates the positions three times (a position error e
/// at a transition reads as a jerk of about 3 e / dt^3 = 3.75e8 e).
constexpr double kPlanSigma = 1e-9;

/// A deep copy of a tree (iterative: trees are as deep as the depth budget) and its terminals
/// in sequence order, which the copy owns alone and may change.
struct CopiedTree {
  std::shared_ptr<TreeNode> root;
  std::vector<TreeNode*> leaves;
};

std::size_t count_leaves(const TreeNode& root) {
  return leaves(root).size();
}

/// Removes the non-terminals left without a terminal below them (their terminals were all
/// executed before a re-plan), bottom-up and without recursion.
void drop_empty(const std::shared_ptr<TreeNode>& root) {
  std::vector<std::pair<TreeNode*, bool>> stack{{root.get(), false}};
  while (!stack.empty()) {
    auto [n, visited] = stack.back();
    stack.pop_back();
    if (!visited) {
      stack.emplace_back(n, true);
      for (const TreePtr& c : n->children)
        if (c && c->code >= 0) stack.emplace_back(const_cast<TreeNode*>(c.get()), false);
      continue;
    }
    for (TreePtr& c : n->children)
      if (c && c->code >= 0 &&
          std::none_of(c->children.begin(), c->children.end(),
                       [](const TreePtr& g) { return g != nullptr; }))
        c.reset();
  }
}

CopiedTree copy_tree(const TreeNode& root) {
  auto make = [](const TreeNode& n) {
    auto c = std::make_shared<TreeNode>();
    c->symbol = n.symbol;
    c->code = n.code;
    c->terminal = n.terminal;
    c->attributes = n.attributes;
    c->children.resize(n.children.size());
    return c;
  };
  CopiedTree out;
  out.root = make(root);
  std::vector<std::pair<const TreeNode*, TreeNode*>> stack{{&root, out.root.get()}};
  while (!stack.empty()) {
    auto [from, to] = stack.back();
    stack.pop_back();
    if (from->code < 0) {
      out.leaves.push_back(to);
      continue;
    }
    for (std::size_t i = from->children.size(); i-- > 0;) {
      // Re-planning: the primitives executed before the current one are not part of the plan.
      if (!from->children[i] || from->children[i]->terminal.skipped >= 0) continue;
      auto c = make(*from->children[i]);
      stack.emplace_back(from->children[i].get(), c.get());
      to->children[i] = std::move(c);
    }
  }
  if (out.leaves.size() < count_leaves(root)) drop_empty(out.root);
  return out;
}

/// The velocity and acceleration (units/s, units/s^2, size D) at the end of a primitive that
/// runs `p` on `dofs` and holds the others: d^r/dt^r = (d^r/dz^r) / T^r.
void end_motion(const promp::ProMP& p, const std::vector<int>& dofs, Eigen::VectorXd& v,
                Eigen::VectorXd& a) {
  Eigen::MatrixXd phi(p.basis.n, 4);
  promp::basis_derivatives(p.basis, 1.0, 2, phi);
  const Eigen::Index n = p.basis.n;
  v = Eigen::VectorXd::Zero(p.n_dofs);
  a = Eigen::VectorXd::Zero(p.n_dofs);
  for (int d : dofs) {
    const auto w = p.mu_w.segment(static_cast<Eigen::Index>(d) * n, n);
    v[d] = phi.col(1).dot(w) / p.duration;
    a[d] = phi.col(2).dot(w) / (p.duration * p.duration);
  }
}

/// Appends the observations of derivative r at phase z of the DOFs `dofs`: the entries of the
/// D-vector `y` (phase units).
void observe(std::vector<promp::Observation>& rows, const std::vector<int>& dofs, double z, int r,
             const Eigen::VectorXd& y, double sigma = kPlanSigma) {
  for (int d : dofs) rows.push_back({d, z, r, y[d], sigma});
}

/// Where a velocity v (units/s) is farthest from the velocity distribution of `p` at phase 0
/// (Eq. 6) over `dofs`, in standard deviations, and that DOF.
std::pair<double, int> velocity_distance(const promp::ProMP& p, const std::vector<int>& dofs,
                                         const Eigen::VectorXd& v, double z) {
  const promp::Gaussian g = promp::derivative_distribution(p, z, 1);
  std::pair<double, int> worst{0.0, dofs.empty() ? 0 : dofs.front()};
  for (int d : dofs) {
    const double s = std::abs(v[d] - g.mean[d]) / std::sqrt(std::max(g.cov(d, d), 1e-300));
    if (s > worst.first) worst = {s, d};
  }
  return worst;
}

}  // namespace

double primitive_speed(const PrompSettings& settings, const std::string& name) {
  double f = settings.speed;
  for (const auto& [primitive, factor] : settings.speeds)
    if (primitive == name) f *= factor;
  return f;
}

TreePtr scale_plan(const TreeNode& tree, double factor) {
  CopiedTree copy = copy_tree(tree);
  for (TreeNode* leaf : copy.leaves) {
    TerminalState& ts = leaf->terminal;
    if (!ts.promp) continue;
    promp::ProMP p = *ts.promp;
    p.duration /= factor;
    ts.promp = std::make_shared<const promp::ProMP>(std::move(p));
  }
  return copy.root;
}

bool execute_plan(const Executable& exe, TreePtr& tree, const PrompSettings& s,
                  std::string& error) {
  if (!tree || !exe.library) return true;
  CopiedTree copy = copy_tree(*tree);
  const int D = exe.n_dofs;
  Eigen::VectorXd v = s.start_velocity.size() == D ? s.start_velocity : Eigen::VectorXd::Zero(D);
  Eigen::VectorXd a =
      s.start_acceleration.size() == D ? s.start_acceleration : Eigen::VectorXd::Zero(D);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(D);
  Eigen::VectorXd prev_end;  // where the previous primitive, as executed, ends
  std::vector<const SymbolInfo*> infos;
  for (TreeNode* leaf : copy.leaves) infos.push_back(&exe.symbols[leaf->symbol]);
  try {
    for (std::size_t k = 0; k < copy.leaves.size(); ++k) {
      const SymbolInfo& info = *infos[k];
      TerminalState& ts = copy.leaves[k]->terminal;
      if (!info.primitive) continue;
      const double speed = primitive_speed(s, info.name);
      const Eigen::VectorXd end = terminal_endpoint(info, ts);
      // It starts where its predecessor, as executed, ended: the positions join exactly even
      // where the predecessor could not meet its goal and come to rest at once.
      if (ts.started && prev_end.size() == D) ts.start = prev_end;
      promp::ProMP p = current_promp(info, ts);
      if (s.smooth && ts.started) {
        p = ts.shaped ? *ts.shaped : *info.primitive;
        p.duration /= speed;
        const double T = p.duration;
        const double z0 = ts.phase0;  // 0, or the current primitive's phase (re-planning)
        auto [sigmas, dof] = velocity_distance(p, info.dofs, v, z0);
        if (sigmas > s.velocity_n_std) {
          error = fmt::format(
              "the velocity at the transition into {} (primitive {} of the sequence) is {:.1f} σ "
              "from its velocity at phase {:.2f} (DOF {}: {:.4f} units/s)",
              info.name, k + 1, sigmas, z0, exe.dof_names[static_cast<std::size_t>(dof)], v[dof]);
          return false;
        }
        ts.conditionings.push_back({"transition_velocity", z0, v, sigmas});
        std::vector<promp::Observation> rows;
        observe(rows, info.dofs, z0, 0, ts.start);  // Eq. 5 at z = z0
        observe(rows, info.dofs, z0, 1, v * T);     // Psi-dot: dy/dz = v T
        // The current primitive's acceleration is free unless the state gives it.
        if (k > 0 || s.current.empty() || s.start_acceleration.size() == D)
          observe(rows, info.dofs, z0, 2, a * (T * T));  // d^2y/dz^2 = a T^2
        bool traversed = false;
        for (const Conditioning& c : ts.conditionings) traversed = traversed || c.is_traversed();
        if (!traversed) observe(rows, info.dofs, 1.0, 0, end);
        // Its targets and via points again, with the search's sigma_y (the shaped primitive
        // holds them, but its covariance there is what these rows condition against).
        for (const Conditioning& c : ts.conditionings)
          if (c.is_traversed()) observe(rows, info.dofs, c.phase, 0, c.point, s.sigma_y);
        // The DOFs the successor holds (or all, at the end of the plan) come to rest.
        std::vector<int> rest;
        const std::vector<int>* next = nullptr;
        for (std::size_t j = k + 1; j < copy.leaves.size() && !next; ++j)
          if (infos[j]->primitive) next = &infos[j]->dofs;
        for (int d : info.dofs)
          if (!next || std::find(next->begin(), next->end(), d) == next->end()) rest.push_back(d);
        observe(rows, rest, 1.0, 1, zero);
        observe(rows, rest, 1.0, 2, zero);
        std::string why;
        if (!promp::condition_on_rows(p, rows, kPlanSigma, p, why)) {
          error = fmt::format("conditioning '{}' on its transition failed: {}", info.name, why);
          return false;
        }
      } else {
        p.duration /= speed;
      }
      end_motion(p, info.dofs, v, a);
      ts.promp = std::make_shared<const promp::ProMP>(std::move(p));
      if (s.smooth) prev_end = terminal_endpoint(info, ts);
    }
  } catch (const EvalError& e) {
    error = e.message;
    return false;
  }
  tree = std::move(copy.root);
  return true;
}

}  // namespace mpg::runtime
