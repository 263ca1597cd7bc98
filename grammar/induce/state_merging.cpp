// SPDX-License-Identifier: Apache-2.0
// The prefix-tree acceptor, k-tail state merging in blue-fringe order and state elimination of
// the inducer's regular generalisation (grammar/induce/). docs/induction.md, "Generalisation".
#include "grammar/induce/state_merging.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <map>
#include <set>

namespace mpg::induce {

// ---------------------------------------------------------------------------------------------
// RegexStore

RegexStore::RegexStore() {
  nodes_.push_back(Regex{});
  sorted_.push_back({Regex{}, 0});
}

std::uint32_t RegexStore::intern(Regex r) {
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(), r,
                             [](const auto& e, const Regex& x) { return e.first < x; });
  if (it != sorted_.end() && it->first == r) return it->second;
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(r);
  sorted_.insert(it, {std::move(r), id});
  return id;
}

void RegexStore::append_flat(Regex::Kind kind, std::uint32_t x,
                             std::vector<std::uint32_t>& parts) const {
  if (nodes_[x].kind != kind) {
    parts.push_back(x);
    return;
  }
  parts.insert(parts.end(), nodes_[x].parts.begin(), nodes_[x].parts.end());
}

std::uint32_t RegexStore::symbol(Sym s) {
  return intern(Regex{Regex::Kind::Symbol, s, {}});
}

std::uint32_t RegexStore::concat(std::uint32_t a, std::uint32_t b) {
  if (a == empty()) return b;
  if (b == empty()) return a;
  Regex r{Regex::Kind::Concat, 0, {}};
  append_flat(Regex::Kind::Concat, a, r.parts);
  append_flat(Regex::Kind::Concat, b, r.parts);
  return intern(std::move(r));
}

std::uint32_t RegexStore::alternation(std::uint32_t a, std::uint32_t b) {
  Regex r{Regex::Kind::Union, 0, {}};
  append_flat(Regex::Kind::Union, a, r.parts);
  append_flat(Regex::Kind::Union, b, r.parts);
  std::sort(r.parts.begin(), r.parts.end());
  r.parts.erase(std::unique(r.parts.begin(), r.parts.end()), r.parts.end());
  const bool has_star = std::any_of(r.parts.begin(), r.parts.end(), [&](std::uint32_t p) {
    return nodes_[p].kind == Regex::Kind::Star;
  });
  if (has_star && r.parts.front() == empty()) r.parts.erase(r.parts.begin());  // ε ∪ x* = x*
  if (r.parts.size() == 1) return r.parts.front();
  if (const auto factored = factor_common_ends(r.parts)) return *factored;
  return intern(std::move(r));
}

std::optional<std::uint32_t> RegexStore::factor_common_ends(
    const std::vector<std::uint32_t>& parts) {
  std::vector<std::vector<std::uint32_t>> seqs;
  for (std::uint32_t p : parts) {
    if (p == empty()) return std::nullopt;
    std::vector<std::uint32_t> seq;
    append_flat(Regex::Kind::Concat, p, seq);
    seqs.push_back(std::move(seq));
  }
  std::size_t shortest = seqs[0].size();
  for (const auto& q : seqs) shortest = std::min(shortest, q.size());
  std::size_t pre = 0, suf = 0;
  while (pre < shortest && std::all_of(seqs.begin(), seqs.end(),
                                       [&](const auto& q) { return q[pre] == seqs[0][pre]; }))
    ++pre;
  while (pre + suf < shortest && std::all_of(seqs.begin(), seqs.end(), [&](const auto& q) {
           return q[q.size() - 1 - suf] == seqs[0][seqs[0].size() - 1 - suf];
         }))
    ++suf;
  if (pre == 0 && suf == 0) return std::nullopt;
  // (u x v | u y v) = u (x | y) v, where x or y may be ε (an optional middle).
  auto span_of = [&](const std::vector<std::uint32_t>& q, std::size_t from, std::size_t to) {
    std::uint32_t out = empty();
    for (std::size_t i = from; i < to; ++i) out = concat(out, q[i]);
    return out;
  };
  std::uint32_t middle = span_of(seqs[0], pre, seqs[0].size() - suf);
  for (std::size_t i = 1; i < seqs.size(); ++i)
    middle = alternation(middle, span_of(seqs[i], pre, seqs[i].size() - suf));
  const std::uint32_t head = span_of(seqs[0], 0, pre);
  const std::uint32_t tail = span_of(seqs[0], seqs[0].size() - suf, seqs[0].size());
  return concat(concat(head, middle), tail);
}

