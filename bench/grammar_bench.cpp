// Benchmark of the PCFG engine (bench/, grammar/): Earley parsing throughput on 1 thread and on
// all cores, inside–outside to convergence, one 100,000-terminal sequence (time and peak
// memory), and the inducer's initial grammar on 1,000 demonstrations (compile, parse, EM step).
// Run by hand: `bench_grammar [distinct-sequences]` or `bench_grammar --scaling`; numbers go in
// docs/pcfg.md.
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "grammar/corpus.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "scaling_corpus.hpp"

using namespace mpg;
using namespace mpg::grammar;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double cpu_seconds() {  // user + system time of all threads of the process
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

struct Assembly {
  ir::SymbolTable symbols;
  ir::Grammar grammar;
};

// Any number of board and screw turns (Table 4: take, close, give, open, home). `left` picks
// TURNS → TURNS TURN (linear-time for Earley) instead of TURNS → TURN TURNS.
Assembly assembly(bool left, double p_more) {
  Assembly a;
  auto nt = [&](const char* n) { return a.symbols.intern(n, ir::SymbolKind::NonTerminal); };
  auto t = [&](const char* n) { return a.symbols.intern(n, ir::SymbolKind::Terminal); };
  const auto start = nt("START"), turns = nt("TURNS"), turn = nt("TURN"), board = nt("BOARD"),
             screw = nt("SCREW");
  a.grammar.start = start;
  auto prod = [](std::vector<ir::SymbolId> rhs, double p) {
    ir::Production x;
    x.rhs = std::move(rhs);
    x.log_prob = std::log(p);
    return x;
  };
  a.grammar.rules.push_back({start, {prod({turns}, 1.0)}, {}});
  a.grammar.rules.push_back(
      {turns,
       {prod(left ? std::vector{turns, turn} : std::vector{turn, turns}, p_more),
        prod({turn}, 1 - p_more)},
       {}});
  a.grammar.rules.push_back({turn, {prod({board}, 0.5), prod({screw}, 0.5)}, {}});
  a.grammar.rules.push_back(
      {board,
       {prod({t("take_board"), t("close_board"), t("give_board"), t("open_board"), t("home")},
             1.0)},
       {}});
  a.grammar.rules.push_back(
      {screw,
       {prod({t("take_screw"), t("close_screw"), t("give_screw"), t("open_screw"), t("home")},
             1.0)},
       {}});
  return a;
}

// `count` distinct sequences with lengths in [lo, hi], sampled with a fixed seed.
Corpus distinct_samples(const CompiledGrammar& g, std::size_t count, std::size_t lo,
                        std::size_t hi, std::uint64_t seed) {
  Rng rng(seed);
  std::set<Sequence> seen;
  Corpus c;
  while (c.distinct() < count) {
    auto s = sample(g, rng);
    if (!s) {
      std::fprintf(stderr, "sampling failed: %s\n", s.error().c_str());
      std::exit(1);
    }
    if (s->size() < lo || s->size() > hi || !seen.insert(*s).second) continue;
    c.sequences.push_back(std::move(*s));
    c.counts.push_back(1);
  }
  return c;
}

// Best of `reps` timings of scoring `corpus` with `threads` threads.
double time_score(const CompiledGrammar& g, const Corpus& corpus, int threads, int reps,
                  double& ll, double& cpu) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(threads));
  double best = 1e300;
  cpu = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now(), c0 = cpu_seconds();
    const CorpusScore s = score(g, corpus, {.parallel = threads > 1});
    best = std::min(best, now() - t0);
    cpu = std::min(cpu, cpu_seconds() - c0);
    ll = s.log_likelihood;
    if (s.first_failure != kNone) {
      std::fprintf(stderr, "sequence %u failed to parse\n", s.first_failure);
      std::exit(1);
    }
  }
  return best;
}

void throughput(const char* name, const CompiledGrammar& g, const Corpus& corpus, int cores) {
  std::size_t terminals = 0;
  for (const Sequence& s : corpus.sequences) terminals += s.size();
  double ll1 = 0, lln = 0, cpu1 = 0, cpun = 0;
  const double t1 = time_score(g, corpus, 1, 7, ll1, cpu1);
  const double tn = time_score(g, corpus, cores, 7, lln, cpun);
  const auto n = static_cast<double>(corpus.distinct());
  // CPU time per sequence in the parallel run against the serial one: 1.0 means the threads add
  // no work, so on idle cores the speed-up would be the thread count.
  std::printf("%-34s %6zu seqs, %5.1f terminals/seq: 1 thread %9.0f seq/s (%5.2f us/seq), "
              "%d threads %9.0f seq/s, speed-up %.2fx (CPU time parallel/serial %.2f), "
              "totals %s\n",
              name, corpus.distinct(), static_cast<double>(terminals) / n, n / t1, 1e6 * t1 / n,
              cores, n / tn, t1 / tn, cpun / cpu1, ll1 == lln ? "bit-identical" : "DIFFER");
}

