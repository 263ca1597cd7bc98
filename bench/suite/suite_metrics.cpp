// SPDX-License-Identifier: Apache-2.0
// The task suite's metrics (bench/suite/): precision, recall, structure and held-out
// log-likelihood of an induced grammar against its task's truth, every sequence drawn by
// grammar::sample or the forced sampler below and every membership decided by grammar::parse.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "bench/suite/suite_engine.hpp"
#include "bench/suite/task_suite.hpp"
#include "grammar/induce/induce_report.hpp"

namespace mpg::suite {
namespace {

using grammar::Rng;
using induce::InductionGrammar;
using induce::is_nonterminal_sym;
using induce::nonterminal_index;
using induce::Rhs;
using induce::Sym;

/// Strings per sub-task of the bounded comparison, and the longest draw of the precision test.
constexpr std::size_t kBoundedStrings = 2048;
constexpr std::size_t kMaxSampleLength = 2000;

// Independent streams of one evaluation seed.
enum class Stream : int { Precision = 1, Heldout = 2, Novel = 3 };
std::uint64_t stream_seed(std::uint64_t seed, Stream s) {
  return induce::chain_seed(seed, static_cast<int>(s));
}

bool parses(const EngineGrammar& g, std::span<const ir::SymbolId> d, grammar::ParseWorkspace& ws) {
  return g.compiled && grammar::parse(*g.compiled, d, ws).ok;
}

// L_k: the longest run of repetition k (UNITS → UNIT UNITS | UNIT) in the demonstrations' trees.
std::map<std::uint32_t, std::size_t> longest_counts(const Task& task, const EngineGrammar& truth,
                                                    std::span<const Sequence> demos,
                                                    grammar::ParseWorkspace& ws) {
  std::map<std::uint32_t, std::size_t> longest;
  for (std::uint32_t k : task.repetitions) longest[k] = 1;
  const auto a = static_cast<ir::SymbolId>(task.alphabet.size());
  for (const Sequence& d : grammar::Corpus::from(demos).sequences) {
    const auto r = grammar::parse(*truth.compiled, d, ws, {.tree = true});
    if (!r.ok || !r.tree) continue;
    const auto& nodes = r.tree->nodes;
    std::vector<std::size_t> run(nodes.size(), 0);
    // Children come after their parent in the array: fill runs from the back.
    for (std::size_t i = nodes.size(); i-- > 0;) {
      const ir::SymbolId s = nodes[i].symbol;
      if (s < a || !longest.count(s - a)) continue;
      std::size_t below = 0;
      for (std::uint32_t c : r.tree->children(static_cast<std::uint32_t>(i)))
        if (nodes[c].symbol == s) below = std::max(below, run[c]);
      run[i] = below + 1;
      longest[s - a] = std::max(longest[s - a], run[i]);
    }
  }
  return longest;
}

// One draw of the truth with every choice uniform and each run of repetition k a count uniform
// in counts[k] (inclusive).
void forced_expand(const Task& task, const RepetitionCounts& counts, Sym sym, Rng& rng,
                   Sequence& out) {
  if (!is_nonterminal_sym(sym)) {
    out.push_back(sym);
    return;
  }
  const std::uint32_t k = nonterminal_index(sym);
  const auto& rule = task.truth.rules[k];
  if (const auto it = counts.find(k); it != counts.end()) {
    const auto [lo, hi] = it->second;
    const std::size_t count = lo + uniform_index(rng, hi - lo + 1);
    for (std::size_t i = 0; i < count; ++i)
      for (Sym s : rule[1]) forced_expand(task, counts, s, rng, out);
    return;
  }
  for (Sym s : rule[uniform_index(rng, rule.size())]) forced_expand(task, counts, s, rng, out);
}

// ln p of the uniform back-off: each of |d| terminals and the stop among |A| + 1 outcomes.
double backoff_log_prob(std::size_t length, std::size_t alphabet) {
  return -static_cast<double>(length + 1) * std::log(static_cast<double>(alphabet + 1));
}

void precision_and_likelihood(const Task& task, const EngineGrammar& truth,
                              const EngineGrammar& induced, std::uint64_t seed,
                              const EvalOptions& options, std::vector<Sequence>& heldout,
                              Metrics& m, grammar::ParseWorkspace& ws) {
  std::size_t inside = 0;
  if (induced.compiled) {
    Rng rng(stream_seed(seed, Stream::Precision));
    grammar::SampleOptions so;
    so.max_length = kMaxSampleLength;
    for (std::size_t i = 0; i < options.precision_samples; ++i) {
      auto s = grammar::sample(*induced.compiled, rng, so);
      if (s && parses(truth, *s, ws)) ++inside;
    }
  }
  m.precision = options.precision_samples
                    ? static_cast<double>(inside) / static_cast<double>(options.precision_samples)
                    : std::numeric_limits<double>::quiet_NaN();
  auto h =
      grammar::sample(*truth.compiled, options.heldout_samples, stream_seed(seed, Stream::Heldout));
  if (!h) throw std::logic_error("suite: sampling " + task.name + ": " + h.error());
  heldout = std::move(*h);
  double ll = 0, truth_ll = 0;
  for (const Sequence& d : heldout) {
    truth_ll += grammar::parse(*truth.compiled, d, ws).log_prob;
    const auto r =
        induced.compiled ? grammar::parse(*induced.compiled, d, ws) : grammar::ParseResult{};
    ll += r.ok ? r.log_prob : backoff_log_prob(d.size(), task.alphabet.size());
  }
  const auto n = static_cast<double>(std::max<std::size_t>(heldout.size(), 1));
  m.heldout_ll = ll / n;
  m.truth_ll = truth_ll / n;
}

void recall(const Task& task, std::span<const Sequence> demos, const EngineGrammar& truth,
            const EngineGrammar& induced, std::uint64_t seed, const EvalOptions& options,
            const std::vector<Sequence>& heldout, Metrics& m, grammar::ParseWorkspace& ws) {
  RepetitionCounts counts;
  for (const auto& [k, l] : longest_counts(task, truth, demos, ws)) counts[k] = {1, 2 * l};
  const std::set<Sequence> seen(demos.begin(), demos.end());
  std::set<Sequence> novel;
  Rng rng(stream_seed(seed, Stream::Novel));
  for (std::size_t i = 0; i < options.novel_attempts; ++i) {
    Sequence d;
    forced_expand(task, counts, induce::nonterminal_sym(0), rng, d);
    if (!seen.count(d)) novel.insert(std::move(d));
  }
  std::size_t heldout_in = 0, novel_in = 0;
  for (const Sequence& d : heldout) heldout_in += parses(induced, d, ws) ? 1 : 0;
  for (const Sequence& d : novel) novel_in += parses(induced, d, ws) ? 1 : 0;
  m.novel = novel.size();
  m.recall_novel = novel.empty()
                       ? std::numeric_limits<double>::quiet_NaN()
                       : static_cast<double>(novel_in) / static_cast<double>(novel.size());
  const std::size_t total = heldout.size() + novel.size();
  m.recall = total ? static_cast<double>(heldout_in + novel_in) / static_cast<double>(total)
                   : std::numeric_limits<double>::quiet_NaN();
}

// The bound of sub-task k's comparison: 2 × the longest demonstration, lowered until the
// sub-task has at most kBoundedStrings strings that short.
std::size_t comparison_bound(const InductionGrammar& truth, std::uint32_t k, std::size_t longest) {
  std::size_t bound = std::max<std::size_t>(2 * longest, 4);
  while (bound > 1 && bounded_languages(truth, bound, kBoundedStrings)[k].saturated) --bound;
  return bound;
}

void structure(const Task& task, std::span<const Sequence> demos, const Induced& induced,
               Metrics& m) {
  const auto truth_finite = induce::finite_languages(task.truth);
  std::size_t longest = 0;
  for (const Sequence& d : demos) longest = std::max(longest, d.size());
  std::map<std::size_t, std::vector<BoundedLanguage>> by_bound;  // induced, per bound
  m.subtasks_found = 0;
  for (std::uint32_t k : task.subtasks) {
    bool found = false;
    if (truth_finite[k]) {
      found = induce::has_nonterminal_for(induced.grammar, *truth_finite[k]);
    } else {
      const std::size_t bound = comparison_bound(task.truth, k, longest);
      const auto truth_k = bounded_languages(task.truth, bound, kBoundedStrings)[k];
      auto it = by_bound.find(bound);
      if (it == by_bound.end())
        it = by_bound.emplace(bound, bounded_languages(induced.grammar, bound, kBoundedStrings))
                 .first;
      for (std::size_t j = 1; j < it->second.size() && !found; ++j)
        found = !it->second[j].saturated && it->second[j].strings == truth_k.strings;
    }
    m.subtasks_found += found ? 1 : 0;
  }
  m.structure = task.subtasks.empty() ? std::numeric_limits<double>::quiet_NaN()
                                      : static_cast<double>(m.subtasks_found) /
                                            static_cast<double>(task.subtasks.size());
}

// Concatenations of `prefix` strings with the language of one symbol, kept to `bound`
// terminals; false when the result passes `cap` strings or uses a saturated language.
bool extend(std::set<Rhs>& prefix, Sym s, const std::vector<BoundedLanguage>& langs,
            std::size_t bound, std::size_t cap) {
  std::set<Rhs> next;
  for (const Rhs& p : prefix) {
    if (!is_nonterminal_sym(s)) {
      if (p.size() + 1 > bound) continue;
      Rhs q = p;
      q.push_back(s);
      next.insert(std::move(q));
      continue;
    }
    const BoundedLanguage& l = langs[nonterminal_index(s)];
    if (l.saturated) return false;
    for (const Rhs& w : l.strings) {
      if (p.size() + w.size() > bound) continue;
      Rhs q = p;
      q.insert(q.end(), w.begin(), w.end());
      next.insert(std::move(q));
      if (next.size() > cap) return false;
    }
  }
  prefix = std::move(next);
  return true;
}

}  // namespace

EngineGrammar EngineGrammar::make(std::span<const std::string> alphabet,
                                  const InductionGrammar& grammar,
                                  std::span<const double> log_probs,
                                  std::span<const std::string> names) {
  EngineGrammar e;
  e.symbols = std::make_unique<ir::SymbolTable>();
  for (const std::string& t : alphabet) e.symbols->intern(t, ir::SymbolKind::Terminal);
  std::vector<ir::SymbolId> ids;
  for (std::size_t k = 0; k < grammar.rules.size(); ++k) {
    std::string name = "N";  // appended, not `"N" + …`: GCC 12's -Wrestrict false positive
    name += std::to_string(k);
    ids.push_back(
        e.symbols->intern(k < names.size() ? names[k] : name, ir::SymbolKind::NonTerminal));
  }
  e.ir = induce::to_ir(grammar, ids, log_probs);
  auto c = grammar::CompiledGrammar::compile(*e.symbols, e.ir);
  if (c)
    e.compiled = std::make_unique<grammar::CompiledGrammar>(std::move(*c));
  else
    e.error = c.error();
  return e;
}

std::vector<BoundedLanguage> bounded_languages(const InductionGrammar& grammar, std::size_t bound,
                                               std::size_t max_strings) {
  std::vector<BoundedLanguage> langs(grammar.rules.size());
  // Least fixpoint: every pass adds the strings derivable with one more level of nesting, and
  // none is longer than `bound`, so it ends after at most `bound` passes past the last change.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < grammar.rules.size(); ++k) {
      if (langs[k].saturated) continue;
      std::set<Rhs> all(langs[k].strings.begin(), langs[k].strings.end());
      bool saturated = false;
      for (const Rhs& rhs : grammar.rules[k]) {
        std::set<Rhs> part{Rhs{}};
        for (Sym s : rhs)
          if (!extend(part, s, langs, bound, max_strings)) {
            saturated = true;
            break;
          }
        if (saturated) break;
        all.insert(part.begin(), part.end());
        if (all.size() > max_strings) saturated = true;
      }
      if (saturated) {
        langs[k] = {{}, true};
        changed = true;
      } else if (all.size() != langs[k].strings.size()) {
        langs[k].strings.assign(all.begin(), all.end());
        changed = true;
      }
    }
  }
  return langs;
}

