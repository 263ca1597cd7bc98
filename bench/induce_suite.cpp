// SPDX-License-Identifier: Apache-2.0
// bench/induce_suite.cpp: `bench_induce --suite`, the inducer measured on the generated task
// suite (bench/suite/task_suite.hpp): medians and worst deciles per family and overall, the
// table of docs/induction.md. Also prints the truths, the induced grammars and the demonstrations.
#include "induce_suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench/suite/alergia.hpp"
#include "bench/suite/task_suite.hpp"

namespace mpg::bench {
namespace {

using induce::InduceOptions;

struct SuiteArgs {
  std::vector<std::size_t> n{20};  ///< demonstrations per task, one table each
  std::size_t tasks = 0;           ///< the first K tasks (families interleaved); 0 = all
  int seeds = 3;                   ///< seeds 1..S per task
  bool verbose = false, list = false, show = false;
  bool peer = true;      ///< the ALERGIA columns (--no-alergia skips them)
  std::string demos_of;  ///< print this task's demonstrations instead
  std::uint64_t demo_seed = 1;
  double alergia_alpha = 0.0;      ///< --alergia A with --demos: learn at α = A and score
  std::uint64_t heldout_seed = 0;  ///< … the demonstrations of this seed (the AALpy check)
  InduceOptions options;           ///< what `mpgc induce` uses with no flags
};

// "10,20,50" → {10, 20, 50}.
std::vector<std::size_t> parse_list(const std::string& text) {
  std::vector<std::size_t> out;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::strtoul(item.c_str(), nullptr, 10));
  return out;
}

bool parse_args(int argc, char** argv, SuiteArgs& a) {
  a.options.trace = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--n" && has_value)
      a.n = parse_list(argv[++i]);
    else if (arg == "--tasks" && has_value)
      a.tasks = std::strtoul(argv[++i], nullptr, 10);
    else if (arg == "--seeds" && has_value)
      a.seeds = std::atoi(argv[++i]);
    else if (arg == "--iterations" && has_value)
      a.options.iterations = std::atoi(argv[++i]);
    else if (arg == "--chains" && has_value)
      a.options.chains = std::atoi(argv[++i]);
    else if (arg == "--prior" && has_value) {
      const auto kind = mpg::induce::parse_prior(argv[++i]);
      if (!kind) {
        std::fprintf(stderr, "bench_induce --suite: unknown prior '%s'\n", argv[i]);
        return false;
      }
      a.options.prior = *kind;
    } else if (arg == "--no-generalise")
      a.options.generalise = false;
    else if (arg == "--alergia" && has_value)
      a.alergia_alpha = std::strtod(argv[++i], nullptr);
    else if (arg == "--heldout-seed" && has_value)
      a.heldout_seed = std::strtoull(argv[++i], nullptr, 10);
    else if (arg == "--ambiguous") {
      // The search before issue 26: ambiguous grammars and undemonstrated loops allowed.
      a.options.unambiguous = false;
      a.options.demonstrated_recursion = false;
    } else if (arg == "--no-alergia")
      a.peer = false;
    else if (arg == "--verbose")
      a.verbose = true;
    else if (arg == "--list")
      a.list = true;
    else if (arg == "--show")
      a.show = a.verbose = true;
    else if (arg == "--demos" && has_value)
      a.demos_of = argv[++i];
    else if (arg == "--seed" && has_value)
      a.demo_seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "bench_induce --suite: unknown or incomplete argument '%s'\n",
                   arg.c_str());
      return false;
    }
  }
  const bool n_ok =
      !a.n.empty() && std::all_of(a.n.begin(), a.n.end(), [](std::size_t n) { return n > 0; });
  if (!n_ok || a.seeds < 1 || a.options.iterations < 0 || a.options.chains < 1) {
    std::fprintf(stderr, "bench_induce --suite: --n, --seeds and --chains must be >= 1\n");
    return false;
  }
  return true;
}

// "median (worst decile)" with one decimal.
std::string pair_text(const suite::Summary& s) {
  if (s.count == 0) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f (%.1f)", s.median + 0.0, s.worst_decile + 0.0);
  return buf;
}

