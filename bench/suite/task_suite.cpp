// SPDX-License-Identifier: Apache-2.0
// The task suite's generator (bench/suite/): seeded ground-truth task grammars per family, their
// demonstrations (grammar::sample) and the inducer run as `mpgc induce` runs it. The metrics are
// in suite_metrics.cpp.
#include "bench/suite/task_suite.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "bench/suite/suite_engine.hpp"
#include "grammar/induce/induce_report.hpp"
#include "ir/build.hpp"
#include "ir/printer.hpp"

namespace mpg::suite {
namespace {

using grammar::Rng;
using induce::nonterminal_sym;
using induce::Rhs;
using induce::Sym;

constexpr std::size_t kMinAlphabet = 5, kMaxAlphabet = 25;
constexpr int kTasksPerFamily = 6;

// A sub-task and whether a readable grammar must have a non-terminal for it.
struct Slot {
  Sym sym = 0;
  bool optional = false;
  double presence = 1.0;  // ρ of the branch that takes an optional slot
};

// Builds one truth grammar: fresh primitives in order, rules with ρ, START last.
class Builder {
 public:
  Builder(Task& task, Rng& rng) : task_(task), rng_(rng) {
    task_.truth.rules.assign(1, {});
    task_.log_probs.clear();
    task_.names.assign(1, "START");
  }

  std::size_t below(std::size_t n) { return uniform_index(rng_, n); }
  double between(double lo, double hi) { return lo + (hi - lo) * rng_.uniform(); }

  Sym primitive() {
    const std::size_t t = task_.alphabet.size();
    std::string name(1, static_cast<char>('a' + t % 26));
    if (t >= 26) name += std::to_string(t / 26);
    task_.alphabet.push_back(std::move(name));
    return static_cast<Sym>(t);
  }
  Rhs primitives(std::size_t n) {
    Rhs r;
    for (std::size_t i = 0; i < n; ++i) r.push_back(primitive());
    return r;
  }

  // A new non-terminal with `productions` and weights (normalised here); `subtask` marks it for
  // the structure metric.
  Sym rule(const std::string& role, std::vector<Rhs> productions, std::vector<double> weights,
           bool subtask) {
    const auto k = static_cast<std::uint32_t>(task_.truth.rules.size());
    task_.truth.rules.push_back(std::move(productions));
    std::string name = role;
    name += std::to_string(++counts_[role]);
    task_.names.push_back(std::move(name));
    weights_.push_back(std::move(weights));
    if (subtask) task_.subtasks.push_back(k);
    return nonterminal_sym(k);
  }
  std::vector<double> random_weights(std::size_t n) {
    std::vector<double> w;
    for (std::size_t i = 0; i < n; ++i) w.push_back(between(0.5, 1.5));
    return w;
  }

  // A fixed run of 2–3 primitives (a sub-task only when used where its edges show).
  Sym fixed(bool subtask, std::size_t lo = 2, std::size_t hi = 3) {
    return rule("STEP", {primitives(lo + below(hi - lo + 1))}, {1.0}, subtask);
  }
  // m alternatives, each a fresh run of lo..hi primitives.
  Sym choice(std::size_t m, std::size_t lo, std::size_t hi) {
    std::vector<Rhs> alts;
    for (std::size_t i = 0; i < m; ++i) alts.push_back(primitives(lo + below(hi - lo + 1)));
    return rule("CHOICE", std::move(alts), random_weights(m), true);
  }
  // UNITS → unit UNITS | unit, continuing with probability q (Eq. of a geometric count).
  Sym repeat(Sym unit, const std::string& role) {
    const auto k = static_cast<std::uint32_t>(task_.truth.rules.size());
    const double q = between(0.35, 0.55);
    task_.repetitions.push_back(k);
    return rule(role, {{unit, nonterminal_sym(k)}, {unit}}, {q, 1.0 - q}, true);
  }
  // A repeated unit: one primitive, a fixed run or a choice of single primitives.
  Sym unit() {
    switch (below(3)) {
      case 0:
        return primitive();
      case 1:
        return rule("UNIT", {primitives(2 + below(2))}, {1.0}, true);
      default:
        return choice(2, 1, 2);
    }
  }

