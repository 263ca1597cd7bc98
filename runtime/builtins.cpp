// SPDX-License-Identifier: Apache-2.0
// Builtins (runtime/): intrinsics and the ProMP builtins of the sequencing scheme. reachable()
// checks a transition point at the primitive's start and conditions the start on it; traverse()
// scans phases for the best one and conditions there; evaluating a terminal pins its start and
// keeps its goal (the shaped end). See docs/runtime.md for the semantics.
#include "runtime/builtins.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace mpg::runtime {

const promp::ProMP& current_promp(const SymbolInfo& info, const TerminalState& state) {
  return state.promp ? *state.promp : state.shaped ? *state.shaped : *info.primitive;
}

namespace {
const promp::ProMP& shaped_promp(const SymbolInfo& info, const TerminalState& state) {
  return state.shaped ? *state.shaped : *info.primitive;
}
}  // namespace

Eigen::VectorXd terminal_endpoint(const SymbolInfo& info, const TerminalState& state) {
  promp::Gaussian g = promp::position_distribution(current_promp(info, state), 1.0);
  hold_undriven(info, state, g.mean);
  return g.mean;
}

namespace {

/// Where a point is farthest from the primitive at phase z, in standard deviations.
struct Distance {
  double sigmas = 0.0;
  int dof = 0;
};

/// Only the marginal of each selected DOF is needed: mean_d = phi^T mu_w[d], var_d =
/// phi^T Sigma_w[d, d] phi + Sigma_obs(d, d) (Eq. 5 per DOF block), O(n^2) per DOF. `phi` holds
/// the basis values at the phase; `tmp` is scratch of size n (no allocation in the scan).
Distance distance_at(const promp::ProMP& p, const Eigen::Ref<const Eigen::VectorXd>& phi,
                     const Eigen::VectorXd& y, const std::vector<int>& dofs, Eigen::VectorXd& tmp) {
  const Eigen::Index n = p.basis.n;
  Distance d{-1.0, 0};
  for (int k : dofs) {
    Eigen::Index o = static_cast<Eigen::Index>(k) * n;
    double mean = phi.dot(p.mu_w.segment(o, n));
    tmp.noalias() = p.Sigma_w.block(o, o, n, n) * phi;
    double var = phi.dot(tmp) + p.Sigma_obs(k, k);
    double s = std::abs(y[k] - mean) / std::sqrt(std::max(var, 1e-300));
    if (s > d.sigmas) d = {s, k};
  }
  return d;
}

/// The basis values at the phases 0, 1/(m-1), …, 1 (row k: phase k/(m-1)), cached per thread
/// for the last basis and phase count asked for (a library almost always has one basis).
const Eigen::MatrixXd& scan_basis(const promp::Basis& basis, int m) {
  struct Cache {
    promp::Basis basis;
    int m = 0;
    Eigen::MatrixXd phi;  // m x n
  };
  thread_local Cache cache;
  if (cache.m != m || !(cache.basis == basis)) {
    cache.basis = basis;
    cache.m = m;
    cache.phi.resize(m, basis.n);
    Eigen::VectorXd row(basis.n);
    for (int k = 0; k < m; ++k) {
      promp::basis_values(basis, static_cast<double>(k) / (m - 1), row);
      cache.phi.row(k) = row.transpose();
    }
  }
  return cache.phi;
}

const SymbolInfo& terminal_info(CallContext& ctx, std::size_t arg, const char* builtin) {
  const SymbolInfo& info = ctx.exe.symbols[ctx.symbol(arg)];
  if (!info.primitive)
    throw EvalError{fmt::format("{}({}, …) needs a ProMP library (give --library or a `library` "
                                "line)",
                                builtin, info.name),
                    {}};
  return info;
}

void check_size(const CallContext& ctx, const Eigen::VectorXd& y, const char* what) {
  if (y.size() != ctx.exe.n_dofs)
    throw EvalError{fmt::format("{} has {} entries, expected {} (the library's DOFs)", what,
                                y.size(), ctx.exe.n_dofs),
                    {}};
}

/// `from` conditioned at phase z_i on y_i (the DOFs the primitive drives) for each (z_i, y_i) of
/// `points` in turn, each with sigma_y. One copy of `from`, conditioned in place.
std::shared_ptr<const promp::ProMP> conditioned(
    const SymbolInfo& info, const promp::ProMP& from,
    std::initializer_list<std::pair<double, const Eigen::VectorXd*>> points,
    const PrompSettings& s) {
  auto k = static_cast<Eigen::Index>(info.dofs.size());
  promp::ViaPoint via;
  via.dofs = info.dofs;
  via.y.resize(k);
  via.Sigma_y = Eigen::MatrixXd::Identity(k, k) * (s.sigma_y * s.sigma_y);
  promp::Workspace ws(from.basis, from.n_dofs);
  promp::ProMP out = from;
  std::string error;
  for (const auto& [z, y] : points) {
    via.z = z;
    for (Eigen::Index i = 0; i < k; ++i) via.y[i] = (*y)[info.dofs[static_cast<std::size_t>(i)]];
    if (!promp::condition_into(out, via, ws, out, error))
      throw EvalError{fmt::format("conditioning '{}' failed: {}", info.name, error), {}};
  }
  return std::make_shared<const promp::ProMP>(std::move(out));
}

/// The mean of `p` at phase 1 (its end), all D DOFs.
Eigen::VectorXd end_mean(const promp::ProMP& p) {
  Eigen::VectorXd phi(p.basis.n);
  promp::basis_values(p.basis, 1.0, phi);
  Eigen::VectorXd m(p.n_dofs);
  for (int d = 0; d < p.n_dofs; ++d)
    m[d] = phi.dot(p.mu_w.segment(static_cast<Eigen::Index>(d) * p.basis.n, p.basis.n));
  return m;
}

}  // namespace

