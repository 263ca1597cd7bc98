// SPDX-License-Identifier: Apache-2.0
// bench_trajectory (bench/): what a 500 Hz joint trajectory controller gets from `mpgc run`, with
// the velocity-continuous transitions (after) and with positions joined only (before, as on
// main): the velocity step at every transition, finite-difference acceleration and jerk of the
// 500 Hz positions at transitions against inside primitives, for tic-tac-toe (far/left,
// near/right), the assembly and 100 random runs; then the cost of 500 Hz sampling per point.
// Usage: bench_trajectory [RANDOM_RUNS=100] [SAMPLING_REPEATS=200]
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "frontend/frontend.hpp"
#include "runtime/output.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/runtime.hpp"
#include "runtime/trajectory.hpp"
#include "stdlib/stdlib.hpp"
#include "util/files.hpp"

using namespace mpg;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kDt = 0.002;  // 500 Hz

struct Task {
  promp::Library lib;
  SourceManager sources;
  std::optional<ir::Program> program;
  std::optional<runtime::Executable> exe;
  runtime::RunOptions ro;
};

bool load(Task& t, const std::string& dir, const std::string& name) {
  std::string error;
  auto text = read_file(dir + name + ".mpg", error);
  if (!text) return false;
  auto lib = promp::load_library(dir + name + ".promp.json");
  if (!lib) return false;
  t.lib = std::move(lib.value());
  Diagnostics diags;
  frontend::CompileOptions opts;
  opts.resolve_module = stdlib::find_module;
  t.program = frontend::compile_text(t.sources, name + ".mpg", text.value(), opts, diags);
  if (!t.program) return false;
  t.exe = runtime::lower(*t.program, &t.lib, diags);
  if (!t.exe) return false;
  t.ro.params.resize(t.exe->param_names.size());
  return true;
}

Eigen::VectorXd end_of(const Task& t, const char* primitive) {
  return promp::position_distribution(*t.lib.find(primitive), 1.0).mean;
}

void set(Task& t, const char* param, runtime::Value v) {
  t.ro.params[static_cast<std::size_t>(t.exe->param_index(param))] = std::move(v);
}

runtime::Value point_list(const std::vector<Eigen::VectorXd>& ps) {
  std::vector<runtime::Value> l;
  l.reserve(ps.size());
  for (const auto& p : ps) l.push_back(runtime::Value::make_point(p));
  return runtime::Value::make_list(std::move(l));
}

/// The figures of one run, maxima over DOFs and samples.
struct Figures {
  double velocity_step = 0;                   ///< at transitions, units/s (basis derivatives)
  double acc_boundary = 0, acc_inside = 0;    ///< finite differences at 500 Hz, units/s^2
  double jerk_boundary = 0, jerk_inside = 0;  ///< units/s^3
  double jump = 0;                            ///< position jump at transitions, units
  std::size_t boundaries = 0;
  void merge(const Figures& f) {
    velocity_step = std::max(velocity_step, f.velocity_step);
    acc_boundary = std::max(acc_boundary, f.acc_boundary);
    acc_inside = std::max(acc_inside, f.acc_inside);
    jerk_boundary = std::max(jerk_boundary, f.jerk_boundary);
    jerk_inside = std::max(jerk_inside, f.jerk_inside);
    jump = std::max(jump, f.jump);
    boundaries += f.boundaries;
  }
};

