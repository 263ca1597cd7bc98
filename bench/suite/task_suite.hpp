// SPDX-License-Identifier: Apache-2.0
// The generated task suite of the inducer (bench/suite/, issue 10): seeded ground-truth task
// grammars of the kinds people demonstrate to robots, demonstrations sampled from them, and the
// metrics that compare an induced grammar with its truth (precision, recall, structure, held-out
// log-likelihood), all through the PCFG engine's own sampler and Earley parser.
//
// Typical use (what `bench_induce --suite` and tests/unit/induce/suite_test.cpp do):
//
//   for (const suite::Task& task : suite::make_suite(1)) {
//     const auto demos = suite::sample_demonstrations(task, 20, seed);
//     const suite::Induced g = suite::induce_task(task, demos, induce::InduceOptions{});
//     const suite::Metrics m = suite::evaluate(task, demos, g, seed);
//   }
//
// Every grammar here (truth and induced) is an InductionGrammar over the task's alphabet:
// terminal t is task.alphabet[t]; rule 0 is START. Randomness is grammar::Rng only (no
// std::*_distribution), so the same seed gives the same tasks, demonstrations and metrics
// everywhere.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "grammar/induce/induce.hpp"
#include "grammar/sampler.hpp"
#include "ir/build.hpp"

namespace mpg::suite {

/// The kind of structure a task is built around (every task is a sequence of sub-tasks).
enum class Family : std::uint8_t {
  Exclusive,  ///< one exclusive choice between alternative sub-sequences
  Factorial,  ///< 2–4 independent choices: every combination is in the language
  Optional,   ///< 1–2 optional steps
  Repeat,     ///< a unit repeated 1..k times (UNITS → UNIT UNITS | UNIT)
  Nested,     ///< a repeated group of two sub-tasks nested inside the sequence
  Shared,     ///< one sub-task used in two or three places
  Mixed,      ///< a sequence of 3–5 slots drawn from all of the above
};
inline constexpr int kFamilyCount = 7;

/// "exclusive", "factorial", … (what the table prints).
const char* family_name(Family family);

/// A ground-truth task: a PCFG over an alphabet of 5–25 primitives.
struct Task {
  std::string name;  ///< "<family>-<k>", unique in the suite
  Family family = Family::Exclusive;
  std::vector<std::string> alphabet;  ///< the primitives, "a", "b", … in order of use
  induce::InductionGrammar truth;     ///< no duplicate productions; rule 0 = START
  std::vector<double> log_probs;      ///< ln ρ of every production of `truth`, rule-major
  std::vector<std::string> names;     ///< a readable name per non-terminal of `truth`
  /// The sub-tasks: every non-terminal of `truth` other than START (structure metric).
  std::vector<std::uint32_t> subtasks;
  /// The repetition rules (UNITS → UNIT UNITS | UNIT): rule index; production 0 recurses.
  std::vector<std::uint32_t> repetitions;
};

/// The suite: 42 tasks, 6 per family, generated from `seed` (the project's suite uses seed 1).
std::vector<Task> make_suite(std::uint64_t seed = 1);

/// The truth as mpg source text (`grammar NAME`, one rule per non-terminal), for people.
std::string truth_source(const Task& task);

/// A terminal string over task.alphabet (ir ids = alphabet indices).
using Sequence = grammar::Sequence;

/// `n` demonstrations drawn from the truth by grammar::sample with Rng(seed).
std::vector<Sequence> sample_demonstrations(const Task& task, std::size_t n, std::uint64_t seed);

/// An induced grammar over the task's alphabet, with ln ρ of its productions (rule-major).
struct Induced {
  induce::InductionGrammar grammar;  ///< deduplicated
  std::vector<double> log_probs;
};

/// An induced grammar as mpg source, with the inducer's names (induce::nonterminal_names) and
/// the `use` lines, library and keywords of `skeleton` (its name is the task's).
std::string induced_source(const Task& task, const Induced& induced,
                           const ir::ProgramSkeleton& skeleton = {});

/// Runs the inducer as `mpgc induce` does with no library: the alphabet is the demonstrated
/// terminals in order of first appearance, then the result is mapped back to task.alphabet.
/// With `search_best`, also the search's best before the readable rewrite
/// (InduceResult::search_best) over task.alphabet.
Induced induce_task(const Task& task, std::span<const Sequence> demos,
                    const induce::InduceOptions& options,
                    induce::InductionGrammar* search_best = nullptr);

/// ρ of `grammar` (deduplicated, over task.alphabet) re-estimated by EM on `demos`, as the
/// inducer's Scorer does; the grammar must generate every demonstration.
Induced fit(const Task& task, std::span<const Sequence> demos,
            const induce::InductionGrammar& grammar);

/// ln p(D|G) + ln p(G) of `grammar` (over task.alphabet) on `demos` under `prior`, ρ fitted by
/// EM as the inducer's Scorer does (nats); −∞ when it does not generate every demonstration.
/// The induced grammar and the truth are compared with it ("posterior ≥ truth's").
double fitted_log_posterior(const Task& task, std::span<const Sequence> demos,
                            const induce::InductionGrammar& grammar,
                            induce::PriorKind prior = induce::PriorKind::Description);

/// L_k: the longest run of every repetition rule k (UNITS → UNIT UNITS | UNIT) in the truth's
/// trees of `demos`; 1 for a repetition they never run.
std::map<std::uint32_t, std::size_t> longest_repetitions(const Task& task,
                                                         std::span<const Sequence> demos);

/// Repetition rule ↦ the inclusive range [lo, hi] of its run counts (1 ≤ lo ≤ hi).
using RepetitionCounts = std::map<std::uint32_t, std::pair<std::size_t, std::size_t>>;

/// One draw of the truth with every choice uniform and every run of a repetition rule in
/// `counts` a count uniform in its range (rules not in `counts` choose uniformly, as any rule).
/// The recall metric's novel sequences are these draws with counts 1..2 L_k.
Sequence sample_forced(const Task& task, const RepetitionCounts& counts, grammar::Rng& rng);

/// How many sequences each metric draws.
struct EvalOptions {
  std::size_t precision_samples = 200;  ///< sequences sampled from the induced grammar
  std::size_t heldout_samples = 100;    ///< fresh sequences sampled from the truth
  std::size_t novel_attempts = 100;     ///< draws of the forced sampler (recall, below)
};

/// The four measures of issue 10 for one induced grammar. Fractions are in [0, 1].
struct Metrics {
  /// Fraction of sequences sampled from the induced grammar (its own ρ) that the truth parses.
  /// A sample that fails (derivation too deep or too long) counts as outside the language.
  double precision = 0.0;
  /// Fraction of the recall set that the induced grammar parses: the held-out samples of the
  /// truth plus the novel sequences (below).
  double recall = 0.0;
  /// Fraction of the novel sequences that the induced grammar parses; NaN when there are none
  /// (every true sequence was demonstrated). Novel sequences are drawn from the truth with every
  /// choice uniform and every repetition count uniform in 1..2L (L = the longest count of that
  /// repetition in the demonstrations), and kept when not a demonstration: unseen combinations
  /// and counts up to twice the longest demonstrated.
  double recall_novel = 0.0;
  std::size_t novel = 0;  ///< number of distinct novel sequences
  /// Fraction of sub-tasks whose language is that of some induced non-terminal other than
  /// START: for a finite sub-task the languages are equal exactly; for an infinite one they are
  /// equal on every string of at most `bound` terminals (bounded_equal below).
  double structure = 0.0;
  std::size_t subtasks_found = 0;
  /// Fraction of the induced non-terminals' spans (other than START) in the Viterbi trees of
  /// the distinct demonstrations that cross no sub-task's span in the truth's Viterbi tree
  /// (the complement of PARSEVAL's crossing brackets): spans [i, j) and [k, l) cross when
  /// i < k < j < l or k < i < l < j. A rule for the end of one sub-task and the start of the
  /// next crosses, so its name spans a cut. NaN when the induced trees have no such span.
  double cuts_respected = 0.0;
  /// Mean ln p(d|G) over the held-out samples of the truth (nats per sequence), under the
  /// induced grammar; a sequence it cannot parse counts −(|d| + 1) ln(|A| + 1), the uniform
  /// back-off over A and a stop symbol.
  double heldout_ll = 0.0;
  double truth_ll = 0.0;  ///< the same mean under the truth (the entropy estimate)
  /// fitted_log_posterior of the induced grammar and of the truth (nats); NaN when not measured.
  double log_posterior = std::numeric_limits<double>::quiet_NaN();
  double truth_log_posterior = std::numeric_limits<double>::quiet_NaN();
  /// fitted_log_posterior of the search's best before the readable rewrite (nats).
  double search_log_posterior = std::numeric_limits<double>::quiet_NaN();
};

/// Measures `induced` against `task`'s truth; `demos` are the demonstrations it was induced
/// from (for L and the novel set). Deterministic in `seed`.
Metrics evaluate(const Task& task, std::span<const Sequence> demos, const Induced& induced,
                 std::uint64_t seed, const EvalOptions& options = {});

/// The languages of every non-terminal of `grammar` restricted to strings of at most `bound`
/// terminals; a language with more than `max_strings` such strings is `saturated` (so is one
/// whose productions pass `max_strings` partial concatenations, or that uses a saturated one:
/// saturation only ever makes two languages compare unequal).
struct BoundedLanguage {
  std::vector<induce::Rhs> strings;  ///< sorted, distinct
  bool saturated = false;
};
std::vector<BoundedLanguage> bounded_languages(const induce::InductionGrammar& grammar,
                                               std::size_t bound, std::size_t max_strings);

/// True when non-terminal `a` of `ga` and `b` of `gb` have the same strings of at most `bound`
/// terminals (both unsaturated at `max_strings`). Equal languages always pass; unequal ones pass
/// only when they differ on longer strings alone.
bool bounded_equal(const induce::InductionGrammar& ga, std::uint32_t a,
                   const induce::InductionGrammar& gb, std::uint32_t b, std::size_t bound,
                   std::size_t max_strings);

/// Medians and worst decile of a column (the table's summary). NaNs are skipped.
struct Summary {
  double median = 0.0;
  double worst_decile = 0.0;  ///< the 10th percentile (lower is worse), nearest rank
  std::size_t count = 0;
};
Summary summarize(std::vector<double> values);

}  // namespace mpg::suite
