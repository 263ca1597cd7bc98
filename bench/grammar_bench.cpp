// SPDX-License-Identifier: Apache-2.0
// Benchmark of the PCFG engine (bench/, grammar/): Earley parsing throughput on 1 thread and on
// all cores, inside–outside to convergence, one 100,000-terminal sequence (time and peak
// memory), and the inducer's initial grammar on 1,000 demonstrations (compile, parse, EM step).
// Run by hand: `bench_grammar [distinct-sequences]` or `bench_grammar --scaling`; numbers go in
// docs/pcfg.md.
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "frontend/frontend.hpp"
#include "grammar/corpus.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "ir/build.hpp"
#include "ir/demos.hpp"
#include "ir/printer.hpp"
#include "scaling_corpus.hpp"
#include "stdlib/stdlib.hpp"
#include "util/files.hpp"

using namespace mpg;
using namespace mpg::grammar;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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
Corpus distinct_samples(const CompiledGrammar& g, std::size_t count, std::size_t lo, std::size_t hi,
                        std::uint64_t seed) {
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
double time_score(const CompiledGrammar& g, const Corpus& corpus, int threads, int reps, double& ll,
                  double& cpu) {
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
  std::printf(
      "%-34s %6zu seqs, %5.1f terminals/seq: 1 thread %9.0f seq/s (%5.2f us/seq), "
      "%d threads %9.0f seq/s, speed-up %.2fx (CPU time parallel/serial %.2f), "
      "totals %s\n",
      name, corpus.distinct(), static_cast<double>(terminals) / n, n / t1, 1e6 * t1 / n, cores,
      n / tn, t1 / tn, cpun / cpu1, ll1 == lln ? "bit-identical" : "DIFFER");
}

// Best of 7 of parsing every distinct sequence on this thread, with Leo items and with the
// plain parser (the reference path), side by side.
void compare_leo(const CompiledGrammar& g, const Corpus& corpus) {
  for (bool leo : {true, false}) {
    ParseWorkspace ws;
    ws.set_leo(leo);
    double best = 1e300, total = 0;
    for (int r = 0; r < 7; ++r) {
      const double t0 = now();
      total = 0;
      for (std::size_t i = 0; i < corpus.distinct(); ++i)
        total += static_cast<double>(corpus.counts[i]) * parse(g, corpus.sequences[i], ws).log_prob;
      best = std::min(best, now() - t0);
    }
    std::printf("  1 thread, %-12s %9.0f seq/s, ln p(D|G) = %.9f\n",
                leo ? "Leo items:" : "plain Earley:", static_cast<double>(corpus.distinct()) / best,
                total);
  }
}

// The turns of one 100,000-terminal style sequence: `turns` board or screw turns (Rng 7).
Sequence turn_sequence(Assembly& a, std::size_t turns) {
  Rng rng(7);
  Sequence s;
  const char* w[2][5] = {{"take_board", "close_board", "give_board", "open_board", "home"},
                         {"take_screw", "close_screw", "give_screw", "open_screw", "home"}};
  for (std::size_t k = 0; k < turns; ++k) {
    const int kind = static_cast<int>(rng.next() & 1);
    for (const char* x : w[kind]) s.push_back(*a.symbols.find(x));
  }
  return s;
}

struct LongRun {
  double seconds = 0, rss_peak_mib = 0, log_prob = 0;
  double chart_mib = 0;
  bool ok = false;
};

// One parse of a long turn sequence in a child process of its own, so that its peak RSS is its
// own: the recursion (`left`), Leo items on or off, the number of terminals.
LongRun long_parse_in_child(bool left, bool leo, std::size_t terminals) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Assembly a = assembly(left, 0.9);
    auto g = CompiledGrammar::compile(a.symbols, a.grammar);
    const Sequence s = turn_sequence(a, terminals / 5);
    LongRun run;
    ParseWorkspace ws;
    ws.set_leo(leo);
    const double t0 = now();
    const ParseResult r = parse(*g, s, ws);
    run.seconds = now() - t0;
    run.rss_peak_mib = static_cast<double>(peak_rss_kib()) / 1024.0;
    run.ok = r.ok;
    run.log_prob = r.log_prob;
    run.chart_mib = static_cast<double>(ws.memory_bytes()) / (1024.0 * 1024.0);
    const ssize_t written = write(fd[1], &run, sizeof run);
    _exit(written == static_cast<ssize_t>(sizeof run) ? 0 : 1);
  }
  close(fd[1]);
  LongRun run;
  const ssize_t got = read(fd[0], &run, sizeof run);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof run)) run.ok = false;
  return run;
}

