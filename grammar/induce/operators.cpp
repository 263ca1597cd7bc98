// SPDX-License-Identifier: Apache-2.0
// The operators of Sec. 7.2 and their move probabilities (Eq. 16-20) over the inducer's compact
// grammar (grammar/). Domains follow the paper with the changes of docs/induction.md.
#include "grammar/induce/operators.hpp"
#include "grammar/induce/prior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpg::induce {

namespace {

std::size_t uniform_index(grammar::Rng& rng, std::size_t n) {
  const auto i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(n));
  return i < n ? i : n - 1;
}

// Removes rule `a` and shifts every reference to a non-terminal above it down by one.
void erase_rule(InductionGrammar& g, std::uint32_t a) {
  g.rules.erase(g.rules.begin() + a);
  for (auto& rule : g.rules)
    for (Rhs& p : rule)
      for (Sym& s : p)
        if (is_nonterminal_sym(s) && nonterminal_index(s) > a)
          s = nonterminal_sym(nonterminal_index(s) - 1);
}

// A chunk that starts and ends with primitives of one category, the last connectible to the
// first (see is_complete_action in induce_report.hpp).
// Minimal: no interior primitive of that category already returns to the first one, so `B B`
// is not an action of its own when `B` is one.
bool chunk_is_action(std::span<const Sym> r, const ConnectivityRelation& relation) {
  const Sym first = r.front(), last = r.back();
  if (is_nonterminal_sym(first) || is_nonterminal_sym(last) || !relation.connectible[last][first])
    return false;
  for (std::uint32_t c : relation.categories[first]) {
    if (!relation.in_category(last, c)) continue;
    bool minimal = true;
    for (std::size_t i = 1; i + 1 < r.size() && minimal; ++i)
      if (!is_nonterminal_sym(r[i]) && relation.in_category(r[i], c) &&
          relation.connectible[r[i]][first])
        minimal = false;
    if (minimal) return true;
  }
  return false;
}

}  // namespace

std::string_view op_name(Op op) {
  switch (op) {
    case Op::Merge:
      return "merge";
    case Op::Split:
      return "split";
    case Op::Chunk:
      return "chunk";
    case Op::Insert:
      return "insert";
  }
  return "?";
}

Op complement(Op op) {
  switch (op) {
    case Op::Merge:
      return Op::Split;
    case Op::Split:
      return Op::Merge;
    case Op::Chunk:
      return Op::Insert;
    case Op::Insert:
      return Op::Chunk;
  }
  return op;
}

std::size_t Domains::size(Op op) const {
  switch (op) {
    case Op::Merge:
      return merge.size();
    case Op::Split:
      return split.size();
    case Op::Chunk:
      return chunk.size();
    case Op::Insert:
      return insert.size();
  }
  return 0;
}

bool Frames::has(Sym a, Sym b) const {
  return a < alphabet && b < alphabet && frequent[a * alphabet + b] != 0;
}

bool Frames::episode_shaped(std::span<const Sym> y) const {
  return !y.empty() && y.front() < alphabet && y.back() < alphabet && begins[y.front()] != 0 &&
         ends[y.back()] != 0;
}

Frames frequent_frames(const grammar::Corpus& corpus, std::size_t alphabet_size) {
  Frames f;
  f.alphabet = alphabet_size;
  f.frequent.assign(alphabet_size * alphabet_size, 0);
  f.begins.assign(alphabet_size, 0);
  f.ends.assign(alphabet_size, 0);
  for (const grammar::Sequence& s : corpus.sequences) {
    if (s.empty()) continue;
    if (s.front() < alphabet_size) f.begins[s.front()] = 1;
    if (s.back() < alphabet_size) f.ends[s.back()] = 1;
  }
  // The first filler seen per frame (UINT32_MAX: none yet); a second distinct one makes it
  // frequent.
  std::vector<Sym> filler(alphabet_size * alphabet_size, UINT32_MAX);
  for (const grammar::Sequence& s : corpus.sequences)
    for (std::size_t i = 0; i + 2 < s.size(); ++i) {
      if (s[i] >= alphabet_size || s[i + 2] >= alphabet_size) continue;
      const std::size_t key = s[i] * alphabet_size + s[i + 2];
      if (filler[key] == UINT32_MAX)
        filler[key] = s[i + 1];
      else if (filler[key] != s[i + 1])
        f.frequent[key] = 1;
    }
  return f;
}

bool is_frame_instance(std::span<const Sym> r, const Frames& frames) {
  return r.size() == 3 && !is_nonterminal_sym(r[0]) && !is_nonterminal_sym(r[2]) &&
         frames.has(r[0], r[2]);
}

