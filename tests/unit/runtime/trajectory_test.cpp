// SPDX-License-Identifier: Apache-2.0
// Tests of the executed plan (runtime/transitions.hpp, trajectory.hpp, controller.hpp) on the
// example libraries: velocity- and acceleration-continuous transitions measured on 500 Hz
// positions by finite differences, reported velocities against those differences, held DOFs
// at rest with a zero band, time scaling keeping the path, limits and the JointTrajectory.
#include <fmt/format.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "helpers.hpp"
#include "runtime/controller.hpp"
#include "runtime/trajectory.hpp"
#include "runtime/transitions.hpp"
#include "util/files.hpp"

using namespace mpg;

namespace {

const std::string kExamples = std::string(MPG_SOURCE_DIR) + "/examples/";
constexpr double kDt = 0.002;  // 500 Hz

struct PlanExample {
  std::unique_ptr<test::Compiled> c;
  Eigen::VectorXd end_of(const char* primitive) const {
    return promp::position_distribution(*c->library->find(primitive), 1.0).mean;
  }
};

PlanExample load_example(const char* name) {
  PlanExample e{test::compile(test::read_example(fmt::format("examples/{0}/{0}.mpg", name)),
                              kExamples + fmt::format("{0}/{0}.promp.json", name))};
  REQUIRE(e.c->exe);
  return e;
}

runtime::Value plan_targets(const std::vector<std::pair<std::string, Eigen::VectorXd>>& kv) {
  runtime::Value m = runtime::Value::make_map();
  for (const auto& [k, p] : kv) {
    runtime::Value& l = m.at_key(k);
    l.kind = runtime::Value::Kind::List;
    l.list.push_back(runtime::Value::make_point(p));
  }
  return m;
}

runtime::Value plan_assembly_targets() {
  runtime::Value m = runtime::Value::make_map();
  auto add = [&](const char* key, std::vector<double> q) {
    runtime::Value& l = m.at_key(key);
    l.kind = runtime::Value::Kind::List;
    l.list.push_back(runtime::Value::make_point(Eigen::Map<Eigen::VectorXd>(q.data(), 8)));
  };
  for (double a1 : {0.57, 0.59, 0.61, 0.63})
    add("board", {a1, 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0});
  for (double a1 : {0.98, 0.995, 1.01, 1.025})
    add("screw", {a1, 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0});
  return m;
}

runtime::RunOptions plan_options(const PlanExample& e, const runtime::Value& targets,
                                 std::uint64_t seed) {
  runtime::RunOptions o;
  o.seed = seed;
  o.sources = &e.c->sources;
  o.params.resize(e.c->exe->param_names.size());
  o.params[static_cast<std::size_t>(e.c->exe->param_index("initial"))] =
      runtime::Value::make_point(e.end_of("home"));
  o.params[static_cast<std::size_t>(e.c->exe->param_index("targets"))] = targets;
  return o;
}

/// Finite-difference figures of the 500 Hz positions (maxima over DOFs), split by whether the
/// stencil spans a transition, and the velocity step from the reported velocities.
struct PlanSmoothness {
  double acc_boundary = 0, acc_inside = 0, jerk_boundary = 0, jerk_inside = 0;
  double velocity_error = 0;  ///< reported velocity vs central difference, inside primitives
  double velocity_step = 0;   ///< |v(t_b^-) - v(t_b^+)| from one-sided differences
};

PlanSmoothness plan_smoothness(const runtime::Trajectory& tr) {
  PlanSmoothness s;
  Eigen::Index n = tr.mean.rows();
  if (n >= 2 && tr.t[n - 1] - tr.t[n - 2] < 0.999 * kDt) --n;  // the end, off the grid
  const Eigen::MatrixXd& q = tr.mean;
  auto seg = [&](Eigen::Index i) { return tr.segment[static_cast<std::size_t>(i)]; };
  for (Eigen::Index i = 1; i + 1 < n; ++i) {
    const bool spans = seg(i - 1) != seg(i + 1);
    const double acc =
        ((q.row(i + 1) - 2 * q.row(i) + q.row(i - 1)) / (kDt * kDt)).cwiseAbs().maxCoeff();
    double& a = spans ? s.acc_boundary : s.acc_inside;
    a = std::max(a, acc);
    if (!spans) {
      const Eigen::RowVectorXd fd = (q.row(i + 1) - q.row(i - 1)) / (2 * kDt);
      s.velocity_error =
          std::max(s.velocity_error, (fd - tr.velocity.row(i)).cwiseAbs().maxCoeff());
    }
    if (seg(i) != seg(i + 1) && i >= 2 && i + 3 < n) {
      // One-sided second-order differences on each side of the transition at sample i + 1.
      const Eigen::RowVectorXd left = (3 * q.row(i + 1) - 4 * q.row(i) + q.row(i - 1)) / (2 * kDt);
      const Eigen::RowVectorXd right =
          (-3 * q.row(i + 1) + 4 * q.row(i + 2) - q.row(i + 3)) / (2 * kDt);
      s.velocity_step = std::max(s.velocity_step, (left - right).cwiseAbs().maxCoeff());
    }
    if (i + 2 >= n) continue;
    const double jerk =
        ((q.row(i + 2) - 3 * q.row(i + 1) + 3 * q.row(i) - q.row(i - 1)) / (kDt * kDt * kDt))
            .cwiseAbs()
            .maxCoeff();
    double& j = seg(i - 1) != seg(i + 2) ? s.jerk_boundary : s.jerk_inside;
    j = std::max(j, jerk);
  }
  return s;
}

/// The properties every executed plan has (issue 29, item 1), checked on one run.
void check_executed_plan(const PlanExample& e, const runtime::RunResult& r) {
  REQUIRE_FALSE(r.error);
  REQUIRE(r.ok);
  const runtime::Executable& exe = *e.c->exe;
  const runtime::Trajectory tr = runtime::build_trajectory(exe, *r.tree, kDt);
  for (double j : tr.jumps) REQUIRE(j <= 1e-3);
  // The velocities the plan reports, at both sides of each transition (basis derivatives).
  runtime::PlanSampler plan(exe, *r.tree);
  Eigen::MatrixXd a(exe.n_dofs, 3), b(exe.n_dofs, 3);
  for (std::size_t k = 1; k < plan.segments(); ++k) {
    plan.sample(k - 1, plan.segment_start(k), 2, a);
    plan.sample(k, plan.segment_start(k), 2, b);
    REQUIRE((a.col(1) - b.col(1)).cwiseAbs().maxCoeff() <= 1e-3);
  }
  const PlanSmoothness s = plan_smoothness(tr);
  INFO(fmt::format("acc {} / {}, jerk {} / {}, velocity error {}, step {}", s.acc_boundary,
                   s.acc_inside, s.jerk_boundary, s.jerk_inside, s.velocity_error,
                   s.velocity_step));
  CHECK(s.velocity_step <= 1e-3 + 2 * kDt * s.acc_inside);  // the differences' own error
  CHECK(s.velocity_error <= 1e-3);
  CHECK(s.acc_boundary <= 2 * s.acc_inside);
  CHECK(s.jerk_boundary <= 2 * s.jerk_inside);
  // Held DOFs are at rest with a zero band; every target is passed within 1e-3.
  const auto seq = runtime::leaves(*r.tree);
  for (Eigen::Index i = 0; i < tr.mean.rows(); ++i) {
    const auto k = static_cast<std::size_t>(tr.segment[static_cast<std::size_t>(i)]);
    const auto& driven = exe.symbols[seq[k]->symbol].dofs;
    for (int d = 0; d < exe.n_dofs; ++d) {
      if (std::find(driven.begin(), driven.end(), d) != driven.end()) continue;
      REQUIRE(tr.velocity(i, d) == 0.0);
      REQUIRE(tr.sigma(i, d) == 0.0);
    }
  }
  for (std::size_t k = 0; k < seq.size(); ++k) {
    const auto& info = exe.symbols[seq[k]->symbol];
    for (const runtime::Conditioning& cd : seq[k]->terminal.conditionings) {
      if (!cd.is_traversed()) continue;
      plan.sample(k,
                  plan.segment_start(k) +
                      cd.phase * runtime::current_promp(info, seq[k]->terminal).duration,
                  0, a.leftCols(1));
      for (int d : info.dofs) REQUIRE(std::abs(a(d, 0) - cd.point[d]) <= 1e-3);
    }
  }
}

}  // namespace

