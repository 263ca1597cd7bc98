// SPDX-License-Identifier: Apache-2.0
// Tests of re-planning from a moving state (runtime/replan.hpp): a 1-DOF primitive continued
// from its phase against the closed-form interpolant, and re-plans from random mid-run states
// of tic-tac-toe and the assembly checked by finite differences against the given state.
#include <fmt/format.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>

#include <Eigen/LU>

#include "helpers.hpp"
#include "runtime/builtins.hpp"
#include "runtime/replan.hpp"
#include "runtime/trajectory.hpp"

using namespace mpg;

namespace {

const std::string kReplanExamples = std::string(MPG_SOURCE_DIR) + "/examples/";

/// A program compiled and lowered against a library built in memory.
struct InMemory {
  SourceManager sources;
  promp::Library library;
  std::optional<ir::Program> program;
  std::optional<runtime::Executable> exe;
};

/// One DOF, one primitive `a` with n RBFs, duration 2 s, mean weights w_i = sin(i), a full-rank
/// Sigma_w (0.01 I plus 0.005 between neighbours), and the grammar START -> a with sequencing.
std::unique_ptr<InMemory> one_dof(int n) {
  auto m = std::make_unique<InMemory>();
  m->library.dof_names = {"x"};
  promp::ProMP p;
  p.name = "a";
  p.basis = promp::make_basis(promp::BasisKind::Rbf, n);
  p.n_dofs = 1;
  p.duration = 2.0;
  p.mu_w.resize(n);
  p.Sigma_w = Eigen::MatrixXd::Identity(n, n) * 0.01;
  for (int i = 0; i < n; ++i) {
    p.mu_w[i] = std::sin(i);
    if (i + 1 < n) p.Sigma_w(i, i + 1) = p.Sigma_w(i + 1, i) = 0.005;
  }
  p.Sigma_obs = Eigen::MatrixXd::Identity(1, 1) * 1e-8;
  m->library.primitives.push_back(p);
  Diagnostics d;
  frontend::CompileOptions opts;
  opts.resolve_module = stdlib::find_module;
  opts.module_names = stdlib::module_names();
  m->program = frontend::compile_text(m->sources, "one.mpg",
                                      "grammar one\nuse sequencing\nterminal a\nstart START\n"
                                      "START -> a (1.0)\n",
                                      opts, d);
  REQUIRE(m->program);
  m->exe = runtime::lower(*m->program, &m->library, d);
  REQUIRE(m->exe);
  return m;
}

/// The RBF values at phase z by their definition (normalised Gaussians, centres i/(n-1), width
/// 1/(n-1)), and their phase derivatives by central differences of those values.
Eigen::VectorXd rbf(int n, double z) {
  Eigen::VectorXd b(n);
  const double h = 1.0 / (n - 1);
  for (int i = 0; i < n; ++i) b[i] = std::exp(-0.5 * std::pow((z - i * h) / h, 2));
  return b / b.sum();
}
Eigen::VectorXd rbf_d(int n, double z, int r) {
  const double e = 1e-4;
  if (r == 1) return (rbf(n, z + e) - rbf(n, z - e)) / (2 * e);
  return (rbf(n, z + e) - 2 * rbf(n, z) + rbf(n, z - e)) / (e * e);
}

/// Central (inside) or one-sided second-order (at the ends) difference of the plan's positions
/// at time t, step h: the velocity a controller reads from them.
Eigen::VectorXd fd_velocity(runtime::PlanSampler& plan, double t, double h, int D) {
  Eigen::MatrixXd x(D, 1);
  auto at = [&](double s) {
    plan.sample(plan.segment_at(s), s, 0, x);
    return Eigen::VectorXd(x.col(0));
  };
  if (t - h < 0) return (-3 * at(t) + 4 * at(t + h) - at(t + 2 * h)) / (2 * h);
  return (at(t + h) - at(t - h)) / (2 * h);
}

}  // namespace

