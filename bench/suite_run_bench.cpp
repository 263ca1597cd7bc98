// SPDX-License-Identifier: Apache-2.0
// bench_suite_run (bench/): the induced grammars run on the suite (issue 23 item 5). Every task
// of suite::make_suite(1) gets its synthetic library (bench/suite/suite_run.hpp); the grammar
// induced with no flags from 20 demonstrations (seed s = 1..S) runs, seed 0, for the targets
// of held-out true sequences (seed 1000 + s: plain draws, then draws with every repetition longer
// than any demonstration), and the produced sequence is parsed by the truth. Prints the share per
// family (the table of docs/runtime.md) and every failure.
// Usage: bench_suite_run [--tasks K] [--task NAME] [--seeds S=1] [--plain N=10] [--longer N=10]
//                        [--verbose] [--show] [--write DIR]
// --write DIR writes DIR/<task>.promp.json and DIR/<task>_s<seed>.mpg, for `mpgc run`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/suite/suite_run.hpp"
#include "util/files.hpp"

using namespace mpg;

namespace {

struct Args {
  std::size_t tasks = 0;  ///< the first K tasks (families interleaved); 0 = all
  std::string only;       ///< run this task alone
  std::string write_dir;  ///< write each program and library here (reproducers for mpgc run)
  std::size_t plain = 10, longer = 10;
  std::size_t demos = 20;
  int seeds = 1;  ///< demonstration seeds 1..S per task (held-out seed 1000 + s)
  bool verbose = false, show = false;
};

bool parse_args(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--tasks" && has_value)
      a.tasks = std::strtoul(argv[++i], nullptr, 10);
    else if (arg == "--task" && has_value)
      a.only = argv[++i];
    else if (arg == "--plain" && has_value)
      a.plain = std::strtoul(argv[++i], nullptr, 10);
    else if (arg == "--longer" && has_value)
      a.longer = std::strtoul(argv[++i], nullptr, 10);
    else if (arg == "--write" && has_value)
      a.write_dir = argv[++i];
    else if (arg == "--seeds" && has_value)
      a.seeds = std::atoi(argv[++i]);
    else if (arg == "--verbose")
      a.verbose = true;
    else if (arg == "--show")
      a.show = a.verbose = true;
    else {
      std::fprintf(stderr, "bench_suite_run: unknown or incomplete argument '%s'\n", arg.c_str());
      return false;
    }
  }
  if (a.seeds < 1) {
    std::fprintf(stderr, "bench_suite_run: --seeds must be >= 1\n");
    return false;
  }
  return true;
}

/// Counts of one row of the table.
struct Row {
  std::size_t tasks = 0, runs = 0, longer = 0, longer_ok = 0, explain_errors = 0;
  std::size_t generated = 0, generated_ok = 0;  ///< runs whose true sequence the induced grammar
                                                ///< generates, and those of them that ran ok
  std::size_t by_outcome[suite::kOutcomeCount] = {};
  std::vector<double> ms;
  double worst_sigmas = 0.0;
  std::size_t warnings = 0;
  void add(const suite::RunCase& c, bool is_longer) {
    ++runs;
    ++by_outcome[static_cast<std::size_t>(c.outcome)];
    explain_errors += c.explain_error.empty() ? 0 : 1;
    generated += c.truth_generated ? 1 : 0;
    const bool ran =
        c.outcome == suite::Outcome::InLanguage || c.outcome == suite::Outcome::Outside;
    generated_ok += c.truth_generated && ran ? 1 : 0;
    const bool ok = c.outcome == suite::Outcome::InLanguage;
    longer += is_longer ? 1 : 0;
    longer_ok += is_longer && ok ? 1 : 0;
    ms.push_back(1e3 * c.seconds);
  }
  void merge(const Row& r) {
    tasks += r.tasks;
    runs += r.runs;
    longer += r.longer;
    longer_ok += r.longer_ok;
    explain_errors += r.explain_errors;
    generated += r.generated;
    generated_ok += r.generated_ok;
    for (int o = 0; o < suite::kOutcomeCount; ++o) by_outcome[o] += r.by_outcome[o];
    ms.insert(ms.end(), r.ms.begin(), r.ms.end());
    worst_sigmas = std::max(worst_sigmas, r.worst_sigmas);
    warnings += r.warnings;
  }
};

double percent(std::size_t part, std::size_t whole) {
  return whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 100.0;
}

void print_row(const std::string& label, Row r) {
  std::sort(r.ms.begin(), r.ms.end());
  const double median = r.ms.empty() ? 0.0 : r.ms[r.ms.size() / 2];
  const double worst = r.ms.empty() ? 0.0 : r.ms.back();
  const auto n = [&](suite::Outcome o) { return r.by_outcome[static_cast<std::size_t>(o)]; };
  std::printf(
      "| %s | %zu | %zu | %.1f | %.1f | %zu | %.1f | %zu | %zu | %zu | %zu | %zu | %.1f | %.1f |\n",
      label.c_str(), r.tasks, r.runs, percent(n(suite::Outcome::InLanguage), r.runs),
      percent(r.generated_ok, r.generated), r.longer, percent(r.longer_ok, r.longer),
      n(suite::Outcome::Outside), n(suite::Outcome::NotGenerated), n(suite::Outcome::Unsatisfiable),
      n(suite::Outcome::Budget) + n(suite::Outcome::Error), r.explain_errors, median, worst);
}

