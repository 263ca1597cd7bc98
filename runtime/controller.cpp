// SPDX-License-Identifier: Apache-2.0
// A controller's view of a run (runtime/): the joint-name and limits files, the limits check on
// the executed plan and the uniform slow-down that fits it, the JointTrajectory JSON and the
// --speed values. docs/runtime.md ("A controller's trajectory") documents the formats.
#include "runtime/controller.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "runtime/runtime.hpp"
#include "runtime/transitions.hpp"
#include "util/files.hpp"

namespace mpg::runtime {

namespace {

/// One whitespace-separated word of a line and its 1-based column.
struct Word {
  std::string_view text;
  std::size_t col = 1;
};

/// The words of `line` before a `#`.
std::vector<Word> words_of(std::string_view line) {
  std::vector<Word> out;
  std::size_t i = 0;
  while (i < line.size()) {
    if (line[i] == '#') break;
    if (line[i] == ' ' || line[i] == '\t' || line[i] == '\r') {
      ++i;
      continue;
    }
    std::size_t b = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' &&
           line[i] != '#')
      ++i;
    out.push_back({line.substr(b, i - b), b + 1});
  }
  return out;
}

/// Calls `f(line_number, words)` for every line of `text` with words; stops at the first error.
template <class F>
Expected<void> for_each_line(std::string_view text, F&& f) {
  std::size_t line = 0, b = 0;
  while (b <= text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string_view::npos) e = text.size();
    ++line;
    std::vector<Word> w = words_of(text.substr(b, e - b));
    if (!w.empty())
      if (auto r = f(line, w); !r) return r;
    if (e == text.size()) break;
    b = e + 1;
  }
  return {};
}

Error at(const std::string& path, std::size_t line, const Word& w, const std::string& msg) {
  return make_error(fmt::format("{}:{}:{}: {}", path, line, w.col, msg));
}

int dof_index(const Executable& exe, std::string_view name) {
  for (std::size_t d = 0; d < exe.dof_names.size(); ++d)
    if (exe.dof_names[d] == name) return static_cast<int>(d);
  return -1;
}

std::string dof_list(const Executable& exe) {
  return fmt::format("{}", fmt::join(exe.dof_names, ", "));
}

