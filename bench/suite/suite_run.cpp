// SPDX-License-Identifier: Apache-2.0
// The induced grammars run (bench/suite/, mpg::suite_run): the synthetic library of a task, its
// held-out true sequences and targets, and one run of its induced program per sequence, with
// the produced sequence parsed by the truth through the PCFG engine.
#include "bench/suite/suite_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "bench/suite/suite_engine.hpp"
#include "frontend/frontend.hpp"
#include "ir/build.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/runtime.hpp"
#include "stdlib/stdlib.hpp"
#include "tools/gen_promp_data/simulate.hpp"

namespace mpg::suite {

namespace {
constexpr int kArmJoints = 7;
}  // namespace

Eigen::MatrixXd task_goals(const Task& task, const LibraryOptions& options) {
  const auto n = static_cast<Eigen::Index>(task.alphabet.size());
  Eigen::MatrixXd goals(n, kArmJoints);
  grammar::Rng rng(options.seed);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (int j = 0; j < kArmJoints; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
    // Fisher–Yates with the portable draw.
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[uniform_index(rng, i)]);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double level =
          n == 1 ? 0.0
                 : -1.0 + 2.0 * static_cast<double>(order[static_cast<std::size_t>(i)]) /
                              static_cast<double>(n - 1);
      goals(i, j) = options.reach * level;
    }
  }
  return goals;
}

Eigen::VectorXd neutral_pose() {
  return Eigen::VectorXd::Zero(gen::kDofs);
}

promp::Library task_library(const Task& task, const LibraryOptions& options) {
  const Eigen::MatrixXd goals = task_goals(task, options);
  std::vector<Eigen::VectorXd> starts{neutral_pose()};
  for (Eigen::Index i = 0; i < goals.rows(); ++i) {
    Eigen::VectorXd s = neutral_pose();
    s.head(kArmJoints) = goals.row(i).transpose();
    starts.push_back(std::move(s));
  }
  std::mt19937_64 rng(options.seed);
  std::vector<promp::Segment> segments;
  for (std::size_t p = 0; p < task.alphabet.size(); ++p) {
    gen::PrimitiveSpec spec;
    spec.goal = goals.row(static_cast<Eigen::Index>(p)).transpose();
    spec.goal_sd = options.goal_sd;
    spec.duration = options.duration;
    spec.bump = Eigen::VectorXd::Zero(kArmJoints);
    for (const Eigen::VectorXd& start : starts) {
      Eigen::VectorXd state = start;
      double clock = 0.0;
      segments.push_back(gen::simulate(task.alphabet[p], spec, state, clock, rng));
    }
  }
  auto lib = promp::learn_library(segments, gen::learn_options(), gen::categories());
  if (!lib) throw std::runtime_error("suite: library of " + task.name + ": " + lib.error());
  return std::move(lib).value();
}

double worst_transition_sigmas(const promp::Library& library) {
  std::vector<Eigen::VectorXd> points{neutral_pose()};
  for (const promp::ProMP& q : library.primitives)
    points.push_back(promp::position_distribution(q, 1.0).mean);
  const std::vector<int> arm = gen::categories()[gen::kArmCategory].dofs;
  double worst = 0.0;
  for (const promp::ProMP& p : library.primitives) {
    const promp::Gaussian start = promp::position_distribution(p, 0.0);
    for (const Eigen::VectorXd& x : points)
      for (int d : arm)
        worst = std::max(worst, std::abs(x(d) - start.mean(d)) / std::sqrt(start.cov(d, d)));
  }
  return worst;
}

std::vector<HeldOut> heldout_sequences(const Task& task, std::span<const Sequence> demos,
                                       std::size_t plain, std::size_t longer, std::uint64_t seed) {
  std::vector<HeldOut> out;
  const EngineGrammar truth = EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  auto drawn = grammar::sample(*truth.compiled, plain, seed);
  if (!drawn) throw std::logic_error("suite: sampling " + task.name + ": " + drawn.error());
  for (Sequence& s : *drawn) out.push_back({std::move(s), false});
  if (task.repetitions.empty()) return out;
  RepetitionCounts counts;
  for (const auto& [k, l] : longest_repetitions(task, demos)) counts[k] = {l + 1, 2 * l};
  grammar::Rng rng(seed + 1);
  for (std::size_t i = 0; i < longer; ++i) out.push_back({sample_forced(task, counts, rng), true});
  return out;
}