TEST_CASE("tic-tac-toe and assembly: transitions continuous in velocity and acceleration") {
  PlanExample ttt = load_example("tictactoe"), assembly = load_example("assembly");
  for (auto [stone, field] : {std::pair{"pick_far", "place_left"}, {"pick_near", "place_right"}}) {
    INFO(stone << " " << field);
    auto tg = plan_targets({{"stone", ttt.end_of(stone)}, {"field", ttt.end_of(field)}});
    check_executed_plan(ttt, runtime::run(*ttt.c->exe, plan_options(ttt, tg, 0)));
  }
  check_executed_plan(
      assembly, runtime::run(*assembly.c->exe, plan_options(assembly, plan_assembly_targets(), 0)));
}

TEST_CASE("100 random runs: every transition continuous in velocity and acceleration") {
  PlanExample ttt = load_example("tictactoe"), assembly = load_example("assembly");
  std::mt19937_64 rng(29);
  const char* stones[] = {"pick_far", "pick_near"};
  const char* fields[] = {"place_left", "place_right"};
#if defined(__SANITIZE_ADDRESS__)
  const int runs = 10;  // the sanitizer build checks a slice
#else
  const int runs = 100;
#endif
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t seed = rng() % 100000;
    INFO("run " << i << " seed " << seed);
    if (i % 2 == 0) {
      auto tg = plan_targets(
          {{"stone", ttt.end_of(stones[rng() % 2])}, {"field", ttt.end_of(fields[rng() % 2])}});
      check_executed_plan(ttt, runtime::run(*ttt.c->exe, plan_options(ttt, tg, seed)));
    } else {
      check_executed_plan(
          assembly,
          runtime::run(*assembly.c->exe, plan_options(assembly, plan_assembly_targets(), seed)));
    }
  }
}