// The runs whose posterior (`posterior`: the printed grammar's or the search's) reaches the
// truth's, to the EM fixpoint's rounding, and the worst gap below it, in nats.
std::pair<std::size_t, double> reaching_truth(const std::vector<suite::Metrics>& runs,
                                              double suite::Metrics::*posterior) {
  std::size_t reached = 0;
  double worst = 0.0;
  for (const suite::Metrics& m : runs) {
    const double gap = m.*posterior - m.truth_log_posterior;
    reached += gap >= -1e-6;
    worst = std::min(worst, gap);
  }
  return {reached, worst};
}

// One row of the table: medians and worst deciles of every metric over `runs`.
void print_row(const std::string& label, const std::vector<suite::Metrics>& runs) {
  auto column = [&](auto get) {
    std::vector<double> v;
    v.reserve(runs.size());
    for (const suite::Metrics& m : runs) v.push_back(get(m));
    return pair_text(suite::summarize(std::move(v)));
  };
  const auto [reached, worst] = reaching_truth(runs, &suite::Metrics::log_posterior);
  std::printf("| %s | %zu | %s | %s | %s | %s | %s | %s | %zu/%zu (worst %.2f) | %s |\n",
              label.c_str(), runs.size(),
              column([](const suite::Metrics& m) { return 100 * m.precision; }).c_str(),
              column([](const suite::Metrics& m) { return 100 * m.recall; }).c_str(),
              column([](const suite::Metrics& m) { return 100 * m.recall_novel; }).c_str(),
              column([](const suite::Metrics& m) { return 100 * m.structure; }).c_str(),
              column([](const suite::Metrics& m) { return 100 * m.cuts_respected; }).c_str(),
              column([](const suite::Metrics& m) { return m.heldout_ll - m.truth_ll; }).c_str(),
              reached, runs.size(), worst + 0.0, column([](const suite::Metrics& m) {
                                                   return m.log_posterior - m.truth_log_posterior;
                                                 }).c_str());
}

/// One run of the peer beside mpg's: ALERGIA's metrics, its α and both inducers' times.
struct PeerRun {
  suite::Metrics mpg, alergia;
  double alpha = 0.0;
  double mpg_seconds = 0.0, alergia_seconds = 0.0;
};

// One row of the peer table: held-out ln p of both against the truth's, mpg − ALERGIA, the runs
// where mpg is within 0.05 nats/seq of ALERGIA or better, ALERGIA's precision and recall, and
// the times (median (max) seconds per run).
void print_peer_row(const std::string& label, const std::vector<PeerRun>& runs) {
  auto column = [&](auto get) {
    std::vector<double> v;
    v.reserve(runs.size());
    for (const PeerRun& r : runs) v.push_back(get(r));
    return pair_text(suite::summarize(std::move(v)));
  };
  std::size_t within = 0;
  double worst = 0.0, max_mpg = 0.0, max_alergia = 0.0;
  for (const PeerRun& r : runs) {
    const double d = r.mpg.heldout_ll - r.alergia.heldout_ll;
    within += d >= -0.05;
    worst = std::min(worst, d);
    max_mpg = std::max(max_mpg, r.mpg_seconds);
    max_alergia = std::max(max_alergia, r.alergia_seconds);
  }
  std::vector<double> tm, ta;
  for (const PeerRun& r : runs) {
    tm.push_back(r.mpg_seconds);
    ta.push_back(r.alergia_seconds);
  }
  const auto sm = suite::summarize(tm), sa = suite::summarize(ta);
  std::printf(
      "| %s | %zu | %s | %s | %s | %zu/%zu (worst %.2f) | %s | %s | %.2f (%.2f) | %.3f (%.3f) "
      "|\n",
      label.c_str(), runs.size(),
      column([](const PeerRun& r) { return r.mpg.heldout_ll - r.mpg.truth_ll; }).c_str(),
      column([](const PeerRun& r) { return r.alergia.heldout_ll - r.alergia.truth_ll; }).c_str(),
      column([](const PeerRun& r) { return r.mpg.heldout_ll - r.alergia.heldout_ll; }).c_str(),
      within, runs.size(), worst + 0.0,
      column([](const PeerRun& r) { return 100 * r.alergia.precision; }).c_str(),
      column([](const PeerRun& r) { return 100 * r.alergia.recall; }).c_str(), sm.median, max_mpg,
      sa.median, max_alergia);
}