Domains compute_domains(const InductionGrammar& grammar, const ConnectivityRelation& relation,
                        const ProposalOptions& options, std::span<const double> usage,
                        const Frames* frames) {
  Domains d;
  const auto n = static_cast<std::uint32_t>(grammar.rules.size());
  // split and insert.
  std::vector<std::size_t> occ(n, 0);
  for (const auto& rule : grammar.rules)
    for (const Rhs& p : rule)
      for (Sym s : p)
        if (is_nonterminal_sym(s)) ++occ[nonterminal_index(s)];
  for (std::uint32_t k = 1; k < n; ++k) {
    const auto& rule = grammar.rules[k];
    if (rule.size() >= 2 && occ[k] >= 2) d.split.push_back(k);
    // A unit production A → B is never inserted: no chunk of length ≥ 2 would undo it.
    if (rule.size() == 1 && rule[0].size() >= 2) d.insert.push_back(k);
  }
  // merge: equal signatures (Sec. 7.2.2).
  const auto sig = merge_signatures(grammar, relation);
  for (std::uint32_t j = 1; j < n; ++j)
    for (std::uint32_t k = j + 1; k < n; ++k)
      if (sig[j] == sig[k]) d.merge.emplace_back(j, k);
  // chunk: every distinct subsequence of length ≥ 2, with its occurrences' contexts and usage.
  struct Info {
    std::size_t count = 0;
    double weight = 0.0;
    bool left_diverse = false, right_diverse = false;
    Sym left = 0, right = 0;
  };
  std::vector<Info> info;
  constexpr Sym kBoundary = UINT32_MAX;
  std::size_t flat = 0;
  for (const auto& rule : grammar.rules)
    for (const Rhs& p : rule) {
      const bool sole = rule.size() == 1;
      const double u = flat < usage.size() ? usage[flat] : 0.0;
      ++flat;
      for (std::size_t i = 0; i + 2 <= p.size(); ++i) {
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          // The whole sole production of A would only hide A behind a unit production A → C.
          if (sole && i == 0 && j + 1 == p.size()) continue;
          const auto [at, fresh] = d.chunk.insert(std::span<const Sym>(p).subspan(i, j - i + 1));
          if (fresh) info.emplace_back();
          Info& e = info[at];
          const Sym left = i == 0 ? kBoundary : p[i - 1];
          const Sym right = j + 1 == p.size() ? kBoundary : p[j + 1];
          if (e.count == 0) {
            // A production boundary is a context of its own, never equal to another.
            e.left = left;
            e.right = right;
            e.left_diverse = left == kBoundary;
            e.right_diverse = right == kBoundary;
          } else {
            if (left == kBoundary || left != e.left) e.left_diverse = true;
            if (right == kBoundary || right != e.right) e.right_diverse = true;
          }
          ++e.count;
          e.weight += u;
        }
      }
    }
  const std::size_t m = d.chunk.size();
  d.chunk_prob.assign(m, m ? 1.0 / static_cast<double>(m) : 0.0);
  if (options.chunk == ChunkProposal::MaximalRepeats && m > 0) {
    std::vector<double> w(m, 0.0);
    double total = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const Info& e = info[i];
      // Maximal repeats, and repeated frame instances and (with a library) complete actions,
      // which a maximal repeat may hide: `close place_left open` is always followed by `home`.
      const bool action =
          e.count >= 2 && !relation.category_names.empty() && chunk_is_action(d.chunk[i], relation);
      const bool frame = e.count >= 2 && frames && is_frame_instance(d.chunk[i], *frames);
      if ((e.count >= 2 && e.left_diverse && e.right_diverse) || action || frame) {
        w[i] = e.weight * static_cast<double>(d.chunk[i].size() - 1);
        total += w[i];
      }
    }
    if (total > 0.0) {
      const double eps = options.chunk_uniform_mix;
      for (std::size_t i = 0; i < m; ++i)
        d.chunk_prob[i] = (1.0 - eps) * w[i] / total + eps / static_cast<double>(m);
    }
  }
  return d;
}

InductionGrammar apply_merge(const InductionGrammar& grammar, std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  InductionGrammar g = grammar;
  auto& ra = g.rules[a];
  ra.insert(ra.end(), g.rules[b].begin(), g.rules[b].end());
  const Sym sb = nonterminal_sym(b), sa = nonterminal_sym(a);
  for (auto& rule : g.rules)
    for (Rhs& p : rule) std::replace(p.begin(), p.end(), sb, sa);
  erase_rule(g, b);
  return g;
}