bool bounded_equal(const InductionGrammar& ga, std::uint32_t a, const InductionGrammar& gb,
                   std::uint32_t b, std::size_t bound, std::size_t max_strings) {
  const BoundedLanguage la = bounded_languages(ga, bound, max_strings)[a];
  const BoundedLanguage lb = bounded_languages(gb, bound, max_strings)[b];
  return !la.saturated && !lb.saturated && la.strings == lb.strings;
}

namespace {

// The spans [begin, end) of the tree's non-terminal nodes, other than START (non-terminal 0),
// whose non-terminal index passes `keep`.
template <typename Keep>
std::vector<std::pair<std::uint32_t, std::uint32_t>> spans(const grammar::ParseTree& tree,
                                                           ir::SymbolId alphabet, Keep keep) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& n : tree.nodes)
    if (n.symbol > alphabet && n.symbol != ir::kNoSymbol && keep(n.symbol - alphabet))
      out.emplace_back(n.begin, n.end);
  return out;
}

void cuts(const Task& task, std::span<const Sequence> demos, const EngineGrammar& truth,
          const EngineGrammar& ind, Metrics& m, grammar::ParseWorkspace& ws) {
  const auto a = static_cast<ir::SymbolId>(task.alphabet.size());
  const std::set<std::uint32_t> subtasks(task.subtasks.begin(), task.subtasks.end());
  std::size_t total = 0, crossing = 0;
  for (const Sequence& d : grammar::Corpus::from(demos).sequences) {
    if (!truth.compiled || !ind.compiled) break;
    const auto rt = grammar::parse(*truth.compiled, d, ws, {.tree = true});
    if (!rt.ok || !rt.tree) continue;
    const auto subtask_spans =
        spans(*rt.tree, a, [&](std::uint32_t k) { return subtasks.count(k) != 0; });
    const auto ri = grammar::parse(*ind.compiled, d, ws, {.tree = true});
    if (!ri.ok || !ri.tree) continue;
    for (const auto& span : spans(*ri.tree, a, [](std::uint32_t) { return true; })) {
      const std::uint32_t i = span.first, j = span.second;
      ++total;
      const bool crosses =
          std::any_of(subtask_spans.begin(), subtask_spans.end(), [&](const auto& c) {
            const auto [k, l] = c;
            return (i < k && k < j && j < l) || (k < i && i < l && l < j);
          });
      crossing += crosses ? 1 : 0;
    }
  }
  m.cuts_respected = total == 0 ? std::numeric_limits<double>::quiet_NaN()
                                : 1.0 - static_cast<double>(crossing) / static_cast<double>(total);
}

}  // namespace

