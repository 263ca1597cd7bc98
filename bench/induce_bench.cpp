// bench/induce_bench.cpp: times the inducer (grammar/induce.hpp): 400 iterations of one chain on
// tic-tac-toe and on the assembly task (targets < 0.1 s and < 1 s), and a scaling run on 1,000
// demonstrations sampled from the assembly grammar. Prints one line per run.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "grammar/compiled_grammar.hpp"
#include "grammar/induce.hpp"
#include "grammar/sampler.hpp"

using namespace mpg;
using namespace mpg::grammar;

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
  std::printf("%-34s %4d iterations  %8.4f s  accepted %3d  best ln posterior %.4f\n", name,
              r.iterations, s, r.accepted, r.best_score.log_posterior(o.prior));
  return s;
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  const std::string root = MPG_SOURCE_DIR;
  const InductionProblem ttt = load(root + "/examples/tictactoe/demos.txt");
  const InductionProblem assembly = load(root + "/examples/assembly/demos.txt");
  InduceOptions o;
  o.trace = false;
  o.eta = PriorParams{5, 2, 3};
  run("tic-tac-toe, 1 chain", ttt, o);
  o.eta = PriorParams{9, 2, 2};
  o.proposal.weights.eta = {1, 1, 2, 2};
  run("assembly, 1 chain", assembly, o);
  o.mode = ProposalMode::Paper;
  o.proposal.chunk = ChunkProposal::Uniform;
  run("assembly, 1 chain, paper mode", assembly, o);
  o = InduceOptions{};
  o.trace = false;
  o.eta = PriorParams{9, 2, 2};
  o.proposal.weights.eta = {1, 1, 2, 2};
  // Scaling: 1,000 demonstrations of 4-10 turns from a turn grammar over the same terminals.
  InductionProblem big;
  big.alphabet = assembly.alphabet;
  big.relation = assembly.relation;
  Rng rng(2024);
  const std::vector<ir::SymbolId> board = {0, 1, 2, 3, 4}, screw = {5, 6, 7, 8, 4};
  std::size_t terminals = 0;
  for (int d = 0; d < 1000; ++d) {
    Sequence s;
    const int turns = 4 + static_cast<int>(rng.uniform() * 7);
    for (int t = 0; t < turns; ++t) {
      const auto& turn = rng.uniform() < 0.5 ? board : screw;
      s.insert(s.end(), turn.begin(), turn.end());
    }
    terminals += s.size();
    big.corpus.add(s);
  }
  std::printf("scaling corpus: 1000 demonstrations, %zu distinct, %zu terminals\n",
              big.corpus.distinct(), terminals);
  run("assembly-like, 1000 demos, 1 chain", big, o);
  return 0;
}
