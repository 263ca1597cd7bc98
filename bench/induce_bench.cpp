// SPDX-License-Identifier: Apache-2.0
// bench/induce_bench.cpp: times the inducer (grammar/induce.hpp): 400 iterations of one chain on
// tic-tac-toe and on the assembly task (targets < 0.1 s and < 1 s), and a scaling run on 1,000
// demonstrations sampled from the assembly grammar. Prints one line per run. `--suite` prints the
// generated task suite's table (bench/suite/task_suite.hpp, docs/induction.md), `--paper` the
// paper mode's seeds under temperature schedules side by side.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "grammar/compiled_grammar.hpp"
#include "grammar/induce/induce.hpp"
#include "grammar/induce/induce_report.hpp"
#include "grammar/sampler.hpp"
#include "induce_suite.hpp"
#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/library.hpp"
#include "scaling_corpus.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;

namespace {

// Reads a demonstrations file: one per line, terminals separated by spaces, # comments.
InductionProblem load(const std::string& path) {
  InductionProblem p;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ls(line);
    std::string w;
    Sequence s;
    while (ls >> w) {
      std::size_t i = 0;
      while (i < p.alphabet.size() && p.alphabet[i] != w) ++i;
      if (i == p.alphabet.size()) p.alphabet.push_back(w);
      s.push_back(static_cast<ir::SymbolId>(i));
    }
    if (!s.empty()) p.corpus.add(s);
  }
  p.relation = ConnectivityRelation::everything(p.alphabet.size());
  return p;
}

double run(const char* name, const InductionProblem& p, const InduceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const ChainResult r = run_chain(p, o, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%-36s %4d iterations  %8.4f s  accepted %3d  polish %d steps  best ln posterior %.4f\n",
      name, r.iterations, s, r.accepted, r.polish_steps, r.best_score.log_posterior(o.prior));
  return s;
}

// The library's connectivity over the problem's alphabet (as `mpgc induce --library` does).
bool use_library(InductionProblem& p, const std::string& path) {
  auto lib = promp::load_library(path);
  if (!lib) return false;
  std::vector<int> index;
  for (const std::string& t : p.alphabet) index.push_back(lib->index_of(t));
  std::vector<std::vector<int>> demos;
  for (const Sequence& s : p.corpus.sequences) {
    std::vector<int> d;
    for (ir::SymbolId t : s)
      if (index[t] >= 0) d.push_back(index[t]);
    demos.push_back(d);
  }
  auto con = promp::compute_connectivity(*lib, demos);
  if (!con) return false;
  ConnectivityRelation rel;
  rel.alphabet_size = p.alphabet.size();
  rel.category_names = con->category_names;
  rel.categories.resize(p.alphabet.size());
  rel.connectible.assign(p.alphabet.size(), std::vector<char>(p.alphabet.size(), 0));
  for (std::size_t t = 0; t < p.alphabet.size(); ++t) {
    if (index[t] < 0) continue;
    for (int c : con->categories[static_cast<std::size_t>(index[t])])
      rel.categories[t].push_back(static_cast<std::uint32_t>(c));
    for (std::size_t u = 0; u < p.alphabet.size(); ++u)
      if (index[u] >= 0) rel.connectible[t][u] = con->connectible(index[t], index[u]) ? 1 : 0;
  }
  p.relation = std::move(rel);
  return true;
}

Rhs terminals(const InductionProblem& p, const std::string& words) {
  Rhs r;
  std::istringstream in(words);
  std::string w;
  while (in >> w)
    r.push_back(
        static_cast<Sym>(std::find(p.alphabet.begin(), p.alphabet.end(), w) - p.alphabet.begin()));
  return r;
}

struct Task {
  std::string name;
  InductionProblem problem;
  PriorParams eta;
  OpWeights weights;
  std::vector<std::set<Rhs>> turns;  ///< each must be some non-terminal's language…
  std::set<Rhs> turns_alt;           ///< …or all of them one non-terminal's
  std::size_t verbatim = 0;          ///< a production this long is a near-verbatim copy
  double paper_table = 0;            ///< ln posterior of Table 2 / 4 under grammar-poisson
};

bool whole_turns(const Task& t, const InductionGrammar& g) {
  const auto langs = finite_languages(g);
  auto has = [&](const std::set<Rhs>& l) {
    for (std::size_t k = 1; k < langs.size(); ++k)
      if (langs[k] && *langs[k] == l) return true;
    return false;
  };
  if (!t.turns_alt.empty() && has(t.turns_alt)) return true;
  return std::all_of(t.turns.begin(), t.turns.end(), has);
}