InductionGrammar apply_split(const InductionGrammar& grammar, std::uint32_t a,
                             std::span<const char> production_side,
                             std::span<const char> occurrence_side) {
  InductionGrammar g = grammar;
  const auto k = static_cast<std::uint32_t>(g.rules.size());
  const Sym sa = nonterminal_sym(a), sk = nonterminal_sym(k);
  std::size_t o = 0;
  for (auto& rule : g.rules)
    for (Rhs& p : rule)
      for (Sym& s : p)
        if (s == sa) {
          if (o < occurrence_side.size() && occurrence_side[o]) s = sk;
          ++o;
        }
  std::vector<Rhs> keep, moved;
  for (std::size_t i = 0; i < g.rules[a].size(); ++i)
    (i < production_side.size() && production_side[i] ? moved : keep).push_back(g.rules[a][i]);
  g.rules[a] = std::move(keep);
  g.rules.push_back(std::move(moved));
  return g;
}

InductionGrammar apply_chunk(const InductionGrammar& grammar, std::span<const Sym> r) {
  InductionGrammar g = grammar;
  const Sym c = nonterminal_sym(static_cast<std::uint32_t>(g.rules.size()));
  Rhs out;
  for (auto& rule : g.rules)
    for (Rhs& p : rule) {
      if (p.size() < r.size()) continue;
      out.clear();
      std::size_t i = 0;
      bool changed = false;
      while (i < p.size()) {
        if (i + r.size() <= p.size() &&
            std::equal(r.begin(), r.end(), p.begin() + static_cast<std::ptrdiff_t>(i))) {
          out.push_back(c);
          i += r.size();
          changed = true;
        } else {
          out.push_back(p[i++]);
        }
      }
      if (changed) p = out;
    }
  g.rules.push_back({Rhs(r.begin(), r.end())});
  return g;
}

InductionGrammar apply_insert(const InductionGrammar& grammar, std::uint32_t a) {
  InductionGrammar g = grammar;
  const Rhs r = g.rules[a][0];
  const Sym sa = nonterminal_sym(a);
  Rhs out;
  for (std::size_t k = 0; k < g.rules.size(); ++k) {
    if (k == a) continue;
    for (Rhs& p : g.rules[k]) {
      if (std::find(p.begin(), p.end(), sa) == p.end()) continue;
      out.clear();
      for (Sym s : p) {
        if (s == sa)
          out.insert(out.end(), r.begin(), r.end());
        else
          out.push_back(s);
      }
      p = out;
    }
  }
  erase_rule(g, a);
  return g;
}

InductionGrammar inline_names(InductionGrammar grammar) {
  for (;;) {
    const std::vector<bool> names = name_rules(grammar);
    const auto last = std::find(names.rbegin(), names.rend(), true);
    if (last == names.rend()) return grammar;
    grammar = apply_insert(grammar, static_cast<std::uint32_t>(names.rend() - last - 1));
  }
}

InductionGrammar apply_move(const InductionGrammar& grammar, const Move& move) {
  switch (move.op) {
    case Op::Merge:
      return apply_merge(grammar, move.a, move.b);
    case Op::Split:
      return apply_split(grammar, move.a, move.production_side, move.occurrence_side);
    case Op::Chunk:
      return apply_chunk(grammar, move.chunk);
    case Op::Insert:
      return apply_insert(grammar, move.a);
  }
  return grammar;
}

double log_op_prob(const Domains& domains, const OpWeights& weights, Op op) {
  double total = 0.0;
  for (Op o : kOps)
    if (domains.size(o) > 0) total += weights[o];
  if (domains.size(op) == 0 || weights[op] <= 0.0 || total <= 0.0) return kNegInf;
  return std::log(weights[op] / total);  // Eq. 16
}

double log_split_assignment(std::size_t productions, std::size_t occurrences) {
  // ln(2^n − 2) = n ln 2 + ln(1 − 2^{1−n}), stable for large n.
  auto log_pow2_minus_2 = [](std::size_t n) {
    const double dn = static_cast<double>(n);
    return dn * std::log(2.0) + std::log1p(-std::exp2(1.0 - dn));
  };
  return std::log(2.0) - log_pow2_minus_2(productions) - log_pow2_minus_2(occurrences);  // Eq. 17
}

