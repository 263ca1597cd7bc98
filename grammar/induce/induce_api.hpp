// SPDX-License-Identifier: Apache-2.0
// The inducer's front door for callers that hold names, not enums (grammar/induce/): options as
// the command line spells them, the problem over read demonstrations, the induced ir::Program,
// and the score of a written grammar (what `mpgc induce` and `mpgc score` compute). Used by the
// Python module; docs/induction.md lists the options.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "grammar/induce/induce.hpp"
#include "grammar/rounding.hpp"
#include "ir/build.hpp"
#include "ir/demos.hpp"
#include "ir/program.hpp"

namespace mpg::induce {

/// "merge=1,split=1,chunk=2,insert=2" → η_op (Eq. 16); the error names the item that is an
/// unknown operator, lacks its '=' or has a weight that is negative or not a finite number.
Expected<OpWeights> parse_op_weights(const std::string& text);

/// The most chains one induction runs: each keeps its result, best and trace, and more than
/// this is not a search that finishes (tic-tac-toe's 15 demonstrations: 10,000 chains of 10
/// iterations took 22.8 s on 2 cores, so 65,536 chains of 400 would take about 1.7 hours,
/// extrapolated, the polish not counted).
inline constexpr int kMaxChains = 65536;

/// Induction options by name, as `mpgc induce` takes them. Empty strings and nullopt keep the
/// mode's value (the defaults, or paper_options() for mode "paper").
struct InduceSettings {
  std::string mode = "default";      ///< default, paper or exact
  std::optional<std::string> prior;  ///< description (default), marginal, grammar-poisson, …
  PriorParams eta;                   ///< η_R, η_{R_A}, η_r of Eq. 13-15
  /// η_R fixed at eta.eta_R; false (the default) integrates η_R out over its grid (Eq. E1).
  bool fixed_eta_rules = false;
  std::string op_weights;           ///< η_op of Eq. 16: "merge=1,split=1,chunk=2,insert=2"
  std::string chunk;                ///< repeats or uniform
  std::string schedule;             ///< geometric, linear, constant or decay
  std::string tie_break;            ///< structure, actions or first
  std::optional<double> t0, t_end;  ///< temperatures T_0, T_{n-1} (> 0)
  std::optional<double> decay;      ///< factor per iteration of the decay schedule, in (0, 1]
  std::optional<int> chains;        ///< independent chains (1 to kMaxChains)
  int iterations = 400;             ///< MCMC iterations per chain (>= 0)
  std::uint64_t seed = 1;
  bool hastings = true;    ///< q(G|G')/q(G'|G) in Eq. 21
  bool polish = true;      ///< greedy polish of each chain's best grammar
  bool generalise = true;  ///< also polish from the merged automata (InduceOptions::generalise)
  bool frames = true;      ///< frame instances in the repeats chunk proposal
  bool trace = true;       ///< keep every TraceRow
};

/// The options `settings` name; the error says which setting is wrong and what it accepts.
Expected<InduceOptions> make_induce_options(const InduceSettings& settings);

/// The problem over demonstrations read with UnknownWords::intern into `symbols` (alphabet:
/// every symbol of the table, in id order), with the relation that connects everything.
InductionProblem make_problem(const ir::SymbolTable& symbols, std::span<const ir::Sequence> demos);

/// The default of `digits` below: what `mpgc induce` prints without `--digits`.
constexpr int kDefaultDigits = grammar::kDefaultDigits;

/// ln ρ of `grammar` (deduplicated, rule-major) rounded for people, each rule by
/// ir::rounded_rule_log_probs: multiples of 10^-d summing to 1. `digits` is in 1..15.
std::vector<double> rounded_log_probs(const InductionGrammar& grammar,
                                      std::span<const double> log_probs, int digits);

/// The best grammar of `result` as a program: terminals of `alphabet`, readable non-terminal
/// names, the re-estimated ρ rounded to `digits` (rounded_log_probs) and the skeleton around it.
ir::Program induced_program(const std::vector<std::string>& alphabet, const InduceResult& result,
                            const ir::ProgramSkeleton& skeleton, int digits = kDefaultDigits);

/// The alphabet and corpus of a written grammar on demonstrations read against its symbols:
/// the demonstrations' terminals in first-appearance order, then the grammar's other
/// terminals, so |A| is what `mpgc induce` uses on the same demonstrations; the corpus is over
/// that alphabet. The relation is left empty.
InductionProblem alphabet_problem(const ir::SymbolTable& symbols, const ir::Grammar& grammar,
                                  std::span<const ir::Sequence> demos);

/// ln p(D|G), ln p(G) and the posterior of a written grammar on demonstrations read against
/// its symbols (`mpgc score`). The alphabet is the demonstrations' terminals in first-appearance
/// order, then the grammar's other terminals. With `fit`, ρ is re-estimated first; without it a
/// grammar with duplicate productions is an error.
Expected<Score> score_program(const ir::SymbolTable& symbols, const ir::Grammar& grammar,
                              std::span<const ir::Sequence> demos, const PriorParams& eta,
                              bool fit);

}  // namespace mpg::induce