void finish_terminal(const SymbolInfo& info, TerminalState& ts, const PrompSettings& s) {
  if (!info.primitive) return;
  if (!ts.started) {
    ts.promp = ts.shaped;
    return;
  }
  const promp::ProMP& shaped = shaped_promp(info, ts);
  // The goal: the end of the primitive as its targets and via points shaped it, taken before
  // the start is pinned (conditioning on the start must not move it, docs/runtime.md).
  bool end_pinned = false;  // a target or via point already fixed the end
  for (const Conditioning& c : ts.conditionings)
    if (c.label != "transition" && c.phase >= 1.0) end_pinned = true;
  if (!s.pin_end || end_pinned) {
    ts.promp = conditioned(info, shaped, {{ts.phase0, &ts.start}}, s);
    return;
  }
  Eigen::VectorXd goal = end_mean(shaped);
  hold_undriven(info, ts, goal);
  ts.promp = conditioned(info, shaped, {{ts.phase0, &ts.start}, {1.0, &goal}}, s);
  ts.conditionings.push_back({"goal", 1.0, goal, 0.0});
}

void hold_undriven(const SymbolInfo& info, const TerminalState& ts, Eigen::VectorXd& mean) {
  if (!ts.started || static_cast<std::size_t>(mean.size()) == info.dofs.size()) return;
  Eigen::VectorXd driven = mean;
  mean = ts.start;
  for (int k : info.dofs) mean[k] = driven[k];
}

namespace {

Value builtin_producible(CallContext&) {
  return Value::make_bool(true);
}

Value builtin_empty(CallContext& ctx) {
  return Value::make_bool(ctx.values[0].size() == 0);
}

/// "(0.400, 0.100)": a point as the explanations print it.
std::string value_point_text(const Value& p) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < p.point.size(); ++i)
    s += fmt::format("{}{:.3f}", i ? ", " : "", p.point[i]);
  return s + ")";
}