runtime::Value sequence_targets(const Task& task, const promp::Library& library,
                                const Sequence& sequence) {
  std::map<std::string, std::vector<runtime::Value>> lists;
  for (ir::SymbolId t : sequence) {
    const std::string& name = task.alphabet[t];
    lists[name].push_back(
        runtime::Value::make_point(promp::position_distribution(*library.find(name), 1.0).mean));
  }
  runtime::Value targets = runtime::Value::make_map();
  for (auto& [key, points] : lists)
    targets.at_key(key) = runtime::Value::make_list(std::move(points));
  return targets;
}

const char* outcome_name(Outcome outcome) {
  static constexpr const char* kNames[kOutcomeCount] = {"in language",   "outside", "not generated",
                                                        "unsatisfiable", "budget",  "error"};
  return kNames[static_cast<std::size_t>(outcome)];
}

struct TaskRun::Impl {
  const Task* task = nullptr;
  promp::Library library;
  SourceManager sources;
  std::optional<ir::Program> program;
  std::optional<runtime::Executable> exe;
  std::string source, error;
  std::size_t warnings = 0;
  EngineGrammar truth, induced;
  std::map<std::string, ir::SymbolId> index;  ///< primitive name ↦ alphabet index
};

TaskRun::TaskRun(const Task& task, const Induced& induced, promp::Library library)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.task = &task;
  m.library = std::move(library);
  m.truth = EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  m.induced = EngineGrammar::make(task.alphabet, induced.grammar, induced.log_probs);
  ir::ProgramSkeleton skel;
  skel.uses = {"sequencing"};
  for (std::size_t t = 0; t < task.alphabet.size(); ++t) {
    skel.keywords[task.alphabet[t]] = {task.alphabet[t]};
    m.index[task.alphabet[t]] = static_cast<ir::SymbolId>(t);
  }
  m.source = induced_source(task, induced, skel);
  Diagnostics diags;
  frontend::CompileOptions opts;
  opts.resolve_module = stdlib::find_module;
  m.program = frontend::compile_text(m.sources, task.name + ".mpg", m.source, opts, diags);
  if (m.program) m.exe = runtime::lower(*m.program, &m.library, diags);
  for (const Diagnostic& d : diags.all()) m.warnings += d.severity == Severity::Warning ? 1 : 0;
  if (!m.exe) {
    std::ostringstream text;
    diags.print(text, m.sources);
    m.error = text.str().empty() ? "did not compile" : text.str();
  }
}

TaskRun::~TaskRun() = default;

const std::string& TaskRun::source() const {
  return impl_->source;
}
const std::string& TaskRun::error() const {
  return impl_->error;
}
std::size_t TaskRun::warnings() const {
  return impl_->warnings;
}

RunCase TaskRun::run(const Sequence& truth_sequence) const {
  const Impl& m = *impl_;
  RunCase c;
  if (!m.exe) {
    c.message = m.error;
    return c;
  }
  runtime::RunOptions ro;
  ro.params.resize(m.exe->param_names.size());
  ro.params[static_cast<std::size_t>(m.exe->param_index("initial"))] =
      runtime::Value::make_point(neutral_pose());
  ro.params[static_cast<std::size_t>(m.exe->param_index("targets"))] =
      sequence_targets(*m.task, m.library, truth_sequence);
  const auto t0 = std::chrono::steady_clock::now();
  runtime::RunResult r = runtime::run(*m.exe, ro);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.expanded = r.expanded;
  grammar::ParseWorkspace ws;
  c.truth_generated =
      m.induced.compiled && grammar::parse(*m.induced.compiled, truth_sequence, ws).ok;
  if (r.error) {
    ro.explain = false;
    runtime::RunResult quiet = runtime::run(*m.exe, ro);
    if (!quiet.ok && !quiet.error) {
      c.explain_error = r.error->message;
      r = std::move(quiet);
    }
  }
  if (r.error) {
    c.message = r.error->message;
    const bool budget = c.message.find("budget") != std::string::npos ||
                        c.message.find("--max-") != std::string::npos;
    c.outcome = budget ? Outcome::Budget : Outcome::Error;
    return c;
  }
  if (!r.ok) {
    c.outcome = c.truth_generated ? Outcome::Unsatisfiable : Outcome::NotGenerated;
    return c;
  }
  for (const runtime::TreeNode* leaf : runtime::leaves(*r.tree))
    c.produced.push_back(m.index.at(m.exe->symbols[leaf->symbol].name));
  c.outcome =
      grammar::parse(*m.truth.compiled, c.produced, ws).ok ? Outcome::InLanguage : Outcome::Outside;
  return c;
}

}  // namespace mpg::suite