TEST_CASE("positions only, as before: the velocity steps that the plan removes") {
  PlanExample ttt = load_example("tictactoe");
  auto tg = plan_targets({{"stone", ttt.end_of("pick_far")}, {"field", ttt.end_of("place_left")}});
  runtime::RunOptions o = plan_options(ttt, tg, 0);
  o.promp.smooth = false;
  auto r = runtime::run(*ttt.c->exe, o);
  REQUIRE(r.ok);
  const PlanSmoothness s = plan_smoothness(runtime::build_trajectory(*ttt.c->exe, *r.tree, kDt));
  CHECK(s.velocity_step > 0.03);  // 0.084 rad/s from the basis; 0.043 by one-sided differences
  CHECK(s.jerk_boundary > 100 * s.jerk_inside);
}

TEST_CASE("time scaling keeps the path: 0.5x, 1x and 2x within 1e-6") {
  PlanExample assembly = load_example("assembly");
  std::vector<runtime::RunResult> runs;
  for (double speed : {0.5, 1.0, 2.0}) {
    runtime::RunOptions o = plan_options(assembly, plan_assembly_targets(), 3);
    o.promp.speed = speed;
    runs.push_back(runtime::run(*assembly.c->exe, o));
    REQUIRE(runs.back().ok);
  }
  const runtime::Executable& exe = *assembly.c->exe;
  REQUIRE(runtime::format_sequence(exe, *runs[0].tree) ==
          runtime::format_sequence(exe, *runs[1].tree));
  REQUIRE(runtime::format_sequence(exe, *runs[2].tree) ==
          runtime::format_sequence(exe, *runs[1].tree));
  runtime::PlanSampler p1(exe, *runs[1].tree);
  Eigen::MatrixXd x1(exe.n_dofs, 3), xs(exe.n_dofs, 3);
  for (std::size_t i : {0u, 2u}) {
    const double speed = i == 0 ? 0.5 : 2.0;
    runtime::PlanSampler ps(exe, *runs[i].tree);
    REQUIRE(ps.duration() == Approx(p1.duration() / speed).epsilon(1e-12));
    for (int j = 0; j <= 1000; ++j) {
      const double t = p1.duration() * j / 1000.0;
      const std::size_t k = p1.segment_at(t);
      p1.sample(k, t, 2, x1);
      ps.sample(k, ps.segment_start(k) + (t - p1.segment_start(k)) / speed, 2, xs);
      REQUIRE((xs.col(0) - x1.col(0)).cwiseAbs().maxCoeff() <= 1e-6);
      REQUIRE((xs.col(1) - speed * x1.col(1)).cwiseAbs().maxCoeff() <= 1e-6 * std::max(1.0, speed));
      REQUIRE((xs.col(2) - speed * speed * x1.col(2)).cwiseAbs().maxCoeff() <= 1e-5);
    }
  }
}