Figures measure(const runtime::Executable& exe, const runtime::TreeNode& tree) {
  Figures f;
  runtime::PlanSampler plan(exe, tree);
  Eigen::MatrixXd a(exe.n_dofs, 2), b(exe.n_dofs, 2);
  for (std::size_t k = 1; k < plan.segments(); ++k) {
    const double t = plan.segment_start(k);
    plan.sample(k - 1, t, 1, a);
    plan.sample(k, t, 1, b);
    f.velocity_step = std::max(f.velocity_step, (a.col(1) - b.col(1)).cwiseAbs().maxCoeff());
    f.jump = std::max(f.jump, (a.col(0) - b.col(0)).cwiseAbs().maxCoeff());
    ++f.boundaries;
  }
  const runtime::Trajectory tr = runtime::build_trajectory(exe, tree, kDt, false);
  Eigen::Index n = tr.mean.rows();
  if (n >= 2 && tr.t[n - 1] - tr.t[n - 2] < kDt * 0.999) --n;  // the off-grid end sample
  const Eigen::MatrixXd& q = tr.mean;
  auto spans = [&](Eigen::Index from, Eigen::Index to) {
    return tr.segment[static_cast<std::size_t>(from)] != tr.segment[static_cast<std::size_t>(to)];
  };
  for (Eigen::Index i = 1; i + 1 < n; ++i) {
    const double acc =
        ((q.row(i + 1) - 2 * q.row(i) + q.row(i - 1)) / (kDt * kDt)).cwiseAbs().maxCoeff();
    (spans(i - 1, i + 1) ? f.acc_boundary : f.acc_inside) =
        std::max(spans(i - 1, i + 1) ? f.acc_boundary : f.acc_inside, acc);
    if (i + 2 >= n) continue;
    const double jerk =
        ((q.row(i + 2) - 3 * q.row(i + 1) + 3 * q.row(i) - q.row(i - 1)) / (kDt * kDt * kDt))
            .cwiseAbs()
            .maxCoeff();
    double& slot = spans(i - 1, i + 2) ? f.jerk_boundary : f.jerk_inside;
    slot = std::max(slot, jerk);
  }
  return f;
}

void print(const char* what, const Figures& before, const Figures& after) {
  std::printf("%-34s | %9.4f %9.2e | %7.2f %7.2f | %7.2f %7.2f | %9.1f %7.2f | %9.1f %7.2f\n", what,
              before.velocity_step, after.velocity_step, before.acc_boundary, after.acc_boundary,
              before.acc_inside, after.acc_inside, before.jerk_boundary, after.jerk_boundary,
              before.jerk_inside, after.jerk_inside);
}

/// Runs `t` with the transitions smoothed or not; the figures, or nullopt when it fails.
std::optional<Figures> figures(Task& t, bool smooth, std::uint64_t seed,
                               runtime::TreePtr* tree = nullptr) {
  runtime::RunOptions o = t.ro;
  o.seed = seed;
  o.promp.smooth = smooth;
  runtime::RunResult r = runtime::run(*t.exe, o);
  if (!r.ok) {
    std::printf("  seed %llu: %s\n", static_cast<unsigned long long>(seed),
                r.error ? r.error->message.c_str() : "unsatisfiable");
    return std::nullopt;
  }
  if (tree) *tree = r.tree;
  return measure(*t.exe, *r.tree);
}

/// The assembly task's targets: four boards and four screws, in joint space (rad).
runtime::Value assembly_targets() {
  runtime::Value m = runtime::Value::make_map();
  std::vector<Eigen::VectorXd> boards, screws;
  for (double a1 : {0.57, 0.59, 0.61, 0.63}) {
    Eigen::VectorXd q(8);
    q << a1, 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0;
    boards.push_back(q);
  }
  for (double a1 : {0.98, 0.995, 1.01, 1.025}) {
    Eigen::VectorXd q(8);
    q << a1, 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0;
    screws.push_back(q);
  }
  m.at_key("board") = point_list(boards);
  m.at_key("screw") = point_list(screws);
  return m;
}