/// What is left of one list of points: "point 5 of 5 (0.400, 0.100)" and how many more. The
/// builtins pop traversed points from the front, so what is left is a suffix of what was given.
std::string leftover_text(const Value& left, const Value* given) {
  std::size_t n_given = given ? given->list.size() : left.list.size();
  std::size_t first = n_given - std::min(n_given, left.list.size()) + 1;
  std::string s =
      fmt::format("point {} of {} {}", first, n_given, value_point_text(left.list.front()));
  if (left.list.size() > 1) s += fmt::format(" and {} more", left.list.size() - 1);
  return s;
}

/// empty_all(left, given): every target list is empty. Otherwise false, and the detail names
/// each key with targets left: the index of its first leftover in `given` and the point.
Value builtin_empty_all(CallContext& ctx) {
  const Value& left = ctx.values[0];
  std::string what;
  std::size_t count = 0;
  for (const auto& [key, points] : left.map) {
    if (points.list.empty()) continue;
    count += points.list.size();
    what += fmt::format("{}target '{}' {}", what.empty() ? "" : "; ", key,
                        leftover_text(points, ctx.values[1].find(key)));
  }
  if (count == 0) return Value::make_bool(true);
  if (ctx.detail)
    *ctx.detail = fmt::format("{} target{} not traversed: {}", count, count == 1 ? "" : "s", what);
  if (ctx.leftover) *ctx.leftover = std::min(*ctx.leftover, count);
  return Value::make_bool(false);
}

/// none_left(left, given): every via point was traversed; otherwise false, naming the first.
Value builtin_none_left(CallContext& ctx) {
  const Value& left = ctx.values[0];
  if (left.list.empty()) return Value::make_bool(true);
  if (ctx.detail)
    *ctx.detail =
        fmt::format("{} via point{} not traversed: {}", left.list.size(),
                    left.list.size() == 1 ? "" : "s", leftover_text(left, &ctx.values[1]));
  if (ctx.leftover) *ctx.leftover = std::min(*ctx.leftover, left.list.size());
  return Value::make_bool(false);
}

Value builtin_len(CallContext& ctx) {
  return Value::make_int(ctx.values[0].size());
}

Value builtin_point(CallContext& ctx) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(ctx.values.size()));
  for (std::size_t i = 0; i < ctx.values.size(); ++i)
    q[static_cast<Eigen::Index>(i)] = ctx.values[i].as_double();
  return Value::make_point(std::move(q));
}

/// min(a, b) and max(a, b): an int for two ints, else a number.
template <bool Max>
Value builtin_extreme(CallContext& ctx) {
  const Value& a = ctx.values[0];
  const Value& b = ctx.values[1];
  if (a.kind == Value::Kind::Int && b.kind == Value::Kind::Int)
    return Value::make_int(Max ? std::max(a.integer, b.integer) : std::min(a.integer, b.integer));
  double x = a.as_double(), y = b.as_double();
  return Value::make_number(Max ? std::max(x, y) : std::min(x, y));
}

/// range(n): [0, 1, …, n - 1]; [] for n <= 0. Bounded, so a mistake cannot exhaust memory.
constexpr std::int64_t kMaxRange = 10'000'000;
Value builtin_range(CallContext& ctx) {
  std::int64_t n = ctx.values[0].integer;
  if (n > kMaxRange)
    throw EvalError{
        fmt::format("range({}) is longer than the {} elements a list may have", n, kMaxRange), {}};
  Value v = Value::make_list();
  v.list.reserve(static_cast<std::size_t>(std::max<std::int64_t>(n, 0)));
  for (std::int64_t i = 0; i < n; ++i) v.list.push_back(Value::make_int(i));
  return v;
}

/// append(l, x): a new list, l with x at its end.
Value builtin_append(CallContext& ctx) {
  Value v = std::move(ctx.values[0]);
  v.list.push_back(std::move(ctx.values[1]));
  return v;
}