namespace {

std::string example_file(const char* name) {
  return std::string(MPG_SOURCE_DIR) + "/examples/" + name;
}

}  // namespace

TEST_CASE("Panda limits: checked on the plan, a violation names joint, time and primitive") {
  PlanExample assembly = load_example("assembly");
  const runtime::Executable& exe = *assembly.c->exe;
  runtime::RunOptions o = plan_options(assembly, plan_assembly_targets(), 0);
  o.promp.speed = 4.0;
  auto r = runtime::run(exe, o);
  REQUIRE(r.ok);
  runtime::ControllerRequest req;
  req.limits = example_file("panda.limits");
  req.joints = example_file("panda.joints");
  req.dt = kDt;
  auto checked = runtime::controller_plan(exe, r.tree, req);
  REQUIRE_FALSE(checked);
  CHECK(checked.error().find("joint panda_joint") == 0);
  CHECK(checked.error().find(" s in ") != std::string::npos);
  CHECK(checked.error().find("(primitive ") != std::string::npos);
  req.fit_limits = true;
  req.joint_trajectory = true;
  auto fit = runtime::controller_plan(exe, r.tree, req);
  REQUIRE(fit);
  INFO("factor " << fit->factor);
  CHECK(fit->factor < 1.0);
  CHECK(fit->factor > 0.1);
  // The fitted plan passes; 1% faster than it does not (the factor is as large as it can be,
  // within the 0.1% steps).
  std::string read_error;
  auto text = read_file(req.limits, read_error);
  REQUIRE(text);
  auto limits = runtime::parse_limits(*text, req.limits, exe, fit->joints);
  REQUIRE(limits);
  CHECK_FALSE(runtime::check_limits(exe, *fit->tree, *limits, fit->joints, kDt));
  CHECK(runtime::check_limits(exe, *runtime::scale_plan(*fit->tree, 1.01), *limits, fit->joints,
                              kDt));
  // The independent maxima of the fitted plan: finite differences of the 500 Hz positions stay
  // within the acceleration limits (a little slack for the differences' own error).
  const runtime::Trajectory tr = runtime::build_trajectory(exe, *fit->tree, kDt, false);
  for (std::size_t j = 0; j < fit->joints.dofs.size(); ++j) {
    const int d = fit->joints.dofs[j];
    for (Eigen::Index i = 1; i + 2 < tr.mean.rows(); ++i) {
      const double acc = (tr.mean(i + 1, d) - 2 * tr.mean(i, d) + tr.mean(i - 1, d)) / (kDt * kDt);
      REQUIRE(std::abs(acc) <= limits->dofs[static_cast<std::size_t>(d)]->acceleration * 1.01);
    }
  }
  // The JointTrajectory: the mapped joints, one point per grid time, the plan's arrays.
  const auto j = nlohmann::json::parse(fit->json);
  REQUIRE(j["joint_names"].size() == 7);
  CHECK(j["joint_names"][3] == "panda_joint4");
  REQUIRE(j["points"].size() == tr.t.size());
  for (std::size_t i : {std::size_t{0}, tr.t.size() / 2, tr.t.size() - 1}) {
    const auto& p = j["points"][i];
    const double t = p["time_from_start"]["sec"].get<double>() +
                     1e-9 * p["time_from_start"]["nanosec"].get<double>();
    CHECK(t == Approx(tr.t[i]).margin(1e-9));
    for (int k = 0; k < 7; ++k) {
      CHECK(p["positions"][static_cast<std::size_t>(k)].get<double>() ==
            tr.mean(static_cast<Eigen::Index>(i), k));
      CHECK(p["velocities"][static_cast<std::size_t>(k)].get<double>() ==
            tr.velocity(static_cast<Eigen::Index>(i), k));
      CHECK(p["accelerations"][static_cast<std::size_t>(k)].get<double>() ==
            tr.acceleration(static_cast<Eigen::Index>(i), k));
    }
  }
  // At 1x the velocity-continuous assembly respects the whole Panda set.
  auto plain = runtime::run(exe, plan_options(assembly, plan_assembly_targets(), 0));
  REQUIRE(plain.ok);
  req.fit_limits = false;
  CHECK(runtime::controller_plan(exe, plain.tree, req));
}