Move sample_move(const InductionGrammar& grammar, const Domains& domains,
                 const ProposalOptions& options, grammar::Rng& rng) {
  double total = 0.0;
  for (Op o : kOps)
    if (domains.size(o) > 0) total += options.weights[o];
  double u = rng.uniform() * total;
  Op op = Op::Merge;
  for (Op o : kOps) {
    if (domains.size(o) == 0 || options.weights[o] <= 0.0) continue;
    op = o;
    if (u < options.weights[o]) break;
    u -= options.weights[o];
  }
  Move m;
  m.op = op;
  switch (op) {
    case Op::Merge: {
      const auto& pr = domains.merge[uniform_index(rng, domains.merge.size())];
      m.a = pr.first;
      m.b = pr.second;
      break;
    }
    case Op::Split: {
      m.a = domains.split[uniform_index(rng, domains.split.size())];
      const std::size_t r = grammar.rules[m.a].size();
      const std::size_t nocc = occurrences(grammar, m.a);
      auto draw = [&](std::vector<char>& side, std::size_t count) {
        side.assign(count, 0);
        for (;;) {
          std::size_t ones = 0;
          for (auto& s : side) {
            s = static_cast<char>(rng.next() >> 63);
            ones += static_cast<std::size_t>(s);
          }
          if (ones > 0 && ones < count) return;
        }
      };
      draw(m.production_side, r);
      draw(m.occurrence_side, nocc);
      break;
    }
    case Op::Chunk: {
      double v = rng.uniform();
      std::size_t i = 0;
      for (; i + 1 < domains.chunk_prob.size(); ++i) {
        if (v < domains.chunk_prob[i]) break;
        v -= domains.chunk_prob[i];
      }
      m.chunk.assign(domains.chunk[i].begin(), domains.chunk[i].end());
      break;
    }
    case Op::Insert:
      m.a = domains.insert[uniform_index(rng, domains.insert.size())];
      break;
  }
  return m;
}

double log_move_prob(const InductionGrammar& grammar, const Domains& domains, const Move& move) {
  const double n = static_cast<double>(domains.size(move.op));
  if (n == 0) return kNegInf;
  switch (move.op) {
    case Op::Merge:
      return -std::log(n);  // Eq. 18
    case Op::Split:         // Eq. 17
      return -std::log(n) +
             log_split_assignment(grammar.rules[move.a].size(), occurrences(grammar, move.a));
    case Op::Chunk: {  // Eq. 19 (uniform q_chunk) or the maximal-repeat proposal
      const std::size_t i = domains.find_chunk(move.chunk);
      return i == SIZE_MAX ? kNegInf : std::log(domains.chunk_prob[i]);
    }
    case Op::Insert:
      return -std::log(n);  // Eq. 20
  }
  return kNegInf;
}

double exact_log_move_prob(const InductionGrammar& grammar, const Domains& domains, Op op,
                           std::uint64_t target_hash, std::uint32_t split_hint,
                           std::size_t max_split_bits) {
  double total = kNegInf;
  const double n = static_cast<double>(domains.size(op));
  if (n == 0) return kNegInf;
  auto hits = [&](const InductionGrammar& g) {
    return is_valid(g, SIZE_MAX) && canonicalize(g).hash == target_hash;
  };
  switch (op) {
    case Op::Merge:
      for (const auto& [j, k] : domains.merge)
        if (hits(apply_merge(grammar, j, k))) total = log_add(total, -std::log(n));
      break;
    case Op::Insert:
      for (std::uint32_t a : domains.insert)
        if (hits(apply_insert(grammar, a))) total = log_add(total, -std::log(n));
      break;
    case Op::Chunk:
      for (std::size_t i = 0; i < domains.chunk.size(); ++i)
        if (hits(apply_chunk(grammar, domains.chunk[i])))
          total = log_add(total, std::log(domains.chunk_prob[i]));
      break;
    case Op::Split:
      for (std::uint32_t a : domains.split) {
        const std::size_t r = grammar.rules[a].size(), nocc = occurrences(grammar, a);
        if (r + nocc > max_split_bits) {
          if (a == split_hint) total = log_add(total, -std::log(n) + log_split_assignment(r, nocc));
          continue;
        }
        const double each = -std::log(n) - std::log(std::exp2(static_cast<double>(r)) - 2.0) -
                            std::log(std::exp2(static_cast<double>(nocc)) - 2.0);
        std::vector<char> ps(r), os(nocc);
        for (std::uint64_t pm = 1; pm + 1 < (std::uint64_t{1} << r); ++pm) {
          for (std::size_t i = 0; i < r; ++i) ps[i] = static_cast<char>((pm >> i) & 1);
          for (std::uint64_t om = 1; om + 1 < (std::uint64_t{1} << nocc); ++om) {
            for (std::size_t i = 0; i < nocc; ++i) os[i] = static_cast<char>((om >> i) & 1);
            const InductionGrammar g = apply_split(grammar, a, ps, os);
            if (hits(g)) total = log_add(total, each);
          }
        }
      }
      break;
  }
  return total;
}

}  // namespace mpg::induce
