// SPDX-License-Identifier: Apache-2.0
// Leave-one-out outliers of the inducer (grammar/induce/outliers.hpp).
#include "grammar/induce/outliers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "grammar/earley.hpp"
#include "grammar/induce/extend.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/regular_candidates.hpp"
#include "grammar/inside_outside.hpp"

namespace mpg::induce {

InductionProblem without_sequences(const InductionProblem& problem,
                                   std::span<const std::size_t> drop) {
  InductionProblem out = problem;
  out.corpus = grammar::Corpus{};
  for (std::size_t i = 0; i < problem.corpus.sequences.size(); ++i)
    if (std::find(drop.begin(), drop.end(), i) == drop.end())
      out.corpus.add(problem.corpus.sequences[i], problem.corpus.counts[i]);
  return out;
}

InduceResult induce_without(const InductionProblem& problem, std::span<const Outlier> outliers,
                            const InduceOptions& options, const InductionGrammar* from) {
  std::vector<std::size_t> drop;
  for (const Outlier& x : outliers) drop.push_back(x.sequence);
  InductionProblem rest = without_sequences(problem, drop);
  if (from) rest.initial = extend_grammar(*from, rest.corpus, rest.alphabet.size());
  return induce(rest, options);
}

std::vector<std::size_t> first_copies(std::span<const grammar::Sequence> demonstrations) {
  std::vector<std::size_t> out;
  std::set<grammar::Sequence> seen;
  for (std::size_t i = 0; i < demonstrations.size(); ++i)
    if (seen.insert(demonstrations[i]).second) out.push_back(i);
  return out;
}

std::vector<Outlier> leave_one_out(const InductionProblem& problem, const InductionGrammar& grammar,
                                   std::span<const double> log_probs) {
  std::vector<Outlier> out;
  const std::size_t alphabet = problem.alphabet.size();
  const grammar::Corpus& corpus = problem.corpus;
  auto compiled = compile_induction_grammar(grammar, alphabet, log_probs);
  if (!compiled) return out;
  // The productions each distinct demonstration's Viterbi tree uses (expected counts of the
  // unambiguous grammar are those of its one tree).
  const std::size_t np = compiled->production_count();
  std::vector<std::vector<double>> uses(corpus.distinct(), std::vector<double>(np, 0.0));
  std::vector<double> log_p(corpus.distinct(), -INFINITY);
  grammar::ParseWorkspace ws;
  for (std::size_t i = 0; i < corpus.distinct(); ++i) {
    const grammar::ParseResult r =
        grammar::expected_counts(*compiled, corpus.sequences[i], ws, 1.0, uses[i]);
    if (!r.ok) return out;  // the grammar does not generate the corpus: nothing to say
    log_p[i] = r.log_prob;
  }
  for (std::size_t i = 0; i < corpus.distinct(); ++i) {
    if (corpus.counts[i] != 1) continue;
    std::vector<double> others(np, 0.0);
    for (std::size_t j = 0; j < corpus.distinct(); ++j)
      if (j != i)
        for (std::size_t p = 0; p < np; ++p)
          others[p] += static_cast<double>(corpus.counts[j]) * uses[j][p];
    const bool own = std::any_of(others.begin(), others.end(), [](double c) { return c <= 1e-9; });
    if (!own) continue;  // every production is also another's: G_{-d} = G
    const InductionGrammar rest = without_unused(grammar, others);
    if (rest.rules.empty() || !is_valid(rest, alphabet)) continue;
    auto g_rest = compile_induction_grammar(rest, alphabet, {});
    if (!g_rest) continue;
    const std::size_t drop[] = {i};
    const InductionProblem remaining = without_sequences(problem, drop);
    if (!grammar::reestimate(*g_rest, remaining.corpus)) continue;  // it lost another demonstration
    const grammar::Sequence& d = corpus.sequences[i];
    const double without = grammar::parse(*g_rest, d, ws).log_prob;
    const double chance =
        -static_cast<double>(d.size() + 1) * std::log(static_cast<double>(alphabet + 1));
    if (!(without < chance)) continue;
    out.push_back({i, log_p[i], without, chance, log_p[i] - std::max(without, chance)});
  }
  return out;
}

}  // namespace mpg::induce