std::uint32_t RegexStore::star(std::uint32_t a) {
  if (a == empty() || nodes_[a].kind == Regex::Kind::Star) return a;
  if (nodes_[a].kind == Regex::Kind::Union && nodes_[a].parts.front() == empty())
    return star(without_empty(a));  // (ε ∪ x)* = x*
  return intern(Regex{Regex::Kind::Star, 0, {a}});
}

std::uint32_t RegexStore::without_empty(std::uint32_t a) {
  if (nodes_[a].kind != Regex::Kind::Union || nodes_[a].parts.front() != empty()) return a;
  std::uint32_t out = nodes_[a].parts[1];
  for (std::size_t i = 2; i < nodes_[a].parts.size(); ++i)
    out = alternation(out, nodes_[a].parts[i]);
  return out;
}

bool RegexStore::nullable(std::uint32_t id) const {
  const Regex& r = nodes_[id];
  switch (r.kind) {
    case Regex::Kind::Empty:
    case Regex::Kind::Star:
      return true;
    case Regex::Kind::Symbol:
      return false;
    case Regex::Kind::Concat:
      return std::all_of(r.parts.begin(), r.parts.end(),
                         [&](std::uint32_t p) { return nullable(p); });
    case Regex::Kind::Union:
      return std::any_of(r.parts.begin(), r.parts.end(),
                         [&](std::uint32_t p) { return nullable(p); });
  }
  return false;
}

namespace {

// The end of a demonstration, as a symbol of a tail.
constexpr Sym kEndOfDemonstration = kNonTerminalBit - 1;
using Tail = std::vector<Sym>;
using Tails = std::vector<Tail>;  // sorted, distinct

// The prefix tree's quotient by the merges so far: a union-find over tree states, with the
// transitions and finality of every class at its representative.
class MergedAutomaton {
 public:
  // The prefix-tree acceptor of the distinct demonstrations; false beyond max_states states.
  bool build(const grammar::Corpus& corpus, std::size_t max_states) {
    add_state();
    for (const grammar::Sequence& d : corpus.sequences) {
      std::uint32_t s = 0;
      for (const ir::SymbolId t : d) {
        auto it = next_[s].find(t);
        if (it == next_[s].end()) {
          if (next_.size() >= max_states) return false;
          const std::uint32_t n = add_state();
          depth_[n] = depth_[s] + 1;
          next_[s].emplace(t, n);
          s = n;
        } else {
          s = it->second;
        }
      }
      final_[s] = 1;
    }
    rank_breadth_first();
    return true;
  }

  std::uint32_t find(std::uint32_t s) {
    while (parent_[s] != s) s = parent_[s] = parent_[parent_[s]];
    return s;
  }

  // Merges the class of b into that of a and folds their common transitions (the result stays
  // deterministic). Red classes stay representatives.
  void merge(std::uint32_t a, std::uint32_t b, const std::vector<char>& red) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> work{{a, b}};
    while (!work.empty()) {
      auto [x, y] = work.back();
      work.pop_back();
      x = find(x);
      y = find(y);
      if (x == y) continue;
      if (red[y] && !red[x]) std::swap(x, y);
      parent_[y] = x;
      final_[x] = static_cast<char>(final_[x] | final_[y]);
      for (const auto& [s, t] : next_[y]) {
        auto [it, inserted] = next_[x].emplace(s, t);
        if (!inserted) work.emplace_back(it->second, t);
      }
      next_[y].clear();
    }
  }

