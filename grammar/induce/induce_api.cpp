// SPDX-License-Identifier: Apache-2.0
// Options by name, problems, induced programs and scores of written grammars
// (grammar/induce/induce_api.hpp).
#include "grammar/induce/induce_api.hpp"

#include "ir/printer_sugar.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "grammar/induce/induce_report.hpp"

namespace mpg::induce {
namespace {

/// The search options after the mode: chunk, schedule and tie-break by name.
Expected<void> apply_named_choices(const InduceSettings& s, InduceOptions& opt) {
  if (s.chunk == "uniform")
    opt.proposal.chunk = ChunkProposal::Uniform;
  else if (s.chunk == "repeats")
    opt.proposal.chunk = ChunkProposal::MaximalRepeats;
  else if (!s.chunk.empty())
    return make_error("chunk must be uniform or repeats");
  using K = Schedule::Kind;
  if (s.schedule == "geometric")
    opt.schedule.kind = K::Geometric;
  else if (s.schedule == "linear")
    opt.schedule.kind = K::Linear;
  else if (s.schedule == "constant")
    opt.schedule.kind = K::Constant;
  else if (s.schedule == "decay")
    opt.schedule.kind = K::Decay;
  else if (!s.schedule.empty())
    return make_error("schedule must be geometric, linear, constant or decay");
  if (s.tie_break == "structure")
    opt.tie = TieBreak::Structure;
  else if (s.tie_break == "actions")
    opt.tie = TieBreak::Actions;
  else if (s.tie_break == "first")
    opt.tie = TieBreak::First;
  else if (!s.tie_break.empty())
    return make_error("tie-break must be structure, actions or first");
  return {};
}

}  // namespace

Expected<OpWeights> parse_op_weights(const std::string& text) {
  OpWeights w;
  std::istringstream in(text);
  std::string item;
  constexpr const char* kWant = "op weights want merge=X,split=X,chunk=X,insert=X with X >= 0";
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return make_error(fmt::format("{}: '{}' has no '='", kWant, item));
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    double v = 0;
    std::size_t used = 0;
    try {
      v = std::stod(value, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != value.size() || v < 0 || !std::isfinite(v))
      return make_error(fmt::format("{}: the weight of '{}' is '{}', not a finite number >= 0",
                                    kWant, key, value));
    bool found = false;
    for (Op op : kOps)
      if (op_name(op) == key) {
        w.eta[static_cast<int>(op)] = v;
        found = true;
      }
    if (!found) return make_error(fmt::format("{}: '{}' is not an operator", kWant, key));
  }
  return w;
}

Expected<InduceOptions> make_induce_options(const InduceSettings& s) {
  InduceOptions opt;
  if (s.mode == "paper")
    opt = paper_options();
  else if (s.mode == "exact")
    opt.mode = ProposalMode::Exact;
  else if (s.mode != "default")
    return make_error("mode must be default, paper or exact");
  if (s.mode != "paper" || s.prior) {
    const std::string name = s.prior.value_or(std::string(prior_name(PriorKind::Description)));
    auto kind = parse_prior(name);
    if (!kind) return make_error("unknown prior '" + name + "'");
    opt.prior = *kind;
  }
  opt.eta = s.eta;
  if (s.fixed_eta_rules) opt.eta_R_grid.clear();
  if (!s.op_weights.empty()) {
    auto w = parse_op_weights(s.op_weights);
    if (!w) return make_error(w.error());
    opt.proposal.weights = *w;
  }
  if (auto named = apply_named_choices(s, opt); !named) return make_error(named.error());
  if (s.t0) opt.schedule.t0 = *s.t0;
  if (s.t_end) opt.schedule.t_end = *s.t_end;
  if (s.decay) opt.schedule.decay = *s.decay;
  if (!(opt.schedule.t0 > 0) || !(opt.schedule.t_end > 0))
    return make_error("temperatures must be positive");
  if (!(opt.schedule.decay > 0 && opt.schedule.decay <= 1))
    return make_error("decay must be in (0, 1]");
  if (s.chains) opt.chains = *s.chains;
  if (opt.chains < 1 || opt.chains > kMaxChains || s.iterations < 0)
    return make_error(fmt::format("chains must be 1 to {} and iterations >= 0", kMaxChains));
  if (!s.hastings) opt.hastings = false;
  if (!s.polish) opt.polish = false;
  if (!s.generalise) opt.generalise = false;
  if (!s.frames) opt.proposal.frames = false;
  opt.iterations = s.iterations;
  opt.seed = s.seed;
  opt.trace = s.trace;
  return opt;
}

InductionProblem make_problem(const ir::SymbolTable& symbols, std::span<const ir::Sequence> demos) {
  InductionProblem problem;
  for (std::size_t i = 0; i < symbols.size(); ++i)
    problem.alphabet.push_back(symbols.name(static_cast<ir::SymbolId>(i)));
  problem.corpus = grammar::Corpus::from(demos);
  problem.relation = ConnectivityRelation::everything(problem.alphabet.size());
  return problem;
}

std::vector<double> rounded_log_probs(const InductionGrammar& grammar,
                                      std::span<const double> log_probs, int digits) {
  std::vector<double> out;
  out.reserve(log_probs.size());
  std::size_t flat = 0;
  for (const auto& rule : grammar.rules) {
    const std::vector<double> rounded =
        ir::rounded_rule_log_probs(log_probs.subspan(flat, rule.size()), digits);
    out.insert(out.end(), rounded.begin(), rounded.end());
    flat += rule.size();
  }
  return out;
}

ir::Program induced_program(const std::vector<std::string>& alphabet, const InduceResult& result,
                            const ir::ProgramSkeleton& skeleton, int digits) {
  const InductionGrammar& g = result.best_dedup.grammar;
  const auto names = nonterminal_names(g, alphabet);
  ir::SymbolTable symbols;
  for (const std::string& t : alphabet) symbols.intern(t, ir::SymbolKind::Terminal);
  std::vector<ir::SymbolId> ids;
  ids.reserve(names.size());
  for (const std::string& n : names) ids.push_back(symbols.intern(n, ir::SymbolKind::NonTerminal));
  ir::Program program = ir::make_program(
      symbols, to_ir(g, ids, rounded_log_probs(g, result.best_score.log_probs, digits)), skeleton);
  ir::sugar_repetitions(program);  // UNITS -> UNIT UNITS | UNIT prints as UNIT+
  return program;
}

InductionProblem alphabet_problem(const ir::SymbolTable& symbols, const ir::Grammar& grammar,
                                  std::span<const ir::Sequence> demos) {
  InductionProblem problem;
  std::vector<ir::SymbolId> to_alpha(symbols.size(), UINT32_MAX);
  auto add = [&](ir::SymbolId id) {
    if (to_alpha[id] != UINT32_MAX) return;
    to_alpha[id] = static_cast<ir::SymbolId>(problem.alphabet.size());
    problem.alphabet.push_back(symbols.name(id));
  };
  for (const ir::Sequence& s : demos)
    for (ir::SymbolId t : s) add(t);
  for (const ir::Rule& rule : grammar.rules)
    for (const ir::Production& p : rule.productions)
      for (ir::SymbolId s : p.rhs)
        if (symbols.is_terminal(s)) add(s);
  for (ir::Sequence s : demos) {
    for (ir::SymbolId& t : s) t = to_alpha[t];
    problem.corpus.add(s);
  }
  return problem;
}

Expected<Score> score_program(const ir::SymbolTable& symbols, const ir::Grammar& grammar,
                              std::span<const ir::Sequence> demos, const PriorParams& eta,
                              bool fit) {
  InductionProblem problem = alphabet_problem(symbols, grammar, demos);
  problem.relation = ConnectivityRelation::everything(problem.alphabet.size());
  std::vector<double> log_probs;
  auto g = from_ir(symbols, grammar, problem.alphabet, &log_probs);
  if (!g) return make_error(g.error());
  if (!fit && dedup(*g).grammar.production_count() != g->production_count())
    return make_error(
        "duplicate productions; score with fit, which merges them (mpgc score --fit, "
        "Program.score(fit=True))");
  Scorer scorer(problem, eta);
  return scorer.score(*g, fit, log_probs);
}

}  // namespace mpg::induce