/// remove(l, x): a new list, l without its first element equal to x (l itself if none is).
Value builtin_remove(CallContext& ctx) {
  Value v = std::move(ctx.values[0]);
  auto at = std::find(v.list.begin(), v.list.end(), ctx.values[1]);
  if (at != v.list.end()) v.list.erase(at);
  return v;
}

/// reachable(a, k) while re-planning (runtime/replan.hpp): the transition is the integer k, the
/// number of executed primitives the derivation has passed. Below their count, `a` must be the
/// next of them and is skipped; then `a` must be the current primitive, which starts at its
/// phase from the robot's position, checked there as a transition point is at phase 0.
Value replan_reachable(CallContext& ctx, const SymbolInfo& info, TerminalState& ts) {
  const PrompSettings& s = *ctx.settings;
  const auto k = static_cast<std::size_t>(std::max<std::int64_t>(ctx.values[1].integer, 0));
  if (k < s.done.size()) {
    if (info.name == s.done[k]) {
      ts.skipped = static_cast<int>(k);
      return Value::make_bool(true);
    }
    if (ctx.detail)
      *ctx.detail =
          fmt::format("executed primitive {} is '{}', not '{}'", k + 1, s.done[k], info.name);
    return Value::make_bool(false);
  }
  if (info.name != s.current || ts.started) {
    if (ctx.detail)
      *ctx.detail = fmt::format("the current primitive is '{}', not '{}'", s.current, info.name);
    return Value::make_bool(false);
  }
  const Eigen::VectorXd& q = s.replan_position;
  check_size(ctx, q, "the robot's position");
  const promp::ProMP& pr = shaped_promp(info, ts);
  Eigen::VectorXd phi(pr.basis.n), tmp(pr.basis.n);
  promp::basis_values(pr.basis, s.current_phase, phi);
  Distance d = distance_at(pr, phi, q, info.dofs, tmp);
  if (d.sigmas > s.current_n_std) {
    if (ctx.detail)
      *ctx.detail = fmt::format("the robot's position is {:.1f} σ from {} at phase {:.2f} (DOF {})",
                                d.sigmas, info.name, s.current_phase,
                                ctx.exe.dof_names[static_cast<std::size_t>(d.dof)]);
    return Value::make_bool(false);
  }
  ts.start = q;
  ts.phase0 = s.current_phase;
  ts.conditionings.push_back({"transition", s.current_phase, q, d.sigmas});
  ts.started = true;
  return Value::make_bool(true);
}

Value builtin_reachable(CallContext& ctx) {
  const SymbolInfo& info = terminal_info(ctx, 0, "reachable");
  TerminalState& ts = ctx.terminal(0);
  if (ctx.values[1].kind == Value::Kind::Int) return replan_reachable(ctx, info, ts);
  const Eigen::VectorXd& p = ctx.values[1].point;
  check_size(ctx, p, "the point given to reachable()");
  const promp::ProMP& pr = shaped_promp(info, ts);
  Eigen::VectorXd phi(pr.basis.n), tmp(pr.basis.n);
  promp::basis_values(pr.basis, 0.0, phi);
  Distance d = distance_at(pr, phi, p, info.dofs, tmp);
  if (d.sigmas > ctx.settings->n_std) {
    if (ctx.detail)
      *ctx.detail =
          fmt::format("the transition point is {:.1f} σ from the start of {} (DOF {})", d.sigmas,
                      info.name, ctx.exe.dof_names[static_cast<std::size_t>(d.dof)]);
    return Value::make_bool(false);
  }
  if (!ts.started) {
    ts.start = p;
    ts.conditionings.push_back({"transition", 0.0, p, d.sigmas});
    ts.started = true;
  }
  return Value::make_bool(true);
}