  // The futures of class c of at most k symbols: strings of k symbols, or shorter ones ending
  // with kEndOfDemonstration.
  Tails tails(std::uint32_t c, int k) {
    Tails out;
    if (k == 0) return {Tail{}};
    if (final_[c]) out.push_back({kEndOfDemonstration});
    for (const auto& [s, t] : next_[c])
      for (Tail& tail : tails(find(t), k - 1)) {
        tail.insert(tail.begin(), s);
        out.push_back(std::move(tail));
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  [[nodiscard]] std::size_t size() const { return next_.size(); }
  [[nodiscard]] std::uint32_t rank(std::uint32_t s) const { return rank_[s]; }
  [[nodiscard]] const std::map<Sym, std::uint32_t>& next(std::uint32_t c) const { return next_[c]; }
  [[nodiscard]] bool is_final(std::uint32_t c) const { return final_[c] != 0; }
  /// The number of symbols from the root to tree state s (the same for a whole class when only
  /// states of equal depth merge).
  [[nodiscard]] std::uint32_t depth(std::uint32_t s) const { return depth_[s]; }

 private:
  std::uint32_t add_state() {
    const auto n = static_cast<std::uint32_t>(next_.size());
    next_.emplace_back();
    final_.push_back(0);
    depth_.push_back(0);
    parent_.push_back(n);
    return n;
  }
  void rank_breadth_first() {
    rank_.assign(next_.size(), 0);
    std::deque<std::uint32_t> queue{0};
    std::uint32_t r = 0;
    while (!queue.empty()) {
      const std::uint32_t s = queue.front();
      queue.pop_front();
      rank_[s] = r++;
      for (const auto& [sym, t] : next_[s]) queue.push_back(t);
    }
  }
  std::vector<std::map<Sym, std::uint32_t>> next_;
  std::vector<char> final_;
  std::vector<std::uint32_t> depth_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> rank_;  // breadth-first order of the tree, symbols ascending
};

// Whether one set of futures holds the other: the smaller is then a sample of the larger.
bool nested(const Tails& a, const Tails& b) {
  return std::includes(a.begin(), a.end(), b.begin(), b.end()) ||
         std::includes(b.begin(), b.end(), a.begin(), a.end());
}

// The symbols of a shortest path from class `from` to class `to`, or nullopt when there is none.
std::optional<Tail> shortest_path(MergedAutomaton& m, std::uint32_t from, std::uint32_t to) {
  std::map<std::uint32_t, std::pair<std::uint32_t, Sym>> parent;  // class -> (previous, symbol)
  std::deque<std::uint32_t> queue{from};
  parent.emplace(from, std::pair{from, Sym{0}});
  while (!queue.empty()) {
    const std::uint32_t c = queue.front();
    queue.pop_front();
    for (const auto& [s, t] : m.next(c)) {
      const std::uint32_t d = m.find(t);
      if (!parent.emplace(d, std::pair{c, s}).second) continue;
      if (d == to) {
        Tail path;
        for (std::uint32_t x = to; x != from; x = parent.at(x).first)
          path.push_back(parent.at(x).second);
        std::reverse(path.begin(), path.end());
        return path;
      }
      queue.push_back(d);
    }
  }
  return std::nullopt;
}

// Whether u u occurs in some demonstration: the evidence that a loop over u repeats.
bool repeated_in(const grammar::Corpus& corpus, const Tail& u) {
  const std::size_t n = u.size();
  for (const grammar::Sequence& d : corpus.sequences)
    for (std::size_t i = 0; i + 2 * n <= d.size(); ++i) {
      bool twice = true;
      for (std::size_t j = 0; j < 2 * n && twice; ++j) twice = d[i + j] == u[j % n];
      if (twice) return true;
    }
  return false;
}

// Whether merging blue into red is supported: one's k-tails hold the other's, and when red reaches
// blue (the merge closes a loop over the path u between them) u is repeated in some demonstration,
// so that an optional part does not become a repeatable one.
bool mergeable(MergedAutomaton& m, const grammar::Corpus& corpus, const StateMergeOptions& options,
               std::uint32_t red, const Tails& red_tails, std::uint32_t blue,
               const Tails& blue_tails) {
  if (options.same_depth && m.depth(red) != m.depth(blue)) return false;
  if (options.equal_tails ? red_tails != blue_tails : !nested(red_tails, blue_tails)) return false;
  const std::optional<Tail> loop = shortest_path(m, red, blue);
  return !loop || repeated_in(corpus, *loop);
}

// Blue-fringe merging: the blue class of lowest rank merges into the first red class that is
// `mergeable` with it, or becomes red. False when the red set passes `max_red`.
bool merge_blue_fringe(MergedAutomaton& m, const grammar::Corpus& corpus,
                       const StateMergeOptions& options, std::size_t max_red) {
  const int k = options.k;
  std::vector<char> red(m.size(), 0);
  std::vector<std::uint32_t> reds{0};
  red[0] = 1;
  std::vector<Tails> red_tails{m.tails(0, k)};
  for (;;) {
    std::uint32_t blue = std::numeric_limits<std::uint32_t>::max();
    for (std::uint32_t r : reds)
      for (const auto& [s, t] : m.next(r)) {
        const std::uint32_t c = m.find(t);
        if (!red[c] &&
            (blue == std::numeric_limits<std::uint32_t>::max() || m.rank(c) < m.rank(blue)))
          blue = c;
      }
    if (blue == std::numeric_limits<std::uint32_t>::max()) return true;
    const Tails blue_tails = m.tails(blue, k);
    bool merged = false;
    for (std::size_t i = 0; i < reds.size() && !merged; ++i) {
      if (!mergeable(m, corpus, options, reds[i], red_tails[i], blue, blue_tails)) continue;
      m.merge(reds[i], blue, red);
      merged = true;
    }
    if (merged) {  // folding may have changed every red class's futures
      for (std::uint32_t& r : reds) r = m.find(r);
      std::sort(reds.begin(), reds.end(),
                [&](std::uint32_t a, std::uint32_t b) { return m.rank(a) < m.rank(b); });
      reds.erase(std::unique(reds.begin(), reds.end()), reds.end());
      red_tails.clear();
      for (std::uint32_t r : reds) red_tails.push_back(m.tails(r, k));
      continue;
    }
    if (reds.size() >= max_red) return false;
    red[blue] = 1;
    reds.push_back(blue);
    red_tails.push_back(blue_tails);
  }
}

// State elimination (Brzozowski–McCluskey): a new start S and end F, every other state removed
// in turn, cheapest first (in-degree × out-degree), until the edge S → F holds the language.
class Eliminator {
 public:
  Eliminator(std::size_t n, RegexStore& store) : out_(n + 2), in_(n + 2), store_(store) {}
  void add(std::uint32_t p, std::uint32_t q, std::uint32_t re) {
    auto [it, inserted] = out_[p].emplace(q, re);
    if (!inserted) it->second = store_.alternation(it->second, re);
    in_[q][p] = it->second;
  }
  std::uint32_t run(std::size_t n) {
    std::vector<char> gone(n, 0);
    for (std::size_t step = 0; step < n; ++step) {
      std::size_t q = n;
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (std::size_t s = 0; s < n; ++s) {
        if (gone[s]) continue;
        const std::size_t cost = in_[s].size() * out_[s].size();
        if (cost < best) {
          best = cost;
          q = s;
        }
      }
      gone[q] = 1;
      eliminate(static_cast<std::uint32_t>(q));
    }
    const auto it = out_[n].find(static_cast<std::uint32_t>(n + 1));
    return it == out_[n].end() ? store_.empty() : it->second;
  }

 private:
  void eliminate(std::uint32_t q) {
    const auto loop = out_[q].find(q);
    const std::uint32_t loop_star =
        loop == out_[q].end() ? store_.empty() : store_.star(loop->second);
    const auto ins = in_[q];
    const auto outs = out_[q];
    for (const auto& [p, rp] : ins) {
      if (p == q) continue;
      out_[p].erase(q);
      for (const auto& [r, rr] : outs) {
        if (r == q) continue;
        add(p, r, store_.concat(store_.concat(rp, loop_star), rr));
      }
    }
    for (const auto& [r, rr] : outs) in_[r].erase(q);
    out_[q].clear();
    in_[q].clear();
  }
  std::vector<std::map<std::uint32_t, std::uint32_t>> out_, in_;
  RegexStore& store_;
};

}  // namespace

std::optional<std::uint32_t> merged_language(const grammar::Corpus& corpus,
                                             const StateMergeOptions& options, RegexStore& store) {
  MergedAutomaton m;
  if (!m.build(corpus, options.max_states)) return std::nullopt;
  if (!merge_blue_fringe(m, corpus, options, /*max_red=*/500)) return std::nullopt;
  // The classes reachable from the root, numbered breadth-first.
  std::vector<std::uint32_t> index(m.size(), std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint32_t> states{m.find(0)};
  index[states[0]] = 0;
  for (std::size_t i = 0; i < states.size(); ++i)
    for (const auto& [s, t] : m.next(states[i])) {
      const std::uint32_t c = m.find(t);
      if (index[c] != std::numeric_limits<std::uint32_t>::max()) continue;
      index[c] = static_cast<std::uint32_t>(states.size());
      states.push_back(c);
    }
  const std::size_t n = states.size();
  Eliminator e(n, store);
  e.add(static_cast<std::uint32_t>(n), 0, store.empty());
  for (std::size_t i = 0; i < n; ++i) {
    if (m.is_final(states[i]))
      e.add(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(n + 1), store.empty());
    for (const auto& [s, t] : m.next(states[i]))
      e.add(static_cast<std::uint32_t>(i), index[m.find(t)], store.symbol(s));
  }
  return e.run(n);
}

}  // namespace mpg::induce
