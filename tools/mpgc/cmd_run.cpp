// SPDX-License-Identifier: Apache-2.0
// `mpgc run G.mpg [--library L] [--start …] [--target KEY=…] [--viapoint …] [--param N=V] …`:
// binds the start parameters, runs the attribute interpreter for one or more seeds (tools/).
#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "report/figures.hpp"
#include "report/graph.hpp"
#include "report/html.hpp"
#include "runtime/batch.hpp"
#include "runtime/controller.hpp"
#include "runtime/library_use.hpp"
#include "runtime/output.hpp"
#include "runtime/params.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/replan.hpp"
#include "runtime/runtime.hpp"
#include "runtime/targets.hpp"
#include "tools/mpgc/driver.hpp"
#include "tools/mpgc/run_inputs.hpp"
#include "util/buffered_output.hpp"

namespace mpg::cli {

namespace {

struct RunFlags : RunInputs {
  std::string file, library, dot, trajectory, log, plot, plot_tree, report;
  std::string joint_trajectory, joints, limits;
  runtime::ReplanText replan;  // --start-velocity, --start-acceleration, --current, --done
  std::vector<std::string> speed;
  double rate = 0.0;  // Hz; 0: --dt
  bool fit_limits = false;
  int count = 1;
  int threads = 0;  // 0: all cores
  bool json = false, tree = false;
  CompileFlags flags;
};

struct UsageError {
  std::string message;
};

/// A text as the start inputs take it from a flag.
runtime::ParamInput text_input(std::string text) {
  runtime::ParamInput in;
  in.kind = runtime::ParamInput::Kind::String;
  in.text = std::move(text);
  return in;
}

/// The flags' start inputs: KEY=… and NAME=… split, --start-file read. A malformed flag is a
/// usage error.
runtime::StartInputs start_inputs(const RunInputs& o) {
  runtime::StartInputs in;
  if (!o.start.empty()) in.start = text_input(o.start);
  if (!o.start_file.empty()) {
    std::string error;
    auto t = read_file(o.start_file, error);
    if (!t) throw UsageError{error};
    in.start = text_input(std::move(*t));
  }
  for (const std::string& t : o.targets) {
    auto eq = t.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError{fmt::format("--target {}: expected KEY=x1,…,xD", t)};
    in.targets.emplace_back(t.substr(0, eq), text_input(t.substr(eq + 1)));
  }
  for (const std::string& v : o.viapoints) in.viapoints.push_back(text_input(v));
  for (const std::string& p : o.params) {
    auto eq = p.find('=');
    if (eq == std::string::npos)
      throw UsageError{fmt::format("--param {}: expected NAME=VALUE", p)};
    in.params.emplace_back(p.substr(0, eq), text_input(p.substr(eq + 1)));
  }
  return in;
}

/// --report: the first run as one self-contained HTML page (report/html.hpp), written atomically.
bool write_report(const RunFlags& o, const runtime::Executable& exe, const Loaded& loaded,
                  const runtime::TreeNode& tree, const std::string& library_path,
                  std::string& error) {
  const report::GrammarPart grammar{.path = o.file, .text = loaded.sources.file(0).text()};
  const report::LibraryPart library{.library = exe.library, .path = library_path};
  const report::RunPart run{.exe = &exe, .tree = &tree, .dt = o.rate > 0 ? 1.0 / o.rate : o.dt};
  std::string command = "mpgc run " + o.file;
  if (!o.library.empty()) command += " --library " + o.library;
  const report::ReportInput in{.title = "mpgc run: " + o.file,
                               .command = command + o.arguments(),
                               .grammar = &grammar,
                               .library = exe.library ? &library : nullptr,
                               .run = &run};
  std::string html;
  if (!report::report_html(in, html, error)) {
    error = o.report + ": " + error;
    return false;
  }
  return write_file_atomic(o.report, html, error);
}

/// What a run needs once the flags are checked: the compiled program bound to its library,
/// the start parameters and the settings of every seed.
struct PreparedRun {
  Loaded loaded;
  runtime::ProgramLibrary bound;
  std::optional<runtime::Executable> exe;
  std::vector<std::optional<runtime::Value>> params;
  runtime::RunSettings settings;
};

/// Loads, lowers and binds; prints why and returns the exit code when it cannot (0 on success).
int prepare_run(const RunFlags& o, PreparedRun& p) {
  std::string error;
  if (!check_depth(o, error)) {
    print_command_error("run", error);
    return kExitUsage;
  }
  p.loaded = load_program(o.file, o.flags);
  if (!p.loaded.program) return kExitDiagnostics;
  p.loaded.diagnostics.clear();  // printed; the settings (-Werror, -Wno-…) stay
  Diagnostics& diags = p.loaded.diagnostics;
  p.bound = runtime::load_program_library(*p.loaded.program, o.file, o.library, diags, false);
  if (!p.bound.failed)
    p.exe = runtime::lower(*p.loaded.program, p.bound.library ? &*p.bound.library : nullptr, diags);
  print_diagnostics(p.loaded);
  if (!p.exe) return kExitDiagnostics;
  auto params = bind_start(o, *p.exe, error);
  if (!params) {
    print_command_error("run", error);
    return kExitUsage;
  }
  p.params = std::move(*params);
  if (o.count < 1) {
    print_command_error("run", "-n must be at least 1");
    return kExitUsage;
  }
  p.settings = o;
  if (o.rate > 0) p.settings.dt = 1.0 / o.rate;
  for (const std::string& speed : o.speed) {
    if (auto r = runtime::parse_speed(speed, *p.exe, p.settings.speed, p.settings.speeds); !r) {
      print_command_error("run", r.error());
      return kExitUsage;
    }
  }
  if (auto r = runtime::apply_replan(o.replan, *p.exe, p.settings); !r) {
    print_command_error("run", r.error());
    return kExitUsage;
  }
  return kExitOk;
}

/// One run as printed: stdout and stderr text and its exit code.
struct PrintedRun {
  std::string out, err;
  int code = kExitOk;
};

/// The text of one run: its sequence (and tree), its JSON, or why it failed.
PrintedRun print_run(const RunFlags& o, const PreparedRun& p, const runtime::RunResult& r,
                     std::uint64_t seed) {
  PrintedRun out;
  const runtime::Executable& exe = *p.exe;
  if (r.error) {
    Diagnostics d;
    runtime::report_run_error(d, *r.error, seed);
    std::ostringstream err;
    d.print(err, p.loaded.sources, false);
    out.err = err.str();
    out.code = kExitDiagnostics;
  }
  if (o.json) {
    out.out = runtime::run_json(exe, r, seed, &p.loaded.sources) + "\n";
    if (!r.ok && !r.error) out.code = kExitUnsatisfiable;
    return out;
  }
  if (r.error) return out;
  std::string prefix = o.count > 1 ? fmt::format("seed {}: ", seed) : "";
  if (!r.ok) {
    out.err =
        fmt::format("mpgc run: {}{}", prefix,
                    runtime::unsatisfiable_message(exe, r.explanation.get(), &p.loaded.sources));
    out.code = kExitUnsatisfiable;
    return out;
  }
  out.out = prefix + "sequence: " + runtime::format_sequence(exe, *r.tree) + "\n";
  if (o.tree) out.out += runtime::format_tree(exe, *r.tree);
  return out;
}

/// Runs every seed as a batch, printing each run as it ends. Only the first seed's result (for
/// --dot, --plot-tree, --trajectory) is kept, so -n 10000 holds text, not 10000 trees of
/// conditioned ProMPs. `code` becomes 1 if any run failed with an error, else 3 if any found no
/// sequence. Returns false after printing why when the batch could not start.
bool run_seeds(const RunFlags& o, const PreparedRun& p, BufferedWriter& out,
               runtime::RunResult& first, std::string& log, int& code) {
  auto evaluate = [&](std::size_t k) {
    runtime::RunOptions ro = p.settings.options(o.seed + k, p.params, &p.loaded.sources);
    if (k == 0 && !o.log.empty()) ro.log = &log;
    runtime::RunResult r = runtime::run(*p.exe, ro);
    PrintedRun printed = print_run(o, p, r, o.seed + k);
    if (k == 0) first = std::move(r);
    return printed;
  };
  code = kExitOk;
  auto deliver = [&](const PrintedRun& printed) {
    std::cerr << printed.err;
    out.put(printed.out);
    out.maybe_flush();
    if (printed.code == kExitDiagnostics) code = printed.code;
    if (printed.code == kExitUnsatisfiable && code == kExitOk) code = printed.code;
  };
  std::string error;
  if (!runtime::run_batch<PrintedRun>(static_cast<std::size_t>(o.count), o.max_depth, o.threads,
                                      evaluate, deliver, error)) {
    print_command_error("run", error);
    return false;
  }
  out.flush();
  return true;
}

/// --joints, --limits, --fit-limits, --joint-trajectory: the controller's plan of the first run,
/// which replaces its tree (re-timed). Returns false after printing why.
bool write_controller_plan(const RunFlags& o, const PreparedRun& p, runtime::RunResult& first,
                           BufferedWriter& out) {
  const runtime::ControllerRequest request{.joints = o.joints,
                                           .limits = o.limits,
                                           .fit_limits = o.fit_limits,
                                           .dt = p.settings.dt,
                                           .joint_trajectory = !o.joint_trajectory.empty()};
  auto plan = runtime::controller_plan(*p.exe, first.tree, request);
  if (!plan) {
    print_command_error("run", plan.error());
    return false;
  }
  first.tree = plan->tree;
  if (o.fit_limits)
    out.put(fmt::format("speed factor: {:.4f} (--fit-limits: every duration x {:.4f})\n",
                        plan->factor, 1.0 / plan->factor));
  out.flush();
  std::string error;
  if (!o.joint_trajectory.empty() && !write_file_atomic(o.joint_trajectory, plan->json, error)) {
    print_command_error("run", error);
    return false;
  }
  return true;
}

/// --dot, --plot-tree, --report, --plot and --trajectory of the first run. Returns the exit
/// code (0 when every file was written).
int write_first_run(const RunFlags& o, const PreparedRun& p, const runtime::TreeNode& tree) {
  const runtime::Executable& exe = *p.exe;
  std::string error;
  auto failed = [&] {
    print_command_error("run", error);
    return kExitDiagnostics;
  };
  if (!o.dot.empty() &&
      !write_file_atomic(o.dot, ir::print_dot(runtime::tree_graph(exe, tree)), error))
    return failed();
  if (!o.plot_tree.empty() &&
      !report::write_graph(runtime::tree_graph(exe, tree), o.plot_tree, error))
    return failed();
  if (!o.report.empty() && !write_report(o, exe, p.loaded, tree, p.bound.path, error))
    return failed();
  if ((!o.plot.empty() || !o.trajectory.empty()) && !exe.library) {
    print_command_error(
        "run", fmt::format("{} needs a ProMP library", o.plot.empty() ? "--trajectory" : "--plot"));
    return kExitUsage;
  }
  if (!o.plot.empty()) {
    auto traj = runtime::build_trajectory(exe, tree, p.settings.dt);
    if (!report::write_figure(report::run_figure(exe, tree, traj, o.file), o.plot, error))
      return failed();
  }
  if (!o.trajectory.empty()) {
    auto traj = runtime::build_trajectory(exe, tree, p.settings.dt);
    if (!write_file_atomic(o.trajectory, runtime::trajectory_csv(exe, tree, traj), error))
      return failed();
  }
  return kExitOk;
}

int run_command(const RunFlags& o) {
  PreparedRun p;
  if (int code = prepare_run(o, p); code != kExitOk) return code;
  runtime::RunResult first;
  std::string log, error;
  BufferedWriter out;
  int code = kExitOk;
  if (!run_seeds(o, p, out, first, log, code)) return kExitDiagnostics;
  if (!o.log.empty() && !write_file_atomic(o.log, log, error)) {
    print_command_error("run", error);
    return kExitDiagnostics;
  }
  if (!first.ok || !first.tree) return code;
  if ((!o.joint_trajectory.empty() || !o.limits.empty() || !o.joints.empty() || o.fit_limits) &&
      !write_controller_plan(o, p, first, out))
    return kExitDiagnostics;
  if (int written = write_first_run(o, p, *first.tree); written != kExitOk) return written;
  return code;
}

}  // namespace

void RunInputs::add_to(CLI::App& app) {
  auto* start_option = app.add_option(
      "--start", start, "Initial state q1,…,qD (or PRIMITIVE[@PHASE]: a primitive's mean)");
  app.add_option("--start-file", start_file, "File holding the initial state")
      ->excludes(start_option);
  app.add_option("--target", targets, "KEY=x1,…,xD: a target point (repeat for more)");
  app.add_option("--viapoint", viapoints, "x1,…,xD: a via point, in order (repeatable)");
  app.add_option("--param", params, "NAME=VALUE for another start parameter (repeatable)");
  app.add_option("--seed", seed, "Seed of the first run")->capture_default_str();
  app.add_option("--dt", dt, "Period of the trajectory's global time grid, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--n-std", n_std,
                 "Reachability radius in standard deviations (the paper's 2 sigma)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--free-end", free_end,
               "Let a primitive's end follow its pinned start (default: the start keeps the goal)");
  app.add_option("--max-depth", max_depth,
                 fmt::format("Budget: nested non-terminal evaluations (at most {})",
                             runtime::Limits::kMaxDepth))
      ->capture_default_str();
  app.add_option("--max-steps", max_steps, "Budget: evaluation steps per run")
      ->capture_default_str();
  app.add_option("--max-open", max_open,
                 "Budget: partial derivations waiting in the search at once (memory)")
      ->capture_default_str();
  app.add_flag("--strict", strict,
               "A value error in an alternative (index out of range, missing key, division by "
               "zero, integer overflow) stops the run instead of failing that alternative");
  app.add_flag("--best", best,
               "The most probable derivation that satisfies every assert (seed-independent), "
               "instead of one drawn in proportion to its probability");
}

bool RunInputs::any_start() const {
  return !start.empty() || !start_file.empty() || !targets.empty() || !viapoints.empty() ||
         !params.empty();
}

std::string RunInputs::arguments() const {
  std::string c;
  if (!start.empty()) c += " --start " + start;
  if (!start_file.empty()) c += " --start-file " + start_file;
  for (const std::string& t : targets) c += " --target " + t;
  for (const std::string& v : viapoints) c += " --viapoint " + v;
  for (const std::string& p : params) c += " --param " + p;
  if (best) c += " --best";
  if (strict) c += " --strict";
  return c + fmt::format(" --seed {}", seed);
}

std::optional<std::vector<std::optional<runtime::Value>>> bind_start(const RunInputs& in,
                                                                     const runtime::Executable& exe,
                                                                     std::string& error) {
  try {
    return runtime::bind_start(exe, start_inputs(in));
  } catch (const UsageError& e) {
    error = e.message;
  } catch (const runtime::ParamError& e) {
    error = e.message;
  }
  return std::nullopt;
}

bool check_depth(const RunInputs& in, std::string& error) {
  if (in.max_depth >= 0 && in.max_depth <= runtime::Limits::kMaxDepth) return true;
  error = fmt::format(
      "--max-depth {} is outside [0, {}], the documented maximum "
      "(docs/runtime.md)",
      in.max_depth, runtime::Limits::kMaxDepth);
  return false;
}

void add_run_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand(
      "run", "Produce a sequence of primitives for given targets (attribute evaluation, Sec. 8)");
  auto o = std::make_shared<RunFlags>();
  cmd->add_option("FILE", o->file, "Grammar file")->required();
  cmd->add_option(
      "--library", o->library,
      "ProMP library (default: the grammar's `library \"…\"`, relative to the grammar)");
  o->add_to(*cmd);
  cmd->add_option("-n", o->count, "Number of runs (seeds S, S+1, …), in parallel")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads,
                  "Threads for -n (default: all cores); the output does not depend on it")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--json", o->json, "One JSON object per run and line");
  cmd->add_flag("--tree", o->tree, "Print the parse tree (Fig. 9)");
  cmd->add_option("--dot", o->dot, "Write the parse tree of the first run as Graphviz dot");
  cmd->add_option("--plot-tree", o->plot_tree,
                  "Figure of the first run's parse tree, laid out by Graphviz (.svg or .png)");
  cmd->add_option("--report", o->report,
                  "Write the first run as one self-contained HTML page (sequence, numbers, tree, "
                  "trajectory, library, grammar)");
  cmd->add_option("--trajectory", o->trajectory, "Write the first run's trajectory as CSV");
  cmd->add_option("--plot", o->plot, "Figure of the first run's trajectory per DOF (.svg or .png)");
  cmd->add_option("--log", o->log, "Write every evaluation step of the first run as JSON lines");
  cmd->add_option("--rate", o->rate, "Sample rate of the global time grid, Hz (instead of --dt)")
      ->check(CLI::PositiveNumber)
      ->excludes("--dt");
  cmd->add_option("--speed", o->speed,
                  "F: every primitive's phase rate times F; PRIMITIVE=F: one primitive's "
                  "(repeatable; the path stays)");
  cmd->add_option("--joint-trajectory", o->joint_trajectory,
                  "Write the first run as a JointTrajectory-shaped JSON (positions, velocities, "
                  "accelerations on the global grid)");
  cmd->add_option("--joints", o->joints,
                  "File of `DOF JOINT` lines: the controller's joints and their names");
  cmd->add_option("--limits", o->limits,
                  "File of joint limits (position, velocity, acceleration, jerk): the first run "
                  "is checked against them");
  cmd->add_flag("--fit-limits", o->fit_limits,
                "Slow the first run down (phase time scaling, the same path) until it respects "
                "--limits, and print the factor");
  cmd->add_option("--start-velocity", o->replan.velocity,
                  "v1,…,vD: the robot's velocity at the start, units/s (re-planning)");
  cmd->add_option("--start-acceleration", o->replan.acceleration,
                  "a1,…,aD: its acceleration, units/s^2 (default 0, free with --current)");
  cmd->add_option("--current", o->replan.current,
                  "PRIMITIVE@PHASE: the primitive the robot is running at --start; the plan "
                  "continues it from PHASE, then plans the rest with the targets left");
  cmd->add_option("--done", o->replan.done,
                  "A,B,…: the primitives of the sequence executed before --current, in order");
  o->flags.add_to(*cmd);
  cmd->callback([o, &registry] { registry.action = [o] { return run_command(*o); }; });
}

}  // namespace mpg::cli