// The inducer's initial grammar (Table 3) on the scaling corpus of bench/induce_bench.cpp: 1,000
// demonstrations of 4-10 board or screw turns, START -> DEMO_i (relative frequency) and DEMO_i ->
// its sequence. One unit production per distinct demonstration: the case the sparse closures of
// compiled_grammar.cpp exist for.
int scaling() {
  Assembly a;
  a.grammar.start = a.symbols.intern("START", ir::SymbolKind::NonTerminal);
  std::vector<ir::SymbolId> t;
  for (const char* w : {"take_board", "close_board", "give_board", "open_board", "home",
                        "take_screw", "close_screw", "give_screw", "open_screw"})
    t.push_back(a.symbols.intern(w, ir::SymbolKind::Terminal));
  const std::vector<ir::SymbolId> board = {t[0], t[1], t[2], t[3], t[4]},
                                  screw = {t[5], t[6], t[7], t[8], t[4]};
  const Corpus corpus = mpg::bench::scaling_corpus(board, screw);
  ir::Rule start{a.grammar.start, {}, {}};
  for (std::size_t i = 0; i < corpus.distinct(); ++i) {
    const ir::SymbolId demo =
        a.symbols.intern("DEMO_" + std::to_string(i), ir::SymbolKind::NonTerminal);
    ir::Production unit;
    unit.rhs = {demo};
    unit.log_prob = std::log(static_cast<double>(corpus.counts[i]) / 1000.0);
    start.productions.push_back(unit);
    ir::Production body;
    body.rhs = corpus.sequences[i];
    body.log_prob = 0.0;
    a.grammar.rules.push_back({demo, {body}, {}});
  }
  a.grammar.rules.insert(a.grammar.rules.begin(), std::move(start));
  std::printf("initial grammar of 1000 demonstrations: %zu distinct, %zu rules\n",
              corpus.distinct(), a.grammar.rules.size());
  // Best of 5 of each step (the machine is shared).
  auto best_of = [](auto&& step) {
    double best = 1e300;
    for (int r = 0; r < 5; ++r) {
      const double t0 = now();
      step();
      best = std::min(best, now() - t0);
    }
    return best;
  };
  auto g = CompiledGrammar::compile(a.symbols, a.grammar);
  if (!g) return std::fprintf(stderr, "%s\n", g.error().c_str()), 1;
  const double t_compile = best_of([&] { (void)CompiledGrammar::compile(a.symbols, a.grammar); });
  const std::vector<double> initial = g->log_probs();
  const double t_set = best_of([&] { (void)g->set_log_probs(initial); });
  CorpusScore s;
  const double t_parse = best_of([&] { s = score(*g, corpus, {.parallel = false}); });
  // The initial grammar is already the maximum-likelihood estimate, so every repetition does
  // the same work: an E-step and an M-step (which recomputes the closures).
  Expected<EmResult> em = Error{"not run"};
  const double t_em =
      best_of([&] { em = reestimate(*g, corpus, {.max_iterations = 1, .parallel = false}); });
  if (!em) return std::fprintf(stderr, "%s\n", em.error().c_str()), 1;
  std::printf("  compile %.1f ms, set_log_probs %.1f ms, parse all (1 thread) %.1f ms, "
              "one EM step (1 thread) %.1f ms; ln p(D|G) = %.4f\n",
              1e3 * t_compile, 1e3 * t_set, 1e3 * t_parse, 1e3 * t_em, s.log_likelihood);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scaling") return scaling();
  const std::size_t distinct = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 10000;
  const int cores = tbb::info::default_concurrency();
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  // Other processes on the machine take cores away from the multi-thread runs: say how busy.
  std::printf("PCFG engine benchmark: %d cores, load average %.2f %.2f %.2f\n\n", cores, load[0],
              load[1], load[2]);

  // 1. One 100,000-terminal sequence (20,000 turns), first, so that ru_maxrss is its peak.
  {
    Assembly a = assembly(true, 0.9);
    auto g = CompiledGrammar::compile(a.symbols, a.grammar);
    if (!g) return std::fprintf(stderr, "%s\n", g.error().c_str()), 1;
    Rng rng(7);
    Sequence s;
    for (int k = 0; k < 20000; ++k) {
      const char* w[2][5] = {{"take_board", "close_board", "give_board", "open_board", "home"},
                             {"take_screw", "close_screw", "give_screw", "open_screw", "home"}};
      const int kind = static_cast<int>(rng.next() & 1);
      for (const char* x : w[kind]) s.push_back(*a.symbols.find(x));
    }
    const long rss0 = peak_rss_kib();
    ParseWorkspace ws;
    const double t0 = now();
    const ParseResult r = parse(*g, s, ws);
    const double t1 = now();
    const long rss1 = peak_rss_kib();
    const double t4 = now();
    const ParseResult again = parse(*g, s, ws);
    const double t5 = now();
    std::printf("100,000 terminals (left-recursive): ln p = %.6f nats, parse %.1f ms with a new "
                "workspace, %.1f ms reusing it; peak RSS %.1f MiB (+%.1f MiB for the chart)\n",
                r.log_prob, 1e3 * (t1 - t0), 1e3 * (t5 - t4), rss1 / 1024.0,
                (rss1 - rss0) / 1024.0);
    if (again.log_prob != r.log_prob) std::printf("  (repeated parse differs!)\n");
    std::vector<double> counts(g->production_count());
    const double t2 = now();
    const ParseResult r2 = expected_counts(*g, s, ws, 1.0, counts);
    const double t3 = now();
    const long rss2 = peak_rss_kib();
    std::printf("100,000 terminals, inside-outside: ln p = %.6f nats, %.1f ms, peak RSS %.1f "
                "MiB\n\n",
                r2.log_prob, 1e3 * (t3 - t2), rss2 / 1024.0);
  }

  // 2. Throughput on distinct sequences of 20-80 terminals, and on 40-terminal sequences.
  for (bool left : {true, false}) {
    Assembly a = assembly(left, 0.85);
    auto g = CompiledGrammar::compile(a.symbols, a.grammar);
    if (!g) return std::fprintf(stderr, "%s\n", g.error().c_str()), 1;
    const Corpus corpus = distinct_samples(*g, distinct, 20, 80, 1);
    throughput(left ? "left-recursive, 20-80 terminals" : "right-recursive, 20-80 terminals", *g,
               corpus, cores);
    // 40 terminals = 8 turns: only 256 distinct sequences exist, so parse each of them many
    // times as separate corpus entries (no deduplication happens inside score()).
    Corpus forty = distinct_samples(*g, 256, 40, 40, 2);
    Corpus rep;
    for (int k = 0; k < 40; ++k)
      for (std::size_t i = 0; i < forty.distinct(); ++i) {
        rep.sequences.push_back(forty.sequences[i]);
        rep.counts.push_back(1);
      }
    throughput(left ? "left-recursive, 40 terminals" : "right-recursive, 40 terminals", *g, rep,
               cores);

    // 3. Inside-outside to convergence on the 20-80 corpus, from uniform probabilities.
    for (int threads : {1, cores}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                static_cast<std::size_t>(threads));
      auto fresh = assembly(left, 0.5);
      auto g2 = CompiledGrammar::compile(fresh.symbols, fresh.grammar);
      const double t0 = now();
      auto em = reestimate(*g2, corpus, {.tolerance = 1e-9, .parallel = threads > 1});
      const double t1 = now();
      if (!em) return std::fprintf(stderr, "%s\n", em.error().c_str()), 1;
      std::printf("  inside-outside, %d thread(s): %d E-steps (%s) in %.3f s (%.2f ms/E-step), "
                  "ln p(D|G) %.3f -> %.3f; rho(more turns) = %.4f, rho(board) = %.4f\n",
                  threads, em->iterations, em->converged ? "converged" : "max iterations",
                  t1 - t0, 1e3 * (t1 - t0) / em->iterations, em->initial_log_likelihood,
                  em->log_likelihood, std::exp(em->log_probs[1]), std::exp(em->log_probs[3]));
    }
    std::printf("\n");
  }
  std::printf("peak RSS of the whole run: %.1f MiB\n", peak_rss_kib() / 1024.0);
  return 0;
}