  // START → the slots in order, one production per combination of the optional ones.
  void finish(const std::vector<Slot>& slots) {
    std::vector<Rhs> prods{{}};
    std::vector<double> w{1.0};
    for (const Slot& s : slots) {
      std::vector<Rhs> next;
      std::vector<double> nw;
      for (std::size_t i = 0; i < prods.size(); ++i) {
        Rhs with = prods[i];
        with.push_back(s.sym);
        next.push_back(with);
        nw.push_back(w[i] * s.presence);
        if (s.optional) {
          next.push_back(prods[i]);
          nw.push_back(w[i] * (1.0 - s.presence));
        }
      }
      prods = std::move(next);
      w = std::move(nw);
    }
    task_.truth.rules[0] = std::move(prods);
    weights_.insert(weights_.begin(), std::move(w));
    for (const auto& ws : weights_) {
      double total = 0;
      for (double x : ws) total += x;
      for (double x : ws) task_.log_probs.push_back(std::log(x / total));
    }
  }

 private:
  Task& task_;
  Rng& rng_;
  std::vector<std::vector<double>> weights_;  // of rules 1.., START's inserted by finish()
  std::map<std::string, int> counts_;
};

std::vector<Slot> exclusive_slots(Builder& b) {
  const std::size_t around = 1 + b.below(3);  // 1 = before, 2 = after, 3 = both
  std::vector<Slot> s;
  if (around != 2) s.push_back({b.fixed(false)});
  s.push_back({b.choice(2 + b.below(3), 2, 3)});
  if (around != 1) s.push_back({b.fixed(false)});
  return s;
}

std::vector<Slot> factorial_slots(Builder& b) {
  std::vector<Slot> s;
  if (b.below(2) == 0) s.push_back({b.fixed(false, 2, 2)});
  const std::size_t choices = 2 + b.below(3);
  for (std::size_t i = 0; i < choices; ++i) {
    if (i > 0 && b.below(3) == 0) s.push_back({b.fixed(false, 1, 2)});
    s.push_back({b.choice(2 + b.below(2), 1, 2)});
  }
  return s;
}

std::vector<Slot> optional_slots(Builder& b) {
  const std::size_t n = 3 + b.below(2), optionals = 1 + b.below(2);
  std::vector<Slot> s;
  for (std::size_t i = 0; i < n; ++i) s.push_back({b.fixed(false)});
  // Optional slots sit at 1 and n−1 (or only one of them), never the first: each has mandatory
  // material on its left, so its edges show.
  for (std::size_t i = 0; i < optionals; ++i) {
    Slot& o = s[optionals == 1 ? 1 + b.below(n - 1) : (i == 0 ? 1 : n - 1)];
    o.optional = true;
    o.presence = b.between(0.3, 0.7);
  }
  return s;
}

std::vector<Slot> repeat_slots(Builder& b) {
  const std::size_t around = 1 + b.below(3);
  std::vector<Slot> s;
  if (around != 2) s.push_back({b.fixed(false)});
  s.push_back({b.repeat(b.unit(), "UNITS")});
  if (around != 1) s.push_back({b.fixed(false)});
  return s;
}

std::vector<Slot> nested_slots(Builder& b) {
  std::vector<Slot> s;
  s.push_back({b.fixed(false)});
  const Sym head = b.fixed(false, 2, 2);
  const Sym tail = b.below(2) == 0 ? b.choice(2, 1, 2) : b.primitive();
  const Sym group = b.rule("GROUP", {{head, tail}}, {1.0}, true);
  s.push_back({b.repeat(group, "GROUPS")});
  if (b.below(2) == 0) s.push_back({b.fixed(false)});
  return s;
}

std::vector<Slot> shared_slots(Builder& b) {
  const Sym shared = b.below(2) == 0
                         ? b.rule("SHARED", {b.primitives(2 + b.below(2))}, {1.0}, false)
                         : b.choice(2, 1, 2);
  const std::size_t uses = 2 + b.below(2);
  std::vector<Slot> s;
  for (std::size_t i = 0; i < uses; ++i) {
    s.push_back({i % 2 == 0 || b.below(2) == 0 ? b.fixed(false) : b.choice(2, 1, 1)});
    s.push_back({shared});
  }
  return s;
}

std::vector<Slot> mixed_slots(Builder& b) {
  const std::size_t n = 3 + b.below(3);
  std::vector<Slot> s;
  Sym shared = 0;
  bool has_shared = false, structured = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t kind = i == n - 1 && !structured ? 1 + b.below(4) : b.below(5);
    structured = structured || kind != 0;
    switch (kind) {
      case 0:
        s.push_back({b.fixed(false)});
        break;
      case 1:
        s.push_back({b.choice(2 + b.below(2), 1, 2)});
        break;
      case 2:
        s.push_back({b.fixed(false), true, b.between(0.3, 0.7)});
        break;
      case 3:
        s.push_back({b.repeat(b.unit(), "UNITS")});
        break;
      default:
        if (!has_shared) shared = b.rule("SHARED", {b.primitives(2)}, {1.0}, false);
        has_shared = true;
        s.push_back({shared});
    }
  }
  // An optional slot first would have no mandatory left neighbour: start with a fixed run.
  if (s.front().optional) s.insert(s.begin(), Slot{b.fixed(false)});
  return s;
}

Task make_task(Family family, int index, Rng& rng) {
  for (;;) {
    Task t;
    t.family = family;
    t.name = family_name(family);
    t.name += '-';
    t.name += std::to_string(index);
    Builder b(t, rng);
    std::vector<Slot> slots;
    switch (family) {
      case Family::Exclusive:
        slots = exclusive_slots(b);
        break;
      case Family::Factorial:
        slots = factorial_slots(b);
        break;
      case Family::Optional:
        slots = optional_slots(b);
        break;
      case Family::Repeat:
        slots = repeat_slots(b);
        break;
      case Family::Nested:
        slots = nested_slots(b);
        break;
      case Family::Shared:
        slots = shared_slots(b);
        break;
      case Family::Mixed:
        slots = mixed_slots(b);
        break;
    }
    // An optional non-terminal is a sub-task (its absence shows its edges), and so is one used
    // in two or more slots.
    for (const Slot& s : slots) {
      if (!induce::is_nonterminal_sym(s.sym)) continue;
      const auto uses =
          std::count_if(slots.begin(), slots.end(), [&](const Slot& o) { return o.sym == s.sym; });
      if (s.optional || uses >= 2) t.subtasks.push_back(induce::nonterminal_index(s.sym));
    }
    b.finish(slots);
    std::sort(t.subtasks.begin(), t.subtasks.end());
    t.subtasks.erase(std::unique(t.subtasks.begin(), t.subtasks.end()), t.subtasks.end());
    if (t.alphabet.size() >= kMinAlphabet && t.alphabet.size() <= kMaxAlphabet &&
        !t.subtasks.empty())
      return t;
  }
}

}  // namespace