TEST_CASE("1 DOF: the current primitive continues from its phase as the closed form says") {
  // Five weights, five exact rows: y(z0) = q, dy/dz(z0) = v T, y(1) = g, and rest at the end
  // (dy/dz = d2y/dz2 = 0). The conditioned mean is then the unique interpolant w = H^-1 y,
  // whatever Sigma_w is, with H from the RBFs' definition and finite differences.
  const int n = 5;
  auto m = one_dof(n);
  const double z0 = 0.3, v = -0.25, speed = 2.0;
  const double T = 2.0 / speed;  // the phase rate dz/dt = speed / duration
  runtime::RunOptions o;
  o.params.resize(m->exe->param_names.size());
  o.promp.speed = speed;
  o.promp.current = "a";
  o.promp.current_phase = z0;
  o.promp.start_velocity = Eigen::VectorXd::Constant(1, v);
  // The library's mean at z0 is sin-shaped; put the state within reach of its band.
  const promp::ProMP& a = m->library.primitives[0];
  const double mean_z0 = rbf(n, z0).dot(a.mu_w);
  o.params[static_cast<std::size_t>(m->exe->param_index("initial"))] =
      runtime::Value::make_point(Eigen::VectorXd::Constant(1, mean_z0 + 0.05));
  auto r = runtime::run(*m->exe, o);
  REQUIRE_FALSE(r.error);
  REQUIRE(r.ok);
  const double q0 = mean_z0 + 0.05;
  const double g = rbf(n, 1.0).dot(a.mu_w);  // the kept goal: the library mean's end
  Eigen::MatrixXd H(n, n);
  H.row(0) = rbf(n, z0).transpose();
  H.row(1) = rbf_d(n, z0, 1).transpose();
  H.row(2) = rbf(n, 1.0).transpose();
  H.row(3) = rbf_d(n, 1.0, 1).transpose();  // the Gaussians are analytic beyond 1 too
  H.row(4) = rbf_d(n, 1.0, 2).transpose();
  Eigen::VectorXd y(n);
  y << q0, v * T, g, 0.0, 0.0;
  const Eigen::VectorXd w = H.fullPivLu().solve(y);
  const auto seq = runtime::leaves(*r.tree);
  REQUIRE(seq.size() == 1);
  const promp::ProMP& run =
      runtime::current_promp(m->exe->symbols[seq[0]->symbol], seq[0]->terminal);
  CHECK(run.duration == Approx(T));
  // Finite differences of step 1e-4 leave the rows ~1e-8 off; the weights agree to 1e-5.
  for (int i = 0; i < n; ++i) CHECK(run.mu_w[i] == Approx(w[i]).margin(1e-5));
  // The plan lasts the rest of the phase, (1 - z0) T, and starts at the state.
  runtime::PlanSampler plan(*m->exe, *r.tree);
  CHECK(plan.duration() == Approx((1 - z0) * T));
  Eigen::MatrixXd x(1, 2);
  plan.sample(0, 0.0, 1, x);
  CHECK(x(0, 0) == Approx(q0).margin(1e-6));
  CHECK(fd_velocity(plan, 0.0, 1e-4, 1)[0] == Approx(v).margin(1e-5));
}

TEST_CASE("re-planning: a position out of the primitive's reach at its phase is reported") {
  auto m = one_dof(5);
  runtime::RunOptions o;
  o.params.resize(m->exe->param_names.size());
  o.params[static_cast<std::size_t>(m->exe->param_index("initial"))] =
      runtime::Value::make_point(Eigen::VectorXd::Constant(1, 5.0));
  o.promp.current = "a";
  o.promp.current_phase = 0.5;
  auto r = runtime::run(*m->exe, o);
  REQUIRE_FALSE(r.error);
  REQUIRE_FALSE(r.ok);
  REQUIRE(r.explanation);
  const std::string why = runtime::format_explanation(*m->exe, *r.explanation, &m->sources);
  CHECK(why.find("the robot's position is") != std::string::npos);
  CHECK(why.find("from a at phase 0.50 (DOF x)") != std::string::npos);
}