// Tic-tac-toe and assembly with the η and η_op of Sec. 9 and the ln posterior of Tables 2 and 4
// under the paper's prior; with `library`, the example libraries' connectivity. False when a
// library cannot be read.
bool paper_tasks(const std::string& root, bool library, Task& ttt, Task& as) {
  ttt = Task{
      "tic-tac-toe", load(root + "/examples/tictactoe/demos.txt"), {5, 2, 3}, {}, {}, {}, 5, 0};
  as = Task{"assembly", load(root + "/examples/assembly/demos.txt"),
            {9, 2, 2},  OpWeights{{1, 1, 2, 2}},
            {},         {},
            8,          0};
  const Rhs l = terminals(ttt.problem, "close place_left open"),
            r = terminals(ttt.problem, "close place_right open");
  ttt.turns = {{l}, {r}};
  ttt.turns_alt = {l, r};
  as.turns = {{terminals(as.problem, "take_board close_board give_board open_board home")},
              {terminals(as.problem, "take_screw close_screw give_screw open_screw home")}};
  {
    Scorer s(ttt.problem, ttt.eta);
    InductionGrammar t2;
    auto sym = [&](const char* w) { return terminals(ttt.problem, w)[0]; };
    t2.rules = {{{nonterminal_sym(1)}},
                {{sym("pick_near"), nonterminal_sym(2)}, {sym("pick_far"), nonterminal_sym(2)}},
                {{nonterminal_sym(3), sym("home")}, {nonterminal_sym(4), sym("home")}},
                {l},
                {r}};
    ttt.paper_table = s.score(t2).log_posterior(PriorKind::GrammarPoisson);
  }
  as.paper_table = -9.314344347245132;  // mpgc score examples/assembly/table4.mpg --fit
  if (library && (!use_library(ttt.problem, root + "/examples/tictactoe/tictactoe.promp.json") ||
                  !use_library(as.problem, root + "/examples/assembly/assembly.promp.json"))) {
    std::fprintf(stderr, "cannot load the example libraries\n");
    return false;
  }
  return true;
}

/// What seeds 1..S of one method give on one task.
struct SeedStats {
  int turns = 0, plain = 0, above = 0, generates = 0;
  double median = 0.0;  ///< of ln p(D|G) p(G) under the paper's prior (refitted)
};

// Seeds 1..`seeds` of `options` on `t`, scored under the paper's prior. `flagless` keeps the
// options' η and η_op; otherwise the task's of Sec. 9 (then `eta_override` and `w_override`).
SeedStats run_seeds(const Task& t, const InduceOptions& options, int seeds, bool flagless,
                    const double* eta_override = nullptr, const double* w_override = nullptr) {
  SeedStats st;
  std::vector<double> lps;
  for (int seed = 1; seed <= seeds; ++seed) {
    InduceOptions o = options;
    o.seed = static_cast<std::uint64_t>(seed);
    if (!flagless) {  // the per-task η and η_op of Sec. 9
      o.eta_R_grid.clear();
      o.eta = t.eta;
      o.proposal.weights = t.weights;
    }
    if (eta_override) {
      o.eta = PriorParams{eta_override[0], eta_override[1], eta_override[2]};
      if (o.eta.eta_R > 0) o.eta_R_grid.clear();
    }
    if (w_override)
      o.proposal.weights.eta = {w_override[0], w_override[1], w_override[2], w_override[3]};
    o.trace = false;
    const InduceResult res = induce::induce(t.problem, o);
    Scorer s(t.problem, t.eta);
    const Score sc = s.score(res.best_dedup.grammar);
    const double lp = sc.log_posterior(PriorKind::GrammarPoisson);
    st.generates += sc.valid ? 1 : 0;
    lps.push_back(lp);
    st.turns += whole_turns(t, res.best_dedup.grammar) ? 1 : 0;
    st.plain += longest_production(res.best_dedup.grammar) < t.verbatim ? 1 : 0;
    st.above += lp >= t.paper_table - 1e-9 ? 1 : 0;
  }
  std::sort(lps.begin(), lps.end());
  st.median =
      lps.size() % 2 ? lps[lps.size() / 2] : 0.5 * (lps[lps.size() / 2 - 1] + lps[lps.size() / 2]);
  return st;
}