// Right recursion with and without Leo items, and left recursion, at growing lengths: one child
// process per parse. The plain parser is quadratic, so it stops at `reference_max` terminals.
int right_recursion(std::size_t reference_max) {
  std::printf("%-10s %-22s %10s %14s %14s %s\n", "terminals", "parser", "time (s)",
              "peak RSS (MiB)", "chart (MiB)", "ln p");
  for (std::size_t n : {1000, 2000, 5000, 10000, 20000, 50000, 100000}) {
    struct Mode {
      const char* name;
      bool left, leo;
    };
    for (const Mode m :
         {Mode{"right, Leo items", false, true}, Mode{"right, plain Earley", false, false},
          Mode{"left (either)", true, true}}) {
      if (!m.left && !m.leo && n > reference_max) continue;
      const LongRun r = long_parse_in_child(m.left, m.leo, n);
      std::printf("%-10zu %-22s %10.3f %14.1f %14.1f %.6f%s\n", n, m.name, r.seconds,
                  r.rss_peak_mib, r.chart_mib, r.log_prob, r.ok ? "" : " (FAILED)");
      std::fflush(stdout);
    }
  }
  return 0;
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
  std::printf(
      "  compile %.1f ms, set_log_probs %.1f ms, parse all (1 thread) %.1f ms, "
      "one EM step (1 thread) %.1f ms; ln p(D|G) = %.4f\n",
      1e3 * t_compile, 1e3 * t_set, 1e3 * t_parse, 1e3 * t_em, s.log_likelihood);
  return 0;
}

// One 100,000-terminal sequence (20,000 turns): parse with a new workspace and reusing it, and
// inside-outside, with the peak RSS after each.
int long_sequence(bool left) {
  Assembly a = assembly(left, 0.9);
  auto g = CompiledGrammar::compile(a.symbols, a.grammar);
  if (!g) return std::fprintf(stderr, "%s\n", g.error().c_str()), 1;
  const Sequence s = turn_sequence(a, 20000);
  const long rss0 = peak_rss_kib();
  ParseWorkspace ws;
  const double t0 = now();
  const ParseResult r = parse(*g, s, ws);
  const double t1 = now();
  const long rss1 = peak_rss_kib();
  const ParseResult again = parse(*g, s, ws);
  const double t2 = now();
  const char* name = left ? "left-recursive" : "right-recursive, Leo items";
  std::printf(
      "100,000 terminals (%s): ln p = %.6f nats, parse %.1f ms with a new workspace, "
      "%.1f ms reusing it; peak RSS %.1f MiB (+%.1f MiB)\n",
      name, r.log_prob, 1e3 * (t1 - t0), 1e3 * (t2 - t1), rss1 / 1024.0, (rss1 - rss0) / 1024.0);
  if (again.log_prob != r.log_prob) std::printf("  (repeated parse differs!)\n");
  std::vector<double> counts(g->production_count());
  const double t3 = now();
  const ParseResult r2 = expected_counts(*g, s, ws, 1.0, counts);
  const double t4 = now();
  std::printf(
      "100,000 terminals (%s), inside-outside: ln p = %.6f nats, %.1f ms, peak RSS "
      "%.1f MiB\n\n",
      name, r2.log_prob, 1e3 * (t4 - t3), peak_rss_kib() / 1024.0);
  return 0;
}