TEST_CASE("joint and limits files: errors name file, line and column") {
  PlanExample ttt = load_example("tictactoe");
  const runtime::Executable& exe = *ttt.c->exe;
  auto bad_map = runtime::parse_joint_map("arm_1 j1\n# c\narm_9 j9\n", "j.txt", exe);
  REQUIRE_FALSE(bad_map);
  CHECK(bad_map.error().rfind("j.txt:3:1: unknown DOF 'arm_9'", 0) == 0);
  CHECK_FALSE(runtime::parse_joint_map("arm_1 j1\narm_1 j2\n", "j.txt", exe));
  CHECK(runtime::parse_joint_map("arm_1 j1 extra\n", "j.txt", exe).error() ==
        "j.txt:1:10: unexpected 'extra' after the joint name");
  auto map = runtime::parse_joint_map("arm_2 b  # second\narm_1 a\n", "j.txt", exe);
  REQUIRE(map);
  CHECK(map->dofs == std::vector<int>{1, 0});
  auto lim = runtime::parse_limits("a position -1 1 velocity 2 acceleration 3 jerk 4\n", "l.txt",
                                   exe, *map);
  REQUIRE(lim);
  REQUIRE(lim->dofs[0]);
  CHECK(lim->dofs[0]->jerk == 4.0);
  CHECK_FALSE(lim->dofs[1]);
  CHECK(runtime::parse_limits("arm_1 position -1 1 velocity x acceleration 3\n", "l.txt", exe, *map)
            .error() == "l.txt:1:30: 'x' is not a finite number");
  CHECK(
      runtime::parse_limits("arm_1 position -1 1 velocity -2 acceleration 3\n", "l.txt", exe, *map)
          .error() == "l.txt:1:30: the velocity limit must be > 0, got -2");
  CHECK(runtime::parse_limits("arm_1 position -1 1 speed 2\n", "l.txt", exe, *map).error() ==
        "l.txt:1:21: unknown limit 'speed' (position, velocity, acceleration, jerk)");
  CHECK(runtime::parse_limits("arm_1 velocity 2 acceleration 3\n", "l.txt", exe, *map).error() ==
        "l.txt:1:1: joint 'arm_1' needs position, velocity and acceleration limits");
  double speed = 1.0;
  std::vector<std::pair<std::string, double>> speeds;
  CHECK(runtime::parse_speed("2", exe, speed, speeds));
  CHECK(runtime::parse_speed("close=0.5", exe, speed, speeds));
  CHECK(speed == 2.0);
  REQUIRE(speeds.size() == 1);
  CHECK_FALSE(runtime::parse_speed("0", exe, speed, speeds));
  CHECK_FALSE(runtime::parse_speed("nan", exe, speed, speeds));
  CHECK_FALSE(runtime::parse_speed("nope=2", exe, speed, speeds));
}