// --paper [SEEDS]: `--mode paper` under temperature schedules side by side, seeds 1..S on both
// tasks (docs/induction.md, "The paper's schedule"). The first row is the schedule of `--mode
// paper` before T_i = 0.99^i (T from 1 to 0.1 over the run, geometric).
int paper_schedules(const std::string& root, int seeds) {
  Task ttt, as;
  if (!paper_tasks(root, false, ttt, as)) return 1;
  struct Row {
    std::string name;
    Schedule schedule;
  };
  using K = Schedule::Kind;
  const std::vector<Row> rows = {
      {"T 1 -> 0.1 over the run (before)", Schedule{K::Geometric, 1.0, 0.1}},
      {"T_i = 0.99^i (--mode paper)", paper_options().schedule},
      {"T_i = 0.98^i", Schedule{K::Decay, 1.0, 0.1, 0.98}},
      {"T_i = 0.995^i", Schedule{K::Decay, 1.0, 0.1, 0.995}},
      {"T_i = 0.3 * 0.99^i", Schedule{K::Decay, 0.3, 0.1, 0.99}},
  };
  std::printf(
      "| schedule (400 iterations, one chain) | task | >= table | median ln post. (paper prior) "
      "| whole turns | generates D |\n|---|---|---|---|---|---|\n");
  for (const Row& row : rows)
    for (const Task* t : {&ttt, &as}) {
      InduceOptions o = paper_options();
      o.schedule = row.schedule;
      const SeedStats st = run_seeds(*t, o, seeds, false);
      std::printf("| %s | %s | %d/%d | %.4f | %d/%d | %d/%d |\n", row.name.c_str(), t->name.c_str(),
                  st.above, seeds, st.median, st.turns, seeds, st.generates, seeds);
    }
  return 0;
}