std::string text_of(const suite::Task& task, const suite::Sequence& s) {
  std::string out;
  for (ir::SymbolId t : s) out += (out.empty() ? "" : " ") + task.alphabet[t];
  return out;
}

// Runs one task's held-out sequences for demonstration seed `seed`; prints its failures.
Row run_task(const suite::Task& task, const Args& a, std::uint64_t seed) {
  Row row;
  row.tasks = 1;
  const auto demos = suite::sample_demonstrations(task, a.demos, seed);
  induce::InduceOptions options;  // `mpgc induce` with no flags (the trace is not kept)
  options.trace = false;
  const suite::Induced induced = suite::induce_task(task, demos, options);
  promp::Library lib = suite::task_library(task);
  row.worst_sigmas = suite::worst_transition_sigmas(lib);
  std::string error;
  const std::string stem = a.write_dir + "/" + task.name;
  if (!a.write_dir.empty() &&
      !write_file_atomic(stem + ".promp.json", promp::library_to_json(lib), error))
    std::fprintf(stderr, "bench_suite_run: %s\n", error.c_str());
  const suite::TaskRun runner(task, induced, std::move(lib));
  row.warnings = runner.warnings();
  if (!a.write_dir.empty() &&
      !write_file_atomic(stem + "_s" + std::to_string(seed) + ".mpg", runner.source(), error))
    std::fprintf(stderr, "bench_suite_run: %s\n", error.c_str());
  if (a.show)
    std::printf("// truth\n%s\n// induced\n%s\n", suite::truth_source(task).c_str(),
                runner.source().c_str());
  if (!runner.error().empty())
    std::printf("%s: does not compile:\n%s\n", task.name.c_str(), runner.error().c_str());
  for (const suite::HeldOut& h :
       suite::heldout_sequences(task, demos, a.plain, a.longer, 1000 + seed)) {
    const suite::RunCase c = runner.run(h.sequence);
    row.add(c, h.longer);
    if (c.outcome != suite::Outcome::InLanguage || a.verbose)
      std::printf("%-12s s%llu %-13s %s%7.1f ms  %s%s%s%s%s%s\n", task.name.c_str(),
                  static_cast<unsigned long long>(seed), suite::outcome_name(c.outcome),
                  h.longer ? "longer " : "plain  ", 1e3 * c.seconds,
                  text_of(task, h.sequence).c_str(), c.produced.empty() ? "" : "  ->  ",
                  text_of(task, c.produced).c_str(),
                  c.outcome == suite::Outcome::Outside && c.truth_generated
                      ? "  (the induced grammar generates the true sequence too)"
                      : "",
                  c.message.empty() ? "" : ("  " + c.message).c_str(),
                  c.explain_error.empty() ? "" : ("  explanation: " + c.explain_error).c_str());
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse_args(argc, argv, a)) return 2;
  std::vector<suite::Task> tasks = suite::make_suite(1);
  // Families interleaved: task i of every family before task i + 1 of any.
  std::stable_sort(tasks.begin(), tasks.end(), [](const suite::Task& x, const suite::Task& y) {
    return x.name.substr(x.name.rfind('-')) < y.name.substr(y.name.rfind('-'));
  });
  if (a.tasks > 0 && a.tasks < tasks.size()) tasks.resize(a.tasks);
  if (!a.only.empty()) std::erase_if(tasks, [&](const suite::Task& t) { return t.name != a.only; });
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Row> by_family(suite::kFamilyCount);
  for (const suite::Task& task : tasks)
    for (int seed = 1; seed <= a.seeds; ++seed)
      by_family[static_cast<std::size_t>(task.family)].merge(
          run_task(task, a, static_cast<std::uint64_t>(seed)));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Row overall;
  for (const Row& r : by_family) overall.merge(r);
  std::printf(
      "\n%zu tasks x seeds 1..%d, %zu demonstrations, %zu plain + %zu longer held-out sequences "
      "(seed 1000 + s): %.0f s; worst transition %.2f sigma; %zu front-end warnings\n\n",
      tasks.size(), a.seeds, a.demos, a.plain, a.longer, wall, overall.worst_sigmas,
      overall.warnings);
  std::printf(
      "| family | grammars | runs | in language %% | ran ok, of generated %% | longer runs | "
      "longer in language %% | outside "
      "| "
      "not generated | unsatisfiable | budget/error | explanation error | median ms | max ms |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int f = 0; f < suite::kFamilyCount; ++f)
    if (by_family[static_cast<std::size_t>(f)].tasks)
      print_row(suite::family_name(static_cast<suite::Family>(f)),
                by_family[static_cast<std::size_t>(f)]);
  print_row("**overall**", overall);
  return 0;
}