void print_peer_table(const std::vector<std::vector<PeerRun>>& by_family,
                      const std::vector<PeerRun>& overall) {
  std::printf(
      "\n| family | runs | mpg held-out - truth's | ALERGIA held-out - truth's | mpg - ALERGIA "
      "(nats/seq) | mpg >= ALERGIA - 0.05 | ALERGIA precision %% | ALERGIA recall %% | mpg s "
      "| ALERGIA s |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int f = 0; f < suite::kFamilyCount; ++f)
    if (!by_family[static_cast<std::size_t>(f)].empty())
      print_peer_row(suite::family_name(static_cast<suite::Family>(f)),
                     by_family[static_cast<std::size_t>(f)]);
  print_peer_row("**overall**", overall);
}

int print_demos(const std::vector<suite::Task>& tasks, const SuiteArgs& a) {
  for (const suite::Task& task : tasks) {
    if (task.name != a.demos_of) continue;
    if (a.alergia_alpha > 0) {  // ALERGIA at a given α, scored on another seed's demonstrations
      const auto demos = suite::sample_demonstrations(task, a.n.front(), a.demo_seed);
      const auto test = suite::sample_demonstrations(task, a.n.front(), a.heldout_seed);
      const suite::Pfa pfa = suite::alergia(demos, task.alphabet.size(), a.alergia_alpha);
      double total = 0.0;
      std::size_t missed = 0;
      for (const suite::Sequence& d : test) {
        const double lp = pfa.log_prob(d);
        missed += std::isinf(lp);
        total += std::max(lp, -static_cast<double>(d.size() + 1) *
                                  std::log(static_cast<double>(task.alphabet.size() + 1)));
      }
      std::printf(
          "%s alpha %g: %zu states, held-out ln p %.4f nats/seq, %zu of %zu not derivable\n",
          task.name.c_str(), a.alergia_alpha, pfa.states.size(),
          total / static_cast<double>(test.size()), missed, test.size());
      return 0;
    }
    for (const suite::Sequence& d : suite::sample_demonstrations(task, a.n.front(), a.demo_seed)) {
      for (std::size_t i = 0; i < d.size(); ++i)
        std::printf("%s%s", i ? " " : "", task.alphabet[d[i]].c_str());
      std::printf("\n");
    }
    return 0;
  }
  std::fprintf(stderr, "bench_induce --suite: no task '%s'\n", a.demos_of.c_str());
  return 2;
}

// The count of print_row's "ln post. >= truth's" for the search's best before the readable
// rewrite: what separates a search that stops short of the truth from a printed grammar that
// pays for its sub-task rules.
void print_search_count(const std::vector<suite::Metrics>& runs) {
  const auto [reached, worst] = reaching_truth(runs, &suite::Metrics::search_log_posterior);
  std::printf(
      "\nthe search's best, before the readable rewrite: ln post. >= truth's on %zu/%zu "
      "(worst %.2f)\n",
      reached, runs.size(), worst + 0.0);
}

// Induces every task for seeds 1..S from n demonstrations and prints the table.
void run_table(const std::vector<suite::Task>& tasks, std::size_t n, SuiteArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<suite::Metrics>> by_family(suite::kFamilyCount);
  std::vector<suite::Metrics> overall;
  std::vector<std::vector<PeerRun>> peer_by_family(suite::kFamilyCount);
  std::vector<PeerRun> peer;
  for (const suite::Task& task : tasks)
    for (int seed = 1; seed <= a.seeds; ++seed) {
      const auto s = static_cast<std::uint64_t>(seed);
      const auto demos = suite::sample_demonstrations(task, n, s);
      a.options.seed = s;
      const auto t_mpg = std::chrono::steady_clock::now();
      induce::InductionGrammar search_best;
      const suite::Induced g = suite::induce_task(task, demos, a.options, &search_best);
      PeerRun run;
      run.mpg_seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_mpg).count();
      suite::Metrics m = suite::evaluate(task, demos, g, s);
      m.log_posterior = suite::fitted_log_posterior(task, demos, g.grammar, a.options.prior);
      m.truth_log_posterior = suite::fitted_log_posterior(task, demos, task.truth, a.options.prior);
      m.search_log_posterior =
          suite::fitted_log_posterior(task, demos, search_best, a.options.prior);
      by_family[static_cast<std::size_t>(task.family)].push_back(m);
      overall.push_back(m);
      if (a.peer) {
        const auto t_peer = std::chrono::steady_clock::now();
        run.alpha = suite::choose_alpha(demos, task.alphabet.size());
        const suite::Induced pg = suite::pfa_grammar(
            suite::alergia(demos, task.alphabet.size(), run.alpha), task.alphabet.size());
        run.alergia_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t_peer).count();
        run.mpg = m;
        run.alergia = suite::evaluate(task, demos, pg, s);
        peer_by_family[static_cast<std::size_t>(task.family)].push_back(run);
        peer.push_back(run);
        if (a.verbose)
          std::printf(
              "%-12s N %zu seed %d  ALERGIA alpha %g, %zu states: precision %5.1f%%  "
              "recall %5.1f%%  held-out ln p %.3f (mpg %.3f)\n",
              task.name.c_str(), n, seed, run.alpha, pg.grammar.rules.size(),
              100 * run.alergia.precision, 100 * run.alergia.recall, run.alergia.heldout_ll,
              m.heldout_ll);
      }
      if (a.verbose)
        std::printf(
            "%-12s N %zu seed %d  precision %5.1f%%  recall %5.1f%% (novel %5.1f%% of "
            "%zu)  structure %zu/%zu  cuts respected %5.1f%%  held-out ln p %.3f (truth %.3f)  "
            "ln post. %.2f (search %.2f, truth %.2f)\n",
            task.name.c_str(), n, seed, 100 * m.precision, 100 * m.recall, 100 * m.recall_novel,
            m.novel, m.subtasks_found, task.subtasks.size(), 100 * m.cuts_respected, m.heldout_ll,
            m.truth_ll, m.log_posterior, m.search_log_posterior, m.truth_log_posterior);
      if (a.show) std::printf("%s\n", suite::induced_source(task, g).c_str());
    }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "\nN = %zu demonstrations, %zu tasks, seeds 1..%d, %d iterations x %d chains: "
      "%.0f s\n\n",
      n, tasks.size(), a.seeds, a.options.iterations, a.options.chains, wall);
  std::printf(
      "| family | runs | precision %% | recall %% | novel recall %% | structure %% | "
      "cuts respected %% | held-out ln p - truth's (nats/seq) | ln post. >= truth's | "
      "ln post. - truth's (nats) |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (int f = 0; f < suite::kFamilyCount; ++f)
    if (!by_family[static_cast<std::size_t>(f)].empty())
      print_row(suite::family_name(static_cast<suite::Family>(f)),
                by_family[static_cast<std::size_t>(f)]);
  print_row("**overall**", overall);
  print_search_count(overall);
  if (a.peer) print_peer_table(peer_by_family, peer);
}

}  // namespace

int suite_main(int argc, char** argv) {
  SuiteArgs a;
  if (!parse_args(argc, argv, a)) return 2;
  std::vector<suite::Task> tasks = suite::make_suite(1);
  // Families interleaved: task i of every family before task i + 1 of any.
  std::stable_sort(tasks.begin(), tasks.end(), [](const suite::Task& x, const suite::Task& y) {
    return x.name.substr(x.name.rfind('-')) < y.name.substr(y.name.rfind('-'));
  });
  if (a.tasks > 0 && a.tasks < tasks.size()) tasks.resize(a.tasks);
  if (!a.demos_of.empty()) return print_demos(tasks, a);
  if (a.list) {
    for (const suite::Task& task : tasks)
      std::printf("// %s: %zu primitives, %zu sub-tasks\n%s\n", task.name.c_str(),
                  task.alphabet.size(), task.subtasks.size(), suite::truth_source(task).c_str());
    return 0;
  }
  for (std::size_t n : a.n) run_table(tasks, n, a);
  return 0;
}

}  // namespace mpg::bench