std::optional<double> number(std::string_view s) {
  double x = 0.0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace

JointMap default_joint_map(const Executable& exe) {
  JointMap m;
  for (std::size_t d = 0; d < exe.dof_names.size(); ++d) {
    m.names.push_back(exe.dof_names[d]);
    m.dofs.push_back(static_cast<int>(d));
  }
  return m;
}

Expected<JointMap> parse_joint_map(std::string_view text, const std::string& path,
                                   const Executable& exe) {
  JointMap m;
  auto r = for_each_line(text, [&](std::size_t line, const std::vector<Word>& w) -> Expected<void> {
    int d = dof_index(exe, w[0].text);
    if (d < 0)
      return at(path, line, w[0],
                fmt::format("unknown DOF '{}' (the library's DOFs: {})", w[0].text, dof_list(exe)));
    if (w.size() < 2)
      return at(path, line, w[0], "expected `DOF JOINT`: the joint name is missing");
    if (w.size() > 2)
      return at(path, line, w[2], fmt::format("unexpected '{}' after the joint name", w[2].text));
    if (std::find(m.dofs.begin(), m.dofs.end(), d) != m.dofs.end())
      return at(path, line, w[0], fmt::format("DOF '{}' is mapped twice", w[0].text));
    if (std::find(m.names.begin(), m.names.end(), w[1].text) != m.names.end())
      return at(path, line, w[1], fmt::format("joint '{}' is named twice", w[1].text));
    m.dofs.push_back(d);
    m.names.emplace_back(w[1].text);
    return {};
  });
  if (!r) return make_error(r.error());
  if (m.dofs.empty()) return make_error(fmt::format("{}: maps no DOF to a joint", path));
  return m;
}

Expected<JointLimits> parse_limits(std::string_view text, const std::string& path,
                                   const Executable& exe, const JointMap& map) {
  JointLimits lim;
  lim.dofs.resize(exe.dof_names.size());
  auto r = for_each_line(text, [&](std::size_t line, const std::vector<Word>& w) -> Expected<void> {
    int d = dof_index(exe, w[0].text);
    for (std::size_t j = 0; d < 0 && j < map.names.size(); ++j)
      if (map.names[j] == w[0].text) d = map.dofs[j];
    if (d < 0)
      return at(
          path, line, w[0],
          fmt::format("unknown joint '{}' (neither a library DOF nor a mapped joint)", w[0].text));
    auto& slot = lim.dofs[static_cast<std::size_t>(d)];
    if (slot) return at(path, line, w[0], fmt::format("joint '{}' has limits twice", w[0].text));
    JointLimit l;
    bool pos = false, vel = false, acc = false, jerk = false;
    auto value = [&](std::size_t i, bool positive, double& out) -> Expected<void> {
      if (i >= w.size())
        return at(path, line, w[i - 1], fmt::format("'{}' needs a number after it", w[i - 1].text));
      auto x = number(w[i].text);
      if (!x) return at(path, line, w[i], fmt::format("'{}' is not a finite number", w[i].text));
      if (positive && !(*x > 0))
        return at(path, line, w[i],
                  fmt::format("the {} limit must be > 0, got {}", w[i - 1].text, *x));
      out = *x;
      return {};
    };
    for (std::size_t i = 1; i < w.size();) {
      const std::string_view key = w[i].text;
      bool* seen = key == "position"       ? &pos
                   : key == "velocity"     ? &vel
                   : key == "acceleration" ? &acc
                   : key == "jerk"         ? &jerk
                                           : nullptr;
      if (!seen)
        return at(path, line, w[i],
                  fmt::format("unknown limit '{}' (position, velocity, acceleration, jerk)", key));
      if (*seen) return at(path, line, w[i], fmt::format("'{}' is given twice", key));
      *seen = true;
      Expected<void> e;
      if (key == "position") {
        if (e = value(i + 1, false, l.position_lo); !e) return e;
        if (e = value(i + 2, false, l.position_hi); !e) return e;
        if (!(l.position_lo < l.position_hi))
          return at(path, line, w[i + 2], "the position range needs LO < HI");
        i += 3;
        continue;
      }
      double& out = key == "velocity"       ? l.velocity
                    : key == "acceleration" ? l.acceleration
                                            : l.jerk;
      if (e = value(i + 1, true, out); !e) return e;
      i += 2;
    }
    if (!pos || !vel || !acc)
      return at(
          path, line, w[0],
          fmt::format("joint '{}' needs position, velocity and acceleration limits", w[0].text));
    slot = l;
    return {};
  });
  if (!r) return make_error(r.error());
  return lim;
}

std::string format_violation(const LimitViolation& v) {
  const char* unit = v.quantity == "position"       ? ""
                     : v.quantity == "velocity"     ? "/s"
                     : v.quantity == "acceleration" ? "/s^2"
                                                    : "/s^3";
  return fmt::format(
      "joint {} exceeds its {} limit: {:.4g} {} {:.4g} units{} at t = {:.3f} s in {} (primitive "
      "{} of the sequence)",
      v.joint, v.quantity, v.value, v.quantity == "position" && v.value < v.limit ? "<" : ">",
      v.limit, unit, v.time, v.primitive, v.index + 1);
}

namespace {

std::string joint_name(const Executable& exe, const JointMap& map, int dof) {
  for (std::size_t j = 0; j < map.dofs.size(); ++j)
    if (map.dofs[j] == dof) return map.names[j];
  return exe.dof_names[static_cast<std::size_t>(dof)];
}

/// Walks the plan on the grid: f(t, segment, state D x 4) for every sample.
template <class F>
void walk_plan(const Executable& exe, const TreeNode& tree, double dt, F&& f) {
  PlanSampler plan(exe, tree);
  if (plan.segments() == 0) return;
  Eigen::MatrixXd state(exe.n_dofs, 4);
  std::size_t k = 0;
  for (double t : time_grid(plan.duration(), dt)) {
    while (k + 1 < plan.segments() && t >= plan.segment_start(k + 1)) ++k;
    plan.sample(k, t, 3, state);
    f(t, k, state);
  }
}

}  // namespace

std::optional<LimitViolation> check_limits(const Executable& exe, const TreeNode& tree,
                                           const JointLimits& limits, const JointMap& map,
                                           double dt) {
  std::optional<LimitViolation> found;
  const auto seq = leaves(tree);
  walk_plan(exe, tree, dt, [&](double t, std::size_t k, const Eigen::MatrixXd& s) {
    if (found) return;
    for (std::size_t d = 0; d < limits.dofs.size() && !found; ++d) {
      if (!limits.dofs[d]) continue;
      const JointLimit& l = *limits.dofs[d];
      const auto r = static_cast<Eigen::Index>(d);
      auto hit = [&](const char* what, double value, double bound) {
        found = LimitViolation{static_cast<int>(d),
                               joint_name(exe, map, static_cast<int>(d)),
                               what,
                               t,
                               k,
                               exe.symbols[seq[k]->symbol].name,
                               value,
                               bound};
      };
      if (s(r, 0) < l.position_lo)
        hit("position", s(r, 0), l.position_lo);
      else if (s(r, 0) > l.position_hi)
        hit("position", s(r, 0), l.position_hi);
      else if (std::abs(s(r, 1)) > l.velocity)
        hit("velocity", s(r, 1), l.velocity);
      else if (std::abs(s(r, 2)) > l.acceleration)
        hit("acceleration", s(r, 2), l.acceleration);
      else if (std::abs(s(r, 3)) > l.jerk)
        hit("jerk", s(r, 3), l.jerk);
    }
  });
  return found;
}

Expected<LimitFit> fit_limits(const Executable& exe, const TreePtr& tree, const JointLimits& limits,
                              const JointMap& map, double dt) {
  const auto D = static_cast<Eigen::Index>(exe.n_dofs);
  Eigen::MatrixXd peak = Eigen::MatrixXd::Zero(D, 4);  // max |d^r q / dt^r| per DOF
  walk_plan(exe, *tree, dt, [&](double, std::size_t, const Eigen::MatrixXd& s) {
    peak = peak.cwiseMax(s.cwiseAbs());
  });
  double factor = 1.0;
  for (std::size_t d = 0; d < limits.dofs.size(); ++d) {
    if (!limits.dofs[d]) continue;
    const JointLimit& l = *limits.dofs[d];
    const auto r = static_cast<Eigen::Index>(d);
    if (peak(r, 1) > 0) factor = std::min(factor, l.velocity / peak(r, 1));
    if (peak(r, 2) > 0) factor = std::min(factor, std::sqrt(l.acceleration / peak(r, 2)));
    if (peak(r, 3) > 0) factor = std::min(factor, std::cbrt(l.jerk / peak(r, 3)));
  }
  LimitFit fit{factor, factor < 1.0 ? scale_plan(*tree, factor) : tree};
  // The closed form holds on a grid fixed in phase; on the grid fixed in time the samples
  // move, so check, and lower the factor in small steps while a sample still exceeds a bound.
  for (int tries = 0; tries < 100; ++tries) {
    auto v = check_limits(exe, *fit.tree, limits, map, dt);
    if (!v) return fit;
    if (v->quantity == "position")
      return make_error(format_violation(*v) + "; time scaling cannot fix a position");
    fit.factor *= 0.999;
    fit.tree = scale_plan(*tree, fit.factor);
  }
  return make_error("the plan does not fit its limits after slowing it down 100 times by 0.1%");
}

std::string joint_trajectory_json(const Trajectory& traj, const JointMap& map) {
  std::string out = "{\"joint_names\":[";
  for (std::size_t j = 0; j < map.names.size(); ++j) {
    if (j) out += ',';
    out += nlohmann::json(map.names[j]).dump();
  }
  out += "],\"points\":[";
  auto row = [&](std::string& s, const Eigen::MatrixXd& m, Eigen::Index i) {
    s += '[';
    for (std::size_t j = 0; j < map.dofs.size(); ++j) {
      if (j) s += ',';
      fmt::format_to(std::back_inserter(s), "{}", m(i, map.dofs[j]));
    }
    s += ']';
  };
  for (std::size_t i = 0; i < traj.t.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const auto ns = static_cast<long long>(std::llround(traj.t[i] * 1e9));
    out += i ? ",{" : "{";
    out += "\"accelerations\":";
    row(out, traj.acceleration, r);
    out += ",\"positions\":";
    row(out, traj.mean, r);
    fmt::format_to(std::back_inserter(out), ",\"time_from_start\":{{\"nanosec\":{},\"sec\":{}}}",
                   ns % 1000000000, ns / 1000000000);
    out += ",\"velocities\":";
    row(out, traj.velocity, r);
    out += '}';
  }
  return out + "]}\n";
}

Expected<void> parse_speed(std::string_view text, const Executable& exe, double& speed,
                           std::vector<std::pair<std::string, double>>& speeds) {
  const std::size_t eq = text.find('=');
  const std::string_view value = eq == std::string_view::npos ? text : text.substr(eq + 1);
  auto f = number(value);
  if (!f || !(*f > 0))
    return make_error(fmt::format("--speed {}: '{}' is not a finite number > 0", text, value));
  if (eq == std::string_view::npos) {
    speed *= *f;
    return {};
  }
  const std::string name(text.substr(0, eq));
  bool known = false;
  for (const SymbolInfo& info : exe.symbols)
    if (info.primitive && info.name == name) known = true;
  if (!known)
    return make_error(
        fmt::format("--speed {}: '{}' is not a primitive of the grammar", text, name));
  speeds.emplace_back(name, *f);
  return {};
}

Expected<ControllerPlan> controller_plan(const Executable& exe, const TreePtr& tree,
                                         const ControllerRequest& request) {
  if (!exe.library) return make_error("a controller's trajectory needs a ProMP library");
  if (!(request.dt > 0)) return make_error("the sample period must be > 0");
  ControllerPlan plan{tree, 1.0, default_joint_map(exe), {}};
  std::string error;
  if (!request.joints.empty()) {
    auto text = read_file(request.joints, error);
    if (!text) return make_error(error);
    auto map = parse_joint_map(*text, request.joints, exe);
    if (!map) return make_error(map.error());
    plan.joints = std::move(*map);
  }
  if (!request.limits.empty()) {
    auto text = read_file(request.limits, error);
    if (!text) return make_error(error);
    auto limits = parse_limits(*text, request.limits, exe, plan.joints);
    if (!limits) return make_error(limits.error());
    if (request.fit_limits) {
      auto fit = fit_limits(exe, tree, *limits, plan.joints, request.dt);
      if (!fit) return make_error(fit.error());
      plan.tree = fit->tree;
      plan.factor = fit->factor;
    } else if (auto v = check_limits(exe, *tree, *limits, plan.joints, request.dt)) {
      return make_error(format_violation(*v) + " (--fit-limits slows the plan down to fit)");
    }
  } else if (request.fit_limits) {
    return make_error("--fit-limits needs --limits");
  }
  if (request.joint_trajectory)
    plan.json =
        joint_trajectory_json(build_trajectory(exe, *plan.tree, request.dt, false), plan.joints);
  return plan;
}

}  // namespace mpg::runtime