TEST_CASE("re-planning flags: errors name the flag") {
  auto m = one_dof(5);
  runtime::RunSettings s;
  auto apply = [&](const char* velocity, const char* current, const char* done) {
    runtime::ReplanText t;
    t.velocity = velocity;
    t.current = current;
    t.done = done;
    return runtime::apply_replan(t, *m->exe, s);
  };
  CHECK(apply("", "b@0.1", "").error() == "--current b@0.1: 'b' is not a terminal of the grammar");
  CHECK(apply("", "a@1", "").error() == "--current a@1: the phase 1 is outside [0, 1)");
  CHECK(apply("", "a@x", "").error() == "--current a@x: the phase 'x' is not a number");
  CHECK(apply("1,2", "", "").error() ==
        "--start-velocity: expected 1 values (the library's DOFs: x), got 2");
  CHECK(apply("", "", "a").error() == "--done needs --current: the primitive the robot is running");
  CHECK(apply("", "a@0.5", "a,,a").error() == "--done a,,a: primitive 2 is empty");
  REQUIRE(apply("0.5", "a@0.25", ""));
  CHECK(s.current == "a");
  CHECK(s.current_phase == 0.25);
  CHECK(s.start_velocity[0] == 0.5);
}

namespace {

struct Example {
  std::unique_ptr<test::Compiled> c;
  [[nodiscard]] Eigen::VectorXd end_of(const char* primitive) const {
    return promp::position_distribution(*c->library->find(primitive), 1.0).mean;
  }
};

Example example(const char* name) {
  Example e{test::compile(test::read_example(fmt::format("examples/{0}/{0}.mpg", name)),
                          kReplanExamples + fmt::format("{0}/{0}.promp.json", name))};
  REQUIRE(e.c->exe);
  return e;
}

using Targets = std::vector<std::pair<std::string, Eigen::VectorXd>>;

runtime::Value targets_value(const Targets& kv) {
  runtime::Value m = runtime::Value::make_map();
  for (const auto& [k, p] : kv) {
    runtime::Value& l = m.at_key(k);
    l.kind = runtime::Value::Kind::List;
    l.list.push_back(runtime::Value::make_point(p));
  }
  return m;
}

Targets assembly_targets() {
  Targets t;
  for (double a1 : {0.57, 0.59, 0.61, 0.63}) {
    Eigen::VectorXd q(8);
    q << a1, 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0;
    t.emplace_back("board", q);
  }
  for (double a1 : {0.98, 0.995, 1.01, 1.025}) {
    Eigen::VectorXd q(8);
    q << a1, 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0;
    t.emplace_back("screw", q);
  }
  return t;
}

runtime::RunOptions options(const Example& e, const Eigen::VectorXd& start, const Targets& t,
                            std::uint64_t seed) {
  runtime::RunOptions o;
  o.seed = seed;
  o.sources = &e.c->sources;
  o.params.resize(e.c->exe->param_names.size());
  o.params[static_cast<std::size_t>(e.c->exe->param_index("initial"))] =
      runtime::Value::make_point(start);
  o.params[static_cast<std::size_t>(e.c->exe->param_index("targets"))] = targets_value(t);
  return o;
}

/// The targets each leaf of a plan traversed: (key, point, phase), in sequence order.
struct Traversed {
  std::size_t leaf;
  std::string key;
  Eigen::VectorXd point;
  double phase;
};
std::vector<Traversed> traversed(const runtime::TreeNode& tree) {
  std::vector<Traversed> out;
  const auto seq = runtime::leaves(tree);
  for (std::size_t k = 0; k < seq.size(); ++k)
    for (const runtime::Conditioning& cd : seq[k]->terminal.conditionings)
      if (cd.is_traversed()) out.push_back({k, cd.label, cd.point, cd.phase});
  return out;
}

/// Runs the example, stops it at a random time, re-plans from the state there with the targets
/// left, and checks the re-plan: it succeeds, starts at the state in position (1e-3) and in
/// velocity by finite differences (1e-3 units/s), and passes exactly the targets left.
void replan_from_random_states(const Example& e,
                               const std::function<Targets(std::mt19937_64&)>& make, int count,
                               std::uint64_t rng_seed) {
  const runtime::Executable& exe = *e.c->exe;
  const int D = exe.n_dofs;
  std::mt19937_64 rng(rng_seed);
  for (int i = 0; i < count; ++i) {
    const Targets targets = make(rng);
    const std::uint64_t seed = rng() % 1000;
    auto full = runtime::run(exe, options(e, e.end_of("home"), targets, seed));
    REQUIRE(full.ok);
    runtime::PlanSampler plan(exe, *full.tree);
    // u in [0, 1) from 53 bits, the same on every standard library.
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double t = plan.duration() * (0.02 + 0.96 * u);
    const std::size_t k = plan.segment_at(t);
    const auto seq = runtime::leaves(*full.tree);
    const auto& info = exe.symbols[seq[k]->symbol];
    const double T = runtime::current_promp(info, seq[k]->terminal).duration;
    const double z0 = (t - plan.segment_start(k)) / T;
    Eigen::MatrixXd x(D, 2);
    plan.sample(k, t, 1, x);
    // What is left: the targets that the primitives before k traversed are done.
    std::vector<Traversed> all = traversed(*full.tree), left;
    Targets remaining;
    for (const Traversed& tv : all)
      if (tv.leaf >= k) {
        left.push_back(tv);
        remaining.emplace_back(tv.key, tv.point);
      }
    runtime::RunOptions o = options(e, x.col(0), remaining, seed);
    o.promp.current = info.name;
    o.promp.current_phase = z0;
    o.promp.start_velocity = x.col(1);
    for (std::size_t j = 0; j < k; ++j) o.promp.done.push_back(exe.symbols[seq[j]->symbol].name);
    INFO(
        fmt::format("state {}: seed {}, t = {:.3f} s, {} at phase {:.3f} after {} primitives, "
                    "{} targets left",
                    i, seed, t, info.name, z0, k, remaining.size()));
    auto r = runtime::run(exe, o);
    INFO((r.error         ? r.error->message
          : r.explanation ? runtime::format_explanation(exe, *r.explanation, nullptr)
                          : std::string()));
    REQUIRE(r.ok);
    const auto re = runtime::leaves(*r.tree);
    REQUIRE(exe.symbols[re[0]->symbol].name == info.name);
    runtime::PlanSampler replan(exe, *r.tree);
    Eigen::MatrixXd y(D, 1);
    replan.sample(0, 0.0, 0, y);
    CHECK((y.col(0) - x.col(0)).cwiseAbs().maxCoeff() <= 1e-3);
    const Eigen::VectorXd v = fd_velocity(replan, 0.0, 1e-4, D);
    CHECK((v - x.col(1)).cwiseAbs().maxCoeff() <= 1e-3);
    // The same targets, in the same order per key, each passed within 1e-3.
    const std::vector<Traversed> got = traversed(*r.tree);
    REQUIRE(got.size() == left.size());
    for (const char* key : {"stone", "field", "board", "screw"}) {
      std::vector<Eigen::VectorXd> a, b;
      for (const Traversed& tv : left)
        if (tv.key == key) a.push_back(tv.point);
      for (const Traversed& tv : got)
        if (tv.key == key) b.push_back(tv.point);
      REQUIRE(a.size() == b.size());
      for (std::size_t j = 0; j < a.size(); ++j) CHECK(a[j] == b[j]);
    }
    for (const Traversed& tv : got) {
      const auto& li = exe.symbols[re[tv.leaf]->symbol];
      const runtime::TerminalState& ts = re[tv.leaf]->terminal;
      const double at = replan.segment_start(tv.leaf) +
                        (tv.phase - ts.phase0) * runtime::current_promp(li, ts).duration;
      replan.sample(tv.leaf, at, 0, y);
      for (int d : li.dofs) CHECK(std::abs(y(d, 0) - tv.point[d]) <= 1e-3);
    }
  }
}

}  // namespace

TEST_CASE("re-planning from 20 random mid-run states of tic-tac-toe") {
  Example ttt = example("tictactoe");
  const char* stones[] = {"pick_far", "pick_near"};
  const char* fields[] = {"place_left", "place_right"};
  replan_from_random_states(
      ttt,
      [&](std::mt19937_64& rng) {
        return Targets{{"stone", ttt.end_of(stones[rng() % 2])},
                       {"field", ttt.end_of(fields[rng() % 2])}};
      },
      20, 291);
}

TEST_CASE("re-planning from 20 random mid-run states of the assembly") {
  Example assembly = example("assembly");
  replan_from_random_states(
      assembly, [](std::mt19937_64&) { return assembly_targets(); }, 20, 292);
}