Value builtin_traverse(CallContext& ctx) {
  const SymbolInfo& info = terminal_info(ctx, 0, "traverse");
  TerminalState& ts = ctx.terminal(0);
  if (ts.skipped >= 0) return Value::make_bool(true);  // executed before the re-plan
  Value& points = *ctx.refs[1];
  std::string what = ctx.label.empty() ? "via point" : fmt::format("target '{}'", ctx.label);
  if (points.list.empty()) {
    if (ctx.detail) *ctx.detail = fmt::format("no {} left for {}", what, info.name);
    return Value::make_bool(false);
  }
  const Eigen::VectorXd& y = points.list.front().point;
  check_size(ctx, y, ctx.label.empty() ? "a via point" : "a target point");
  const promp::ProMP& pr = shaped_promp(info, ts);
  int n = std::max(ctx.settings->n_phases, 2);
  // All phases at once, per DOF: means Phi mu_w[d], variances rowsum((Phi Sigma_w[d,d]) .* Phi).
  const Eigen::MatrixXd& phis = scan_basis(pr.basis, n);
  const Eigen::Index nb = pr.basis.n;
  Eigen::VectorXd worst = Eigen::VectorXd::Constant(n, -1.0);  // per phase: max over DOFs, in σ
  Eigen::VectorXi worst_dof = Eigen::VectorXi::Zero(n);
  Eigen::MatrixXd tmp(n, nb);
  for (int dof : info.dofs) {
    Eigen::Index o = static_cast<Eigen::Index>(dof) * nb;
    tmp.noalias() = phis * pr.Sigma_w.block(o, o, nb, nb);
    Eigen::VectorXd var = tmp.cwiseProduct(phis).rowwise().sum().array() + pr.Sigma_obs(dof, dof);
    Eigen::VectorXd mean = phis * pr.mu_w.segment(o, nb);
    for (int k = 0; k < n; ++k) {
      double s = std::abs(y[dof] - mean[k]) / std::sqrt(std::max(var[k], 1e-300));
      if (s > worst[k]) {
        worst[k] = s;
        worst_dof[k] = dof;
      }
    }
  }
  Distance best{std::numeric_limits<double>::infinity(), 0};
  double best_z = 0.0;
  // A started primitive's phase 0 (its phase when re-planning) is its transition point (pinned
  // when it is evaluated): a via point or target there would pull the start off the previous
  // end. Scan the phases after it.
  const int first = ts.started ? static_cast<int>(std::floor(ts.phase0 * (n - 1) + 1e-9)) + 1 : 0;
  for (int k = first; k < n; ++k) {
    if (worst[k] < best.sigmas) {
      best = {worst[k], worst_dof[k]};
      best_z = static_cast<double>(k) / (n - 1);
    }
  }
  if (best.sigmas > ctx.settings->n_std) {
    if (ctx.detail)
      *ctx.detail = fmt::format("{} is {:.1f} σ outside {} (closest at phase {:.2f}, DOF {})", what,
                                best.sigmas, info.name, best_z,
                                ctx.exe.dof_names[static_cast<std::size_t>(best.dof)]);
    return Value::make_bool(false);
  }
  ts.shaped = conditioned(info, pr, {{best_z, &y}}, *ctx.settings);
  ts.conditionings.push_back({ctx.label.empty() ? "viapoints" : ctx.label, best_z, y, best.sigmas});
  points.list.erase(points.list.begin());
  return Value::make_bool(true);
}

}  // namespace

BuiltinFn find_builtin(std::string_view name) {
  if (name == "producible") return builtin_producible;
  if (name == "empty") return builtin_empty;
  if (name == "len") return builtin_len;
  if (name == "point") return builtin_point;
  if (name == "min") return builtin_extreme<false>;
  if (name == "max") return builtin_extreme<true>;
  if (name == "range") return builtin_range;
  if (name == "append") return builtin_append;
  if (name == "remove") return builtin_remove;
  if (name == "reachable") return builtin_reachable;
  if (name == "traverse") return builtin_traverse;
  if (name == "empty_all") return builtin_empty_all;
  if (name == "none_left") return builtin_none_left;
  return nullptr;
}

}  // namespace mpg::runtime
