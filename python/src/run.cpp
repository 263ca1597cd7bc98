// SPDX-License-Identifier: Apache-2.0
// Program.run and Program.run_many (python/): the attribute interpreter (runtime/) for targets
// given as NumPy arrays or primitive names, bound by runtime::bind_start as `mpgc run` binds
// them. A Result carries the sequence, the parse tree, the trajectory as a dict of arrays and,
// when no sequence satisfies the targets, the explanation.

#include <cmath>
#include <filesystem>
#include <sstream>

#include "python/src/common.hpp"
#include "runtime/batch.hpp"
#include "runtime/controller.hpp"
#include "runtime/output.hpp"
#include "runtime/params.hpp"
#include "runtime/replan.hpp"
#include "runtime/runtime.hpp"
#include "runtime/targets.hpp"

namespace mpg::python {
namespace {

/// What Python sees of one run.
struct Result {
  bool ok = false;
  std::uint64_t seed = 0;
  py::list sequence;
  py::object tree = py::none(), trajectory = py::none(), explanation = py::none(),
             error = py::none();
  py::object message = py::none();  ///< the Unsatisfiable exception's text (not ok, no error)
  std::string tree_text, tree_dot, json;
  py::object joint_trajectory = py::none();  ///< the JointTrajectory JSON (joint_trajectory=True)
  double speed_factor = 1.0;                 ///< the slow-down fit_limits applied
};

/// What Program.run asks beyond a run (the re-planning state and the controller's plan), as
/// Python gives it.
struct RunExtras {
  py::object start_velocity = py::none(), start_acceleration = py::none();
  std::string current;
  std::vector<std::string> done;
  runtime::ControllerRequest controller;
  bool controller_asked = false;  ///< joints, limits, fit_limits or joint_trajectory given
};

/// A 1-D array (or sequence) of numbers as a vector; empty for None.
Eigen::VectorXd vector_of(const py::handle& v, const char* what) {
  if (v.is_none()) return {};
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1)
    raise_value_error(std::string(what) + ": expected a 1-D array of numbers");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

/// Settings of a run besides its parameters (the flags of `mpgc run`).
using runtime::RunSettings;
/// The keyword arguments' defaults, the command line's.
const RunSettings kRunDefaults;

/// The keyword arguments shared by Program.run and run_many, as the run's settings (dt in
/// seconds, n_std in standard deviations, speed a factor of the phase rate).
RunSettings run_settings(double dt, double n_std, bool free_end, int max_depth,
                         std::uint64_t max_steps, std::uint64_t max_open, bool best, bool strict,
                         double speed) {
  RunSettings settings = kRunDefaults;
  settings.dt = dt;
  settings.n_std = n_std;
  settings.free_end = free_end;
  settings.max_depth = max_depth;
  settings.max_steps = max_steps;
  settings.max_open = max_open;
  settings.best = best;
  settings.strict = strict;
  settings.speed = speed;
  return settings;
}

/// A Python value as runtime::param_value reads it: bool, int (or anything with __index__),
/// float, str, a dict, a list, tuple or NumPy array (as nested lists).
runtime::ParamInput to_input(const py::handle& v) {
  using K = runtime::ParamInput::Kind;
  runtime::ParamInput in;
  // First: an array has __index__ too (for its single element).
  if (py::isinstance<py::array>(v)) return to_input(v.attr("tolist")());
  if (py::isinstance<py::bool_>(v)) {
    in.kind = K::Bool;
    in.boolean = v.cast<bool>();
  } else if (py::isinstance<py::float_>(v)) {
    in.kind = K::Number;
    in.number = v.cast<double>();
  } else if (PyIndex_Check(v.ptr()) != 0) {
    in.kind = K::Int;
    try {
      in.integer = v.cast<std::int64_t>();
    } catch (const py::cast_error&) {  // beyond 64 bits: not an int the grammar can hold
      in.kind = K::Null;
    }
  } else if (py::isinstance<py::str>(v)) {
    in.kind = K::String;
    in.text = v.cast<std::string>();
  } else if (py::isinstance<py::dict>(v)) {
    in.kind = K::Map;
    for (const auto& [key, e] : v.cast<py::dict>()) {
      in.keys.push_back(py::str(key));
      in.list.push_back(to_input(e));
    }
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    in.kind = K::List;
    for (const py::handle e : v) in.list.push_back(to_input(e));
  }
  return in;
}

/// Python's start keywords as runtime::bind_start takes them (None: not given).
struct StartKeywords {
  py::handle start, targets, viapoints, params;
};

runtime::StartInputs start_inputs(const StartKeywords& k) {
  runtime::StartInputs in;
  in.surface = runtime::InputSurface::Python;
  if (!k.start.is_none()) in.start = to_input(k.start);
  if (!k.targets.is_none()) {
    if (!py::isinstance<py::dict>(k.targets))
      raise_value_error("targets: expected a dict from keyword to a point or a list of points");
    for (const auto& [key, v] : k.targets.cast<py::dict>())
      in.targets.emplace_back(py::str(key), to_input(v));
  }
  if (!k.viapoints.is_none()) in.viapoints.push_back(to_input(k.viapoints));
  if (!k.params.is_none()) {
    if (!py::isinstance<py::dict>(k.params))
      raise_value_error("params: expected a dict from parameter name to value");
    for (const auto& [key, v] : k.params.cast<py::dict>())
      if (!v.is_none()) in.params.emplace_back(py::str(key), to_input(v));
  }
  return in;
}

std::vector<std::optional<runtime::Value>> bind_params(const runtime::Executable& exe,
                                                       const StartKeywords& given) {
  try {
    return runtime::bind_start(exe, start_inputs(given));
  } catch (const runtime::ParamError& e) {
    raise_value_error(e.message);
  }
}

std::shared_ptr<LibraryHandle> resolve_library(const ProgramHandle& h, const py::handle& library) {
  if (py::isinstance<LibraryHandle>(library)) return library.cast<std::shared_ptr<LibraryHandle>>();
  if (!library.is_none()) return load_library(library);
  if (h.library) return h.library;
  if (!h.program.library) return nullptr;
  // Relative to the grammar's folder, as `mpgc run` reads it.
  return load_library(py::str((std::filesystem::path(h.path).parent_path() / *h.program.library)
                                  .lexically_normal()
                                  .string()));
}

py::dict run_tree_dict(const runtime::Executable& exe, const runtime::TreeNode& n) {
  py::dict d;
  d["symbol"] = exe.symbols[n.symbol].name;
  d["terminal"] = n.code < 0;
  if (n.code >= 0) {
    const runtime::Code& c = exe.codes[static_cast<std::size_t>(n.code)];
    d["production"] = c.label;
    d["probability"] = c.probability;
  }
  py::list kids;
  for (const auto& c : n.children)
    if (c) kids.append(run_tree_dict(exe, *c));
  d["children"] = kids;
  return d;
}

py::dict trajectory_dict(const runtime::Executable& exe, const runtime::TreeNode& tree, double dt) {
  runtime::Trajectory tr;
  {
    py::gil_scoped_release release;
    tr = runtime::build_trajectory(exe, tree, dt);
  }
  const auto seq = runtime::leaves(tree);
  py::list primitive;
  for (int s : tr.segment)
    primitive.append(exe.symbols[seq[static_cast<std::size_t>(s)]->symbol].name);
  py::dict d;
  d["t"] = py::array_t<double>(static_cast<py::ssize_t>(tr.t.size()), tr.t.data());
  d["segment"] = py::array_t<int>(static_cast<py::ssize_t>(tr.segment.size()), tr.segment.data());
  d["primitive"] = py::module_::import("numpy").attr("array")(primitive, "str");
  d["q"] = to_numpy(tr.mean);
  d["qd"] = to_numpy(tr.velocity);
  d["qdd"] = to_numpy(tr.acceleration);
  d["sigma"] = to_numpy(tr.sigma);
  d["q_lo"] = to_numpy(Eigen::MatrixXd(tr.mean - 2.0 * tr.sigma));
  d["q_hi"] = to_numpy(Eigen::MatrixXd(tr.mean + 2.0 * tr.sigma));
  d["segment_start"] = py::array_t<double>(static_cast<py::ssize_t>(tr.segment_start.size()),
                                           tr.segment_start.data());
  d["jumps"] = py::array_t<double>(static_cast<py::ssize_t>(tr.jumps.size()), tr.jumps.data());
  d["duration"] = tr.duration;
  d["dofs"] = exe.dof_names;
  return d;
}

Result to_result(const runtime::Executable& exe, const runtime::RunResult& r, std::uint64_t seed,
                 const SourceManager& sources, double dt) {
  Result out;
  out.seed = seed;
  out.ok = r.ok;
  out.json = runtime::run_json(exe, r, seed, &sources);
  if (r.error) {
    Diagnostics d;
    runtime::report_run_error(d, *r.error, seed);
    std::ostringstream text;
    d.print(text, sources, false);
    out.error = py::str(text.str());
    return out;
  }
  if (!r.ok) {
    out.explanation =
        py::str(r.explanation ? runtime::format_explanation(exe, *r.explanation, &sources) : "");
    out.message = py::str(runtime::unsatisfiable_message(exe, r.explanation.get(), &sources));
    return out;
  }
  for (const runtime::TreeNode* leaf : runtime::leaves(*r.tree))
    out.sequence.append(exe.symbols[leaf->symbol].name);
  out.tree = run_tree_dict(exe, *r.tree);
  out.tree_text = runtime::format_tree(exe, *r.tree);
  out.tree_dot = ir::print_dot(runtime::tree_graph(exe, *r.tree));
  if (exe.library) out.trajectory = trajectory_dict(exe, *r.tree, dt);
  return out;
}

/// Lowers the program against its library and runs it for every seed, in parallel.
std::vector<Result> run_seeds(const ProgramHandle& h, const py::handle& library,
                              const StartKeywords& params, const std::vector<std::uint64_t>& seeds,
                              RunSettings s, const RunExtras& extras) {
  if (!(s.dt > 0) || !(s.n_std > 0) || !(s.speed > 0) || !std::isfinite(s.speed))
    raise_value_error("dt, n_std and speed must be > 0");
  const auto lib = resolve_library(h, library);
  Diagnostics diags;
  auto exe = runtime::lower(h.program, lib ? &lib->library : nullptr, diags);
  if (!exe) raise_compile_error(diags, h.sources);
  const runtime::ReplanInput replan{vector_of(extras.start_velocity, "start_velocity"),
                                    vector_of(extras.start_acceleration, "start_acceleration"),
                                    extras.current, extras.done};
  if (auto ok = runtime::apply_replan(replan, *exe, s); !ok) raise_value_error(ok.error());
  const auto bound = bind_params(*exe, params);
  std::vector<runtime::RunResult> runs;
  runs.reserve(seeds.size());
  std::string error;
  bool started = false;
  {
    py::gil_scoped_release release;
    started = runtime::run_batch<runtime::RunResult>(
        seeds.size(), s.max_depth, 0,
        [&](std::size_t k) { return runtime::run(*exe, s.options(seeds[k], bound, &h.sources)); },
        [&](runtime::RunResult r) { runs.push_back(std::move(r)); }, error);
  }
  if (!started) raise_with(exceptions().run_error, error, {});
  // The controller's plan of the first run, as `mpgc run --joints --limits --fit-limits
  // --joint-trajectory` makes it.
  std::optional<runtime::ControllerPlan> plan;
  if (extras.controller_asked && !runs.empty() && runs[0].ok && runs[0].tree) {
    runtime::ControllerRequest request = extras.controller;
    request.dt = s.dt;
    Expected<runtime::ControllerPlan> made = [&] {
      py::gil_scoped_release release;
      return runtime::controller_plan(*exe, runs[0].tree, request);
    }();
    if (!made) raise_with(exceptions().run_error, made.error(), {});
    runs[0].tree = made->tree;
    plan = std::move(*made);
  }
  std::vector<Result> out;
  for (std::size_t k = 0; k < seeds.size(); ++k)
    out.push_back(to_result(*exe, runs[k], seeds[k], h.sources, s.dt));
  if (plan) {
    out[0].speed_factor = plan->factor;
    if (extras.controller.joint_trajectory) out[0].joint_trajectory = py::str(plan->json);
  }
  return out;
}

using ProgramClass = py::class_<ProgramHandle, std::shared_ptr<ProgramHandle>>;

/// mpg.Result, the outcome of one run.
void bind_result(py::module_& m) {
  py::class_<Result>(m, "Result", "The outcome of one run of a program (Program.run).")
      .def_readonly("ok", &Result::ok, "A sequence satisfies the targets.")
      .def_readonly("seed", &Result::seed, "The run's seed.")
      .def_readonly("sequence", &Result::sequence, "The produced primitives, in order.")
      .def_readonly("tree", &Result::tree,
                    "The parse tree as nested dicts (symbol, production, probability, children).")
      .def_readonly("tree_text", &Result::tree_text,
                    "The parse tree as `mpgc run --tree` prints it.")
      .def_readonly("tree_dot", &Result::tree_dot,
                    "The parse tree as Graphviz dot text, as `mpgc run --dot` writes it.")
      .def_readonly(
          "trajectory", &Result::trajectory,
          "Dict of arrays on the global time grid: t (s), segment, primitive, q, qd (units/s), qdd "
          "(units/s^2), sigma (0 on held DOFs), q_lo, q_hi (mean -/+ 2 sigma, samples x D), "
          "segment_start, jumps, duration, dofs; None without a library.")
      .def_readonly("explanation", &Result::explanation,
                    "Why no sequence satisfies the targets (ok False).")
      .def_readonly("error", &Result::error, "The error that stopped the run, or None.")
      .def_readonly("json", &Result::json, "The run as `mpgc run --json` prints it.")
      .def_readonly("joint_trajectory", &Result::joint_trajectory,
                    "The JointTrajectory-shaped JSON text (joint_trajectory=True), as `mpgc run "
                    "--joint-trajectory` writes it; None otherwise.")
      .def_readonly("speed_factor", &Result::speed_factor,
                    "The speed factor fit_limits applied (every duration divided by it); 1.0 "
                    "without it.")
      .def("__repr__", [](const Result& r) {
        return std::string("<mpg.Result ok=") + (r.ok ? "True" : "False") + ">";
      });
}

/// Program.run: one run, raising on an error or when no sequence satisfies the targets.
void bind_program_run(ProgramClass& program) {
  program.def(
      "run",
      [](const ProgramHandle& h, const LibraryArg& library, const PointArg& start,
         const TargetsArg& targets, const ViapointsArg& viapoints, const ParamsArg& params,
         std::uint64_t seed, double dt, double n_std, bool free_end, int max_depth,
         std::uint64_t max_steps, std::uint64_t max_open, bool best, bool strict, double speed,
         const OptionalArrayArg& start_velocity, const OptionalArrayArg& start_acceleration,
         const std::string& current, const std::vector<std::string>& done, const RateArg& rate,
         const std::string& joints, const std::string& limits, bool fit_limits,
         bool joint_trajectory) {
        if (!rate.is_none() && !(rate.cast<double>() > 0)) raise_value_error("rate must be > 0");
        const RunSettings settings =
            run_settings(rate.is_none() ? dt : 1.0 / rate.cast<double>(), n_std, free_end,
                         max_depth, max_steps, max_open, best, strict, speed);
        RunExtras extras{py::reinterpret_borrow<py::object>(start_velocity),
                         py::reinterpret_borrow<py::object>(start_acceleration),
                         current,
                         done,
                         {.joints = joints,
                          .limits = limits,
                          .fit_limits = fit_limits,
                          .dt = kRunDefaults.dt,
                          .joint_trajectory = joint_trajectory},
                         !joints.empty() || !limits.empty() || fit_limits || joint_trajectory};
        Result r =
            run_seeds(h, library, {start, targets, viapoints, params}, {seed}, settings, extras)
                .front();
        if (!r.error.is_none()) raise_with(exceptions().run_error, py::str(r.error), {});
        if (!r.ok) {
          py::dict attrs;
          attrs["explanation"] = r.explanation;
          raise_with(exceptions().unsatisfiable, r.message.cast<std::string>(), attrs);
        }
        return r;
      },
      py::arg("library") = py::none(), py::arg("start") = py::none(),
      py::arg("targets") = py::none(), py::arg("viapoints") = py::none(),
      py::arg("params") = py::none(), py::arg("seed") = 0, py::arg("dt") = kRunDefaults.dt,
      py::arg("n_std") = kRunDefaults.n_std, py::arg("free_end") = kRunDefaults.free_end,
      py::arg("max_depth") = kRunDefaults.max_depth, py::arg("max_steps") = kRunDefaults.max_steps,
      py::arg("max_open") = kRunDefaults.max_open, py::arg("best") = kRunDefaults.best,
      py::arg("strict") = kRunDefaults.strict, py::arg("speed") = kRunDefaults.speed,
      py::arg("start_velocity") = py::none(), py::arg("start_acceleration") = py::none(),
      py::arg("current") = "", py::arg("done") = std::vector<std::string>{},
      py::arg("rate") = py::none(), py::arg("joints") = "", py::arg("limits") = "",
      py::arg("fit_limits") = false, py::arg("joint_trajectory") = false,
      "Runs the program once for targets (Sec. 8): `start` is the initial state, `targets` maps "
      "each keyword to a point or a list of points, `viapoints` is a list of points (a point is D "
      "numbers or a primitive's name, 'PRIMITIVE[@PHASE]', its mean there), `params` "
      "sets other start parameters by name. `library` is a promp.Library or a path (default: the "
      "program's `library \"...\"`). `best` returns the most probable satisfying derivation "
      "instead of one drawn in proportion to its probability. Re-planning from a moving state: "
      "`start_velocity` (units/s), `start_acceleration`, `current` (\"PRIMITIVE@PHASE\") and "
      "`done` (the primitives executed before it) are `--start-velocity`, "
      "`--start-acceleration`, `--current` and `--done`. A controller's plan: `rate` (Hz, "
      "instead of dt), `joints` and `limits` (files), `fit_limits` and `joint_trajectory` (the "
      "JSON in Result.joint_trajectory) are `--rate`, `--joints`, `--limits`, `--fit-limits` and "
      "`--joint-trajectory`; a limit violation raises mpg.RunError. Returns a Result; raises "
      "mpg.Unsatisfiable (with "
      ".explanation) when no sequence satisfies the targets and mpg.RunError when the run stops "
      "on an error (`mpgc run`).");
}

/// Program.run_many: one run per seed, in parallel.
void bind_program_run_many(ProgramClass& program) {
  program.def(
      "run_many",
      [](const ProgramHandle& h, const std::vector<std::uint64_t>& seeds, const LibraryArg& library,
         const PointArg& start, const TargetsArg& targets, const ViapointsArg& viapoints,
         const ParamsArg& params, double dt, double n_std, bool free_end, int max_depth,
         std::uint64_t max_steps, std::uint64_t max_open, bool best, bool strict, double speed,
         const OptionalArrayArg& start_velocity, const OptionalArrayArg& start_acceleration,
         const std::string& current, const std::vector<std::string>& done) {
        const RunSettings settings =
            run_settings(dt, n_std, free_end, max_depth, max_steps, max_open, best, strict, speed);
        RunExtras extras;
        extras.start_velocity = py::reinterpret_borrow<py::object>(start_velocity);
        extras.start_acceleration = py::reinterpret_borrow<py::object>(start_acceleration);
        extras.current = current;
        extras.done = done;
        return run_seeds(h, library, {start, targets, viapoints, params}, seeds, settings, extras);
      },
      py::arg("seeds"), py::arg("library") = py::none(), py::arg("start") = py::none(),
      py::arg("targets") = py::none(), py::arg("viapoints") = py::none(),
      py::arg("params") = py::none(), py::arg("dt") = kRunDefaults.dt,
      py::arg("n_std") = kRunDefaults.n_std, py::arg("free_end") = kRunDefaults.free_end,
      py::arg("max_depth") = kRunDefaults.max_depth, py::arg("max_steps") = kRunDefaults.max_steps,
      py::arg("max_open") = kRunDefaults.max_open, py::arg("best") = kRunDefaults.best,
      py::arg("strict") = kRunDefaults.strict, py::arg("speed") = kRunDefaults.speed,
      py::arg("start_velocity") = py::none(), py::arg("start_acceleration") = py::none(),
      py::arg("current") = "", py::arg("done") = std::vector<std::string>{},
      "Runs once per seed, in parallel without the GIL (`mpgc run -n`). Returns one Result per "
      "seed; unsatisfiable runs have ok False and an explanation, failed runs an error.");
}

}  // namespace

void bind_run(py::module_& m) {
  bind_result(m);
  auto program = py::reinterpret_borrow<ProgramClass>(py::object(m.attr("Program")));
  bind_program_run(program);
  bind_program_run_many(program);
}

}  // namespace mpg::python