// --table: seeds 1..20 for each prior × proposal on both tasks (docs/induction.md).
int table(const std::string& root, int seeds, bool library, const std::string& filter, int chains,
          double t0, double t_end, const double* eta_override, const double* w_override) {
  Task ttt, as;
  if (!paper_tasks(root, library, ttt, as)) return 1;
  struct Combo {
    std::string name;
    InduceOptions options;
    bool flagless = false;  ///< `mpgc induce` with no flag: its prior and η, uniform η_op
  };
  std::vector<Combo> combos;
  {
    InduceOptions none;
    if (chains > 0) none.chains = chains;
    combos.push_back({std::string(prior_name(none.prior)) + " / no flags", none, true});
  }
  for (std::size_t k = 0; k < kPriorCount; ++k) {
    const auto prior = static_cast<PriorKind>(k);
    InduceOptions paper = paper_options();
    paper.prior = prior;
    InduceOptions def;
    def.prior = prior;
    if (chains > 0) def.chains = chains;
    if (t0 > 0) def.schedule.t0 = t0;
    if (t_end > 0) def.schedule.t_end = t_end;
    combos.push_back({std::string(prior_name(prior)) + " / paper", paper});
    combos.push_back({std::string(prior_name(prior)) + " / default", def});
    if (prior != PriorKind::GeometricPoisson) continue;
    // Ablations of the default: each of its additions over the repeats proposal taken away.
    InduceOptions no_polish = def, no_frames = def, first = def, bare = def;
    no_polish.polish = false;
    no_frames.proposal.frames = false;
    first.tie = TieBreak::First;
    bare.polish = false;
    bare.proposal.frames = false;
    bare.tie = TieBreak::Actions;
    combos.push_back({std::string(prior_name(prior)) + " / default, no polish", no_polish});
    combos.push_back({std::string(prior_name(prior)) + " / default, no frame chunks", no_frames});
    combos.push_back({std::string(prior_name(prior)) + " / default, tie-break first", first});
    combos.push_back({std::string(prior_name(prior)) + " / repeats only (previous default)", bare});
  }
  std::printf(
      "| prior / proposal | task | whole turns | no verbatim | generates D | >= table | median ln "
      "post. (paper prior) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const Combo& c : combos)
    for (Task* t : {&ttt, &as}) {
      if (!filter.empty() && c.name.find(filter) == std::string::npos) continue;
      const SeedStats st = run_seeds(*t, c.options, seeds, c.flagless, eta_override, w_override);
      std::printf("| %s | %s | %d/%d | %d/%d | %d/%d | %d/%d | %.4f |\n", c.name.c_str(),
                  t->name.c_str(), st.turns, seeds, st.plain, seeds, st.generates, seeds, st.above,
                  seeds, st.median);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  if (argc >= 2 && std::strcmp(argv[1], "--suite") == 0)
    return mpg::bench::suite_main(argc - 1, argv + 1);
  if (argc >= 2 && std::strcmp(argv[1], "--paper") == 0)
    return paper_schedules(MPG_SOURCE_DIR, argc >= 3 ? std::atoi(argv[2]) : 20);
  // --table [SEEDS] [--library]: the search-quality table (docs/induction.md).
  if (argc >= 2 && std::strcmp(argv[1], "--table") == 0) {
    bool library = false;
    int seeds = 20;
    std::string filter;
    int chains = 0;
    double t0 = 0, t_end = 0;
    double eta[3], w[4];
    bool has_eta = false, has_w = false;
    for (int i = 2; i < argc; ++i) {
      if (std::strcmp(argv[i], "--eta") == 0 && i + 3 < argc) {
        for (double& e : eta) e = std::atof(argv[++i]);
        has_eta = true;
        continue;
      }
      if (std::strcmp(argv[i], "--w") == 0 && i + 4 < argc) {
        for (double& e : w) e = std::atof(argv[++i]);
        has_w = true;
        continue;
      }
      if (std::strcmp(argv[i], "--library") == 0)
        library = true;
      else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc)
        filter = argv[++i];
      else if (std::strcmp(argv[i], "--chains") == 0 && i + 1 < argc)
        chains = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--t0") == 0 && i + 1 < argc)
        t0 = std::atof(argv[++i]);
      else if (std::strcmp(argv[i], "--t-end") == 0 && i + 1 < argc)
        t_end = std::atof(argv[++i]);
      else
        seeds = std::atoi(argv[i]);
    }
    return table(MPG_SOURCE_DIR, seeds, library, filter, chains, t0, t_end, has_eta ? eta : nullptr,
                 has_w ? w : nullptr);
  }
  const std::string root = MPG_SOURCE_DIR;
  const InductionProblem ttt = load(root + "/examples/tictactoe/demos.txt");
  const InductionProblem assembly = load(root + "/examples/assembly/demos.txt");
  InduceOptions o;
  o.trace = false;
  o.eta_R_grid.clear();  // one chain at the tasks' η of Sec. 9
  o.eta = PriorParams{5, 2, 3};
  run("tic-tac-toe, 1 chain", ttt, o);
  o.polish = false;
  run("tic-tac-toe, 1 chain, no polish", ttt, o);
  o.polish = true;
  o.eta = PriorParams{9, 2, 2};
  o.proposal.weights.eta = {1, 1, 2, 2};
  run("assembly, 1 chain", assembly, o);
  o.polish = false;
  run("assembly, 1 chain, no polish", assembly, o);
  InduceOptions paper = paper_options();
  paper.trace = false;
  paper.eta = PriorParams{9, 2, 2};
  paper.proposal.weights.eta = {1, 1, 2, 2};
  run("assembly, 1 chain, paper mode", assembly, paper);
  o = InduceOptions{};
  o.trace = false;
  o.eta_R_grid.clear();
  o.eta = PriorParams{9, 2, 2};
  o.proposal.weights.eta = {1, 1, 2, 2};
  // Scaling: 1,000 demonstrations of 4-10 turns from a turn grammar over the same terminals.
  InductionProblem big;
  big.alphabet = assembly.alphabet;
  big.relation = assembly.relation;
  const std::vector<ir::SymbolId> board = {0, 1, 2, 3, 4}, screw = {5, 6, 7, 8, 4};
  big.corpus = mpg::bench::scaling_corpus(board, screw);
  std::size_t terminals = 0;
  for (std::size_t i = 0; i < big.corpus.distinct(); ++i)
    terminals += big.corpus.sequences[i].size() * big.corpus.counts[i];
  std::printf("scaling corpus: 1000 demonstrations, %zu distinct, %zu terminals\n",
              big.corpus.distinct(), terminals);
  // The engine's closures are dense over the non-terminals of unit/left-corner chains, and the
  // initial grammar has one unit production per distinct demonstration: few iterations here.
  o.iterations = argc >= 2 ? std::atoi(argv[1]) : 10;
  o.polish = false;  // the polish scores every neighbour of a 588-rule grammar: iterations only
  run("assembly-like, 1000 demos, 1 chain", big, o);
  return 0;
}