std::size_t uniform_index(Rng& rng, std::size_t n) {
  const auto i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(n));
  return std::min(i, n - 1);
}

const char* family_name(Family family) {
  static constexpr std::array<const char*, kFamilyCount> kNames = {
      "exclusive", "factorial", "optional", "repeat", "nested", "shared", "mixed"};
  return kNames[static_cast<std::size_t>(family)];
}

std::vector<Task> make_suite(std::uint64_t seed) {
  std::vector<Task> tasks;
  for (int f = 0; f < kFamilyCount; ++f) {
    // One stream per family, so that a change to one family's generator leaves the others.
    Rng rng(induce::chain_seed(seed, f));
    for (int i = 1; i <= kTasksPerFamily; ++i)
      tasks.push_back(make_task(static_cast<Family>(f), i, rng));
  }
  return tasks;
}

namespace {
std::string source(const Task& task, const induce::InductionGrammar& g,
                   std::span<const double> log_probs, std::span<const std::string> names,
                   ir::ProgramSkeleton skel = {}) {
  const EngineGrammar e = EngineGrammar::make(task.alphabet, g, log_probs, names);
  skel.name = task.name;
  for (char& c : skel.name)
    if (c == '-') c = '_';
  return ir::print_mpg(ir::make_program(*e.symbols, e.ir, skel));
}
}  // namespace