// Reads a whole file; exits 1 with a message when it cannot.
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "bench_grammar: error: cannot read '%s'\n", path.c_str());
    std::exit(1);
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Your own grammar on your own demonstrations (one per line, docs/pcfg.md): parsing throughput
// on 1 thread and on all cores, with and without Leo items on 1 thread.
int own_files(const std::string& grammar_path, const std::string& demos_path, int cores) {
  SourceManager sources;
  Diagnostics diags;
  frontend::CompileOptions options;
  options.resolve_module = stdlib::find_module;
  auto program = frontend::compile_text(sources, grammar_path, slurp(grammar_path), options, diags);
  std::optional<ir::Demonstrations> demos;
  if (program) {
    const FileId file = sources.add(demos_path, slurp(demos_path));
    demos = ir::read_demonstrations(sources, file, program->symbols, diags);
  }
  if (!program || !demos || diags.error_count() > 0) {
    diags.print(std::cerr, sources);
    return 1;
  }
  auto g = CompiledGrammar::compile(program->symbols, program->grammar);
  if (!g) return std::fprintf(stderr, "bench_grammar: error: %s\n", g.error().c_str()), 1;
  const Corpus corpus = Corpus::from(demos->sequences);
  std::printf("%s on %s: %zu demonstrations, %zu distinct\n", grammar_path.c_str(),
              demos_path.c_str(), demos->sequences.size(), corpus.distinct());
  const CorpusScore check = score(*g, corpus, {.parallel = false});
  if (check.first_failure != kNone) {
    std::fprintf(stderr, "bench_grammar: error: distinct demonstration %u is not in the language\n",
                 check.first_failure + 1);
    return 1;
  }
  throughput("your demonstrations", *g, corpus, cores);
  compare_leo(*g, corpus);
  return 0;
}

// The throughput corpus as files, for timing `mpgc parse` on it (bench/cli_parse.py): the
// right- and left-recursive assembly grammars and `distinct` sequences of 20-80 terminals
// sampled from the right-recursive one (seed 1), one per line.
int write_corpus(const std::string& dir, std::size_t distinct) {
  std::string error;
  Corpus corpus;
  for (bool left : {false, true}) {
    Assembly a = assembly(left, 0.85);
    auto g = CompiledGrammar::compile(a.symbols, a.grammar);
    if (!g) return std::fprintf(stderr, "%s\n", g.error().c_str()), 1;
    if (!left) corpus = distinct_samples(*g, distinct, 20, 80, 1);
    ir::ProgramSkeleton skeleton;
    skeleton.name = left ? "assembly_left" : "assembly_right";
    const std::string path = dir + "/" + skeleton.name + ".mpg";
    if (!write_file_atomic(path, ir::print_mpg(ir::make_program(a.symbols, a.grammar, skeleton)),
                           error))
      return std::fprintf(stderr, "bench_grammar: error: %s\n", error.c_str()), 1;
    if (left) continue;
    std::string text;
    for (const Sequence& s : corpus.sequences) {
      for (std::size_t i = 0; i < s.size(); ++i) (text += i ? " " : "") += a.symbols.name(s[i]);
      text += '\n';
    }
    if (!write_file_atomic(dir + "/demos.txt", text, error))
      return std::fprintf(stderr, "bench_grammar: error: %s\n", error.c_str()), 1;
  }
  std::printf("wrote %s/assembly_right.mpg, %s/assembly_left.mpg, %s/demos.txt (%zu lines)\n",
              dir.c_str(), dir.c_str(), dir.c_str(), corpus.distinct());
  return 0;
}

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: bench_grammar [DISTINCT]\n"
               "       bench_grammar --scaling | --right-recursion [--reference-max N]\n"
               "       bench_grammar --grammar FILE.mpg --demos FILE\n"
               "       bench_grammar --write-corpus DIR [DISTINCT]\n"
               "Benchmarks of the PCFG engine; the figures are in docs/pcfg.md.\n\n"
               "  DISTINCT             distinct sequences of the built-in throughput corpus\n"
               "                       (default 10000)\n"
               "  --scaling            the inducer's initial grammar on 1,000 demonstrations\n"
               "  --right-recursion    one long sequence per process, 1,000-100,000 terminals:\n"
               "                       right recursion with and without Leo items, left recursion\n"
               "  --reference-max N    longest input of the plain parser there (default 20000)\n"
               "  --grammar FILE.mpg   time your own grammar (needs --demos)\n"
               "  --demos FILE         its demonstrations, one per line\n"
               "  --write-corpus DIR   write the throughput corpus and both grammars as files\n"
               "  -h, --help           print this text\n");
}