/// 500 Hz sampling of the assembly plan: positions, velocities and accelerations per point,
/// through build_trajectory and through PlanSampler alone. False when the run fails.
bool time_sampling(Task& assembly, int repeats) {
  runtime::TreePtr tree;
  if (!figures(assembly, true, 0, &tree)) return false;
  std::size_t points = 0;
  double sink = 0;
  auto t0 = Clock::now();
  for (int r = 0; r < repeats; ++r) {
    const runtime::Trajectory tr = runtime::build_trajectory(*assembly.exe, *tree, kDt, false);
    points += tr.t.size();
    sink += tr.velocity(static_cast<Eigen::Index>(r % tr.t.size()), 0);
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf(
      "500 Hz sampling (assembly, %zu points x %d): %.3f us per point (build_trajectory, "
      "no bands)%s\n",
      points / static_cast<std::size_t>(repeats), repeats, s / static_cast<double>(points) * 1e6,
      sink == 12345.678 ? "!" : "");
  runtime::PlanSampler plan(*assembly.exe, *tree);
  Eigen::MatrixXd state(assembly.exe->n_dofs, 3);
  const auto grid = runtime::time_grid(plan.duration(), kDt);
  t0 = Clock::now();
  for (int r = 0; r < repeats; ++r) {
    std::size_t k = 0;
    for (double t : grid) {
      while (k + 1 < plan.segments() && t >= plan.segment_start(k + 1)) ++k;
      plan.sample(k, t, 2, state);
      sink += state(0, 1);
    }
  }
  const double s2 = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("500 Hz sampling (PlanSampler::sample alone): %.3f us per point%s\n",
              s2 / static_cast<double>(grid.size() * static_cast<std::size_t>(repeats)) * 1e6,
              sink == 12345.678 ? "!" : "");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const int random_runs = argc > 1 ? std::atoi(argv[1]) : 100;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 200;
  if (random_runs < 0 || repeats < 1) {
    std::fprintf(stderr, "usage: bench_trajectory [RANDOM_RUNS>=0] [SAMPLING_REPEATS>=1]\n");
    return 2;
  }
  const std::string examples = std::string(MPG_SOURCE_DIR) + "/examples/";
  Task ttt, assembly;
  if (!load(ttt, examples + "tictactoe/", "tictactoe") ||
      !load(assembly, examples + "assembly/", "assembly"))
    return 1;
  set(ttt, "initial", runtime::Value::make_point(end_of(ttt, "home")));
  set(assembly, "initial", runtime::Value::make_point(end_of(assembly, "home")));
  set(assembly, "targets", assembly_targets());
  auto ttt_targets = [&](const char* stone, const char* field) {
    runtime::Value m = runtime::Value::make_map();
    m.at_key("stone") = point_list({end_of(ttt, stone)});
    m.at_key("field") = point_list({end_of(ttt, field)});
    return m;
  };
  std::printf("%-34s | %-19s | %-15s | %-15s | %-17s | %-17s\n", "", "velocity step",
              "acc at trans.", "acc inside", "jerk at trans.", "jerk inside");
  std::printf("%-34s | %9s %9s | %7s %7s | %7s %7s | %9s %7s | %9s %7s\n", "run (before | after)",
              "before", "after", "before", "after", "before", "after", "before", "after", "before",
              "after");
  Figures all_before, all_after;
  int failed = 0;
  for (auto [stone, field] : {std::pair{"pick_far", "place_left"}, {"pick_near", "place_right"}}) {
    set(ttt, "targets", ttt_targets(stone, field));
    auto b = figures(ttt, false, 0), a = figures(ttt, true, 0);
    if (!b || !a) return 1;
    print(fmt::format("tic-tac-toe {}/{}", stone, field).c_str(), *b, *a);
  }
  auto b = figures(assembly, false, 0), a = figures(assembly, true, 0);
  if (!b || !a) return 1;
  print("assembly (8 targets, seed 0)", *b, *a);
  std::mt19937_64 rng(7);
  const char* stones[] = {"pick_far", "pick_near"};
  const char* fields[] = {"place_left", "place_right"};
  for (int i = 0; i < random_runs; ++i) {
    const std::uint64_t seed = rng() % 100000;
    Task& t = i % 2 == 0 ? ttt : assembly;
    if (i % 2 == 0) set(ttt, "targets", ttt_targets(stones[rng() % 2], fields[rng() % 2]));
    auto rb = figures(t, false, seed), ra = figures(t, true, seed);
    if (!rb || !ra) {
      ++failed;
      continue;
    }
    all_before.merge(*rb);
    all_after.merge(*ra);
  }
  print(fmt::format("{} random runs ({} failed)", random_runs, failed).c_str(), all_before,
        all_after);
  std::printf(
      "largest position jump at a transition over the random runs: before %.2e, after %.2e\n",
      all_before.jump, all_after.jump);

  return time_sampling(assembly, repeats) ? 0 : 1;
}