std::string truth_source(const Task& task) {
  return source(task, task.truth, task.log_probs, task.names);
}

std::string induced_source(const Task& task, const Induced& induced,
                           const ir::ProgramSkeleton& skeleton) {
  return source(task, induced.grammar, induced.log_probs,
                induce::nonterminal_names(induced.grammar, task.alphabet), skeleton);
}

std::vector<Sequence> sample_demonstrations(const Task& task, std::size_t n, std::uint64_t seed) {
  const EngineGrammar e = EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  auto s = grammar::sample(*e.compiled, n, seed);
  // The truth's derivations end with probability 1 and are short: a failure is a bug here.
  if (!s) throw std::logic_error("suite: sampling " + task.name + ": " + s.error());
  return std::move(*s);
}

Induced induce_task(const Task& task, std::span<const Sequence> demos,
                    const induce::InduceOptions& options, induce::InductionGrammar* search_best) {
  // The alphabet as `mpgc induce` builds it: the demonstrated terminals, first appearance first.
  std::vector<std::uint32_t> to_local(task.alphabet.size(), grammar::kNone);
  std::vector<Sym> to_task;
  induce::InductionProblem problem;
  std::vector<Sequence> local;
  for (const Sequence& d : demos) {
    Sequence l;
    for (ir::SymbolId t : d) {
      if (to_local[t] == grammar::kNone) {
        to_local[t] = static_cast<std::uint32_t>(to_task.size());
        to_task.push_back(t);
        problem.alphabet.push_back(task.alphabet[t]);
      }
      l.push_back(to_local[t]);
    }
    local.push_back(std::move(l));
  }
  problem.corpus = grammar::Corpus::from(local);
  problem.relation = induce::ConnectivityRelation::everything(problem.alphabet.size());
  const induce::InduceResult r = induce::induce(problem, options);
  Induced out{r.best_dedup.grammar, r.best_score.log_probs};
  induce::InductionGrammar search = r.search_best;
  for (induce::InductionGrammar* g : {&out.grammar, &search})
    for (auto& rule : g->rules)
      for (Rhs& rhs : rule)
        for (Sym& s : rhs)
          if (!induce::is_nonterminal_sym(s)) s = to_task[s];
  if (search_best) *search_best = std::move(search);
  return out;
}

namespace {

/// `grammar` fitted (EM) and scored on `demos` over the task's alphabet, default η.
induce::Score fitted_score(const Task& task, std::span<const Sequence> demos,
                           const induce::InductionGrammar& grammar) {
  induce::InductionProblem problem;
  problem.alphabet = task.alphabet;
  problem.corpus = grammar::Corpus::from(demos);
  problem.relation = induce::ConnectivityRelation::everything(problem.alphabet.size());
  induce::Scorer scorer(problem, induce::PriorParams{});
  return scorer.score(grammar);
}

}  // namespace

Induced fit(const Task& task, std::span<const Sequence> demos,
            const induce::InductionGrammar& grammar) {
  const induce::Score s = fitted_score(task, demos, grammar);
  if (!s.valid) throw std::invalid_argument("suite: the grammar does not generate the demos");
  return {induce::dedup(grammar).grammar, s.log_probs};
}

double fitted_log_posterior(const Task& task, std::span<const Sequence> demos,
                            const induce::InductionGrammar& grammar, induce::PriorKind prior) {
  const induce::Score s = fitted_score(task, demos, grammar);
  return s.valid ? s.log_posterior(prior) : -std::numeric_limits<double>::infinity();
}

}  // namespace mpg::suite