// A positive decimal integer, or nullopt.
std::optional<std::size_t> positive(const std::string& text) {
  std::size_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || value == 0) return std::nullopt;
  return value;
}

struct Args {
  std::string mode = "throughput", grammar, demos, corpus_dir;
  std::size_t distinct = 10000, reference_max = 20000;
};

// Exits 0 after --help, and 2 with a message on a bad argument.
Args parse_args(int argc, char** argv) {
  Args a;
  auto bad = [](const std::string& message) {
    std::fprintf(stderr, "bench_grammar: error: %s (see --help)\n", message.c_str());
    std::exit(2);
  };
  auto value = [&](int& i, const std::string& flag) {
    if (i + 1 >= argc) bad(flag + " needs a value");
    return std::string(argv[++i]);
  };
  bool positional = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      usage(stdout);
      std::exit(0);
    } else if (arg == "--scaling" || arg == "--right-recursion") {
      a.mode = arg.substr(2);
    } else if (arg == "--reference-max") {
      const auto n = positive(value(i, arg));
      if (!n) bad("--reference-max needs a positive integer");
      a.reference_max = *n;
    } else if (arg == "--grammar") {
      a.grammar = value(i, arg);
    } else if (arg == "--demos") {
      a.demos = value(i, arg);
    } else if (arg == "--write-corpus") {
      a.corpus_dir = value(i, arg);
    } else if (!arg.empty() && arg[0] != '-' && !positional) {
      const auto n = positive(arg);
      if (!n) bad("'" + arg + "' is not a positive number of sequences");
      a.distinct = *n;
      positional = true;
    } else {
      bad("unknown argument '" + arg + "'");
    }
  }
  if (a.grammar.empty() != a.demos.empty()) bad("--grammar and --demos go together");
  if (!a.grammar.empty()) a.mode = "files";
  if (!a.corpus_dir.empty()) a.mode = "write-corpus";
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  if (args.mode == "scaling") return scaling();
  if (args.mode == "right-recursion") return right_recursion(args.reference_max);
  if (args.mode == "write-corpus") return write_corpus(args.corpus_dir, args.distinct);
  const std::size_t distinct = args.distinct;
  const int cores = tbb::info::default_concurrency();
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  // Other processes on the machine take cores away from the multi-thread runs: say how busy.
  std::printf("PCFG engine benchmark: %d cores, load average %.2f %.2f %.2f\n\n", cores, load[0],
              load[1], load[2]);
  if (args.mode == "files") return own_files(args.grammar, args.demos, cores);

  // 1. One 100,000-terminal sequence (20,000 turns), left-recursive first, so that ru_maxrss is
  // its peak, then right-recursive (Leo items). `--right-recursion` measures each in a process
  // of its own.
  for (bool left : {true, false})
    if (long_sequence(left) != 0) return 1;

  // 2. Throughput on distinct sequences of 20-80 terminals, and on 40-terminal sequences.
  for (bool left : {true, false}) {
    Assembly a = assembly(left, 0.85);
    auto g = CompiledGrammar::compile(a.symbols, a.grammar);
    if (!g) return std::fprintf(stderr, "%s\n", g.error().c_str()), 1;
    const Corpus corpus = distinct_samples(*g, distinct, 20, 80, 1);
    throughput(left ? "left-recursive, 20-80 terminals" : "right-recursive, 20-80 terminals", *g,
               corpus, cores);
    compare_leo(*g, corpus);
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
      std::printf(
          "  inside-outside, %d thread(s): %d E-steps (%s) in %.3f s (%.2f ms/E-step), "
          "ln p(D|G) %.3f -> %.3f; rho(more turns) = %.4f, rho(board) = %.4f\n",
          threads, em->iterations, em->converged ? "converged" : "max iterations", t1 - t0,
          1e3 * (t1 - t0) / em->iterations, em->initial_log_likelihood, em->log_likelihood,
          std::exp(em->log_probs[1]), std::exp(em->log_probs[3]));
    }
    std::printf("\n");
  }
  std::printf("peak RSS of the whole run: %.1f MiB\n", peak_rss_kib() / 1024.0);
  return 0;
}