std::map<std::uint32_t, std::size_t> longest_repetitions(const Task& task,
                                                         std::span<const Sequence> demos) {
  const EngineGrammar truth = EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  grammar::ParseWorkspace ws;
  return longest_counts(task, truth, demos, ws);
}

Sequence sample_forced(const Task& task, const RepetitionCounts& counts, Rng& rng) {
  Sequence d;
  forced_expand(task, counts, induce::nonterminal_sym(0), rng, d);
  return d;
}

Metrics evaluate(const Task& task, std::span<const Sequence> demos, const Induced& induced,
                 std::uint64_t seed, const EvalOptions& options) {
  const EngineGrammar truth = EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  const EngineGrammar ind = EngineGrammar::make(task.alphabet, induced.grammar, induced.log_probs);
  grammar::ParseWorkspace ws;
  Metrics m;
  std::vector<Sequence> heldout;
  precision_and_likelihood(task, truth, ind, seed, options, heldout, m, ws);
  recall(task, demos, truth, ind, seed, options, heldout, m, ws);
  structure(task, demos, induced, m);
  cuts(task, demos, truth, ind, m, ws);
  return m;
}

Summary summarize(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  Summary s;
  s.count = values.size();
  if (values.empty()) {
    s.median = s.worst_decile = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  // Nearest rank: the ⌈0.1 n⌉-th smallest.
  s.worst_decile = values[(n + 9) / 10 - 1];
  return s;
}

}  // namespace mpg::suite
