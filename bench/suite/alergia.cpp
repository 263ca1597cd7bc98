// SPDX-License-Identifier: Apache-2.0
// ALERGIA, the suite's classical peer (bench/suite/alergia.hpp).
#include "bench/suite/alergia.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>

namespace mpg::suite {

namespace {

using State = Pfa::State;
using induce::Rhs;

Pfa prefix_tree(std::span<const Sequence> demos, std::size_t alphabet) {
  Pfa t;
  auto fresh = [&] {
    t.states.push_back(State{std::vector<std::uint32_t>(alphabet, Pfa::kNoState),
                             std::vector<double>(alphabet, 0.0), 0.0, 0.0});
    return static_cast<std::uint32_t>(t.states.size() - 1);
  };
  fresh();
  for (const Sequence& d : demos) {
    std::uint32_t q = 0;
    for (ir::SymbolId a : d) {
      t.states[q].passes += 1;
      t.states[q].count[a] += 1;
      if (t.states[q].next[a] == Pfa::kNoState) {
        const std::uint32_t n = fresh();
        t.states[q].next[a] = n;
      }
      q = t.states[q].next[a];
    }
    t.states[q].passes += 1;
    t.states[q].ends += 1;
  }
  return t;
}

/// Hoeffding's test that two frequencies f1/n1 and f2/n2 may come from one probability.
bool similar(double f1, double n1, double f2, double n2, double alpha) {
  if (n1 == 0 || n2 == 0) return true;
  const double bound =
      std::sqrt(0.5 * std::log(2.0 / alpha)) * (1.0 / std::sqrt(n1) + 1.0 / std::sqrt(n2));
  return std::abs(f1 / n1 - f2 / n2) <= bound;
}

/// Whether states x and y of the prefix tree `pta` are compatible: entered by the same symbol
/// (the output of AALpy's Markov-chain states) and with similar end and transition frequencies,
/// recursively through their common successors (the end is AALpy's '$' successor, a leaf that
/// always merges). As in AALpy, the test reads the prefix tree's own frequencies, not those the
/// folds have added.
bool compatible(const Pfa& pta, const std::vector<std::uint32_t>& label, std::uint32_t x,
                std::uint32_t y, double alpha, std::size_t alphabet) {
  if (label[x] != label[y]) return false;
  const State& a = pta.states[x];
  const State& b = pta.states[y];
  if (!similar(a.ends, a.passes, b.ends, b.passes, alpha)) return false;
  for (std::size_t s = 0; s < alphabet; ++s)
    if (!similar(a.count[s], a.passes, b.count[s], b.passes, alpha)) return false;
  for (std::size_t s = 0; s < alphabet; ++s)
    if (a.next[s] != Pfa::kNoState && b.next[s] != Pfa::kNoState &&
        !compatible(pta, label, a.next[s], b.next[s], alpha, alphabet))
      return false;
  return true;
}

/// Folds the subtree of y into x: frequencies added, successors merged recursively.
void fold(Pfa& t, std::uint32_t x, std::uint32_t y, std::size_t alphabet) {
  t.states[x].ends += t.states[y].ends;
  t.states[x].passes += t.states[y].passes;
  for (std::size_t s = 0; s < alphabet; ++s) {
    t.states[x].count[s] += t.states[y].count[s];
    const std::uint32_t ny = t.states[y].next[s];
    if (ny == Pfa::kNoState) continue;
    if (t.states[x].next[s] == Pfa::kNoState) {
      t.states[x].next[s] = ny;
    } else {
      fold(t, t.states[x].next[s], ny, alphabet);
    }
  }
}

/// The states reachable from 0, renumbered breadth-first.
Pfa compact(const Pfa& t, std::size_t alphabet) {
  std::vector<std::uint32_t> id(t.states.size(), Pfa::kNoState);
  std::vector<std::uint32_t> order{0};
  id[0] = 0;
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t s = 0; s < alphabet; ++s) {
      const std::uint32_t n = t.states[order[i]].next[s];
      if (n != Pfa::kNoState && id[n] == Pfa::kNoState) {
        id[n] = static_cast<std::uint32_t>(order.size());
        order.push_back(n);
      }
    }
  Pfa out;
  for (std::uint32_t q : order) {
    State st = t.states[q];
    for (auto& n : st.next)
      if (n != Pfa::kNoState) n = id[n];
    out.states.push_back(std::move(st));
  }
  return out;
}

double back_off(const Sequence& d, std::size_t alphabet) {
  return -static_cast<double>(d.size() + 1) * std::log(static_cast<double>(alphabet + 1));
}

constexpr double kAlphaGrid[] = {0.9, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.001, 1e-4};

}  // namespace

double Pfa::log_prob(std::span<const ir::SymbolId> d) const {
  std::uint32_t q = 0;
  double lp = 0.0;
  for (ir::SymbolId a : d) {
    const State& s = states[q];
    if (a >= s.next.size() || s.next[a] == kNoState || s.count[a] <= 0) return -INFINITY;
    lp += std::log(s.count[a] / s.passes);
    q = s.next[a];
  }
  const State& s = states[q];
  return s.ends > 0 ? lp + std::log(s.ends / s.passes) : -INFINITY;
}

Pfa alergia(std::span<const Sequence> demos, std::size_t alphabet, double alpha) {
  Pfa t = prefix_tree(demos, alphabet);
  const Pfa pta = t;  // the frequencies the tests read
  // Each state's prefix (its order: shorter first, then lexicographic) and entering symbol.
  std::vector<Sequence> prefix(t.states.size());
  std::vector<std::uint32_t> label(t.states.size(), Pfa::kNoState);
  for (std::size_t q = 0; q < t.states.size(); ++q)
    for (std::size_t s = 0; s < alphabet; ++s)
      if (const std::uint32_t n = t.states[q].next[s]; n != Pfa::kNoState) {
        prefix[n] = prefix[q];
        prefix[n].push_back(static_cast<ir::SymbolId>(s));
        label[n] = static_cast<std::uint32_t>(s);
      }
  auto before = [&](std::uint32_t x, std::uint32_t y) {
    return prefix[x].size() != prefix[y].size() ? prefix[x].size() < prefix[y].size()
                                                : prefix[x] < prefix[y];
  };
  std::vector<std::uint32_t> red{0};
  std::vector<bool> is_red(t.states.size(), false);
  is_red[0] = true;
  for (;;) {
    // The blue state: the first, by prefix, successor of a red state that is not red.
    std::uint32_t blue = Pfa::kNoState, from = 0;
    std::size_t via = 0;
    for (std::uint32_t r : red)
      for (std::size_t s = 0; s < alphabet; ++s) {
        const std::uint32_t n = t.states[r].next[s];
        if (n != Pfa::kNoState && !is_red[n] && (blue == Pfa::kNoState || before(n, blue))) {
          blue = n;
          from = r;
          via = s;
        }
      }
    if (blue == Pfa::kNoState) break;
    bool merged = false;
    for (std::uint32_t r : red)
      if (compatible(pta, label, r, blue, alpha, alphabet)) {
        t.states[from].next[via] = r;
        fold(t, r, blue, alphabet);
        merged = true;
        break;
      }
    if (!merged) {
      red.insert(std::upper_bound(red.begin(), red.end(), blue, before), blue);
      is_red[blue] = true;
    }
  }
  return compact(t, alphabet);
}

Induced pfa_grammar(const Pfa& pfa, std::size_t alphabet) {
  Induced out;
  out.grammar.rules.resize(pfa.states.size());
  std::vector<std::vector<double>> lp(pfa.states.size());
  for (std::size_t q = 0; q < pfa.states.size(); ++q) {
    const State& s = pfa.states[q];
    for (std::size_t a = 0; a < alphabet; ++a) {
      const std::uint32_t n = s.next[a];
      if (n == Pfa::kNoState || s.count[a] <= 0) continue;
      const double p = s.count[a] / s.passes;
      const State& t = pfa.states[n];
      const double end = t.ends / t.passes;
      if (end < 1.0) {
        out.grammar.rules[q].push_back({static_cast<induce::Sym>(a), induce::nonterminal_sym(n)});
        lp[q].push_back(std::log(p * (1.0 - end)));
      }
      if (end > 0.0) {
        out.grammar.rules[q].push_back({static_cast<induce::Sym>(a)});
        lp[q].push_back(std::log(p * end));
      }
    }
  }
  // States no production enters (they end with probability 1 and leave nowhere) are dropped.
  std::vector<std::uint32_t> id(out.grammar.rules.size(), Pfa::kNoState);
  std::uint32_t kept = 0;
  for (std::size_t q = 0; q < id.size(); ++q)
    if (!out.grammar.rules[q].empty()) id[q] = kept++;
  induce::InductionGrammar g;
  std::vector<std::vector<double>> glp;
  for (std::size_t q = 0; q < id.size(); ++q) {
    if (id[q] == Pfa::kNoState) continue;
    for (Rhs& p : out.grammar.rules[q])
      if (p.size() == 2) p[1] = induce::nonterminal_sym(id[induce::nonterminal_index(p[1])]);
    g.rules.push_back(std::move(out.grammar.rules[q]));
    glp.push_back(std::move(lp[q]));
  }
  out.grammar = std::move(g);
  lp = std::move(glp);
  // Renormalise per rule (the root's own end mass is 0 for non-empty demonstrations; a state
  // with an end of its own loses that mass, which no production can carry).
  for (auto& rule : lp) {
    double sum = 0.0;
    for (double x : rule) sum += std::exp(x);
    for (double x : rule) out.log_probs.push_back(x - std::log(sum));
  }
  return out;
}

std::span<const double> alpha_grid() {
  return kAlphaGrid;
}

double choose_alpha(std::span<const Sequence> demos, std::size_t alphabet) {
  constexpr std::size_t kFolds = 5;
  double best_alpha = kAlphaGrid[0], best = -INFINITY;
  for (double alpha : kAlphaGrid) {
    double total = 0.0;
    for (std::size_t f = 0; f < kFolds; ++f) {
      std::vector<Sequence> train, test;
      for (std::size_t i = 0; i < demos.size(); ++i)
        (i % kFolds == f ? test : train).push_back(demos[i]);
      if (train.empty() || test.empty()) continue;
      const Pfa pfa = alergia(train, alphabet, alpha);
      for (const Sequence& d : test) total += std::max(pfa.log_prob(d), back_off(d, alphabet));
    }
    if (total > best + 1e-9) {
      best = total;
      best_alpha = alpha;
    }
  }
  return best_alpha;
}

}  // namespace mpg::suite
