// SPDX-License-Identifier: Apache-2.0
// Unit tests of the inducer's operators (grammar/operators.hpp): every domain Ω_op, every apply,
// canonical hashing, and move probabilities checked against explicit enumeration.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;
using induce_test::parse;

namespace {

const std::vector<std::string> kAbc = {"a", "b", "c", "d", "x", "y"};

std::uint64_t h(const InductionGrammar& g) {
  return canonicalize(g).hash;
}

Domains domains_of(const InductionGrammar& g) {
  return compute_domains(g, ConnectivityRelation::everything(kAbc.size()),
                         ProposalOptions{OpWeights{}, ChunkProposal::Uniform, 0.1}, {});
}

}  // namespace

TEST_CASE("canonical form ignores non-terminal numbering and production order", "[canonical]") {
  const auto g1 = parse("START -> A x | B y ; A -> a b | c ; B -> d", kAbc);
  const auto g2 = parse("START -> B y | A x ; B -> d ; A -> c | a b", kAbc);
  const auto g3 = parse("START -> A x | B y ; A -> a b | d ; B -> c", kAbc);
  CHECK(h(g1) == h(g2));
  CHECK(canonicalize(g1).grammar == canonicalize(g2).grammar);
  CHECK(h(g1) != h(g3));
  CHECK(canonicalize(canonicalize(g1).grammar).grammar == canonicalize(g1).grammar);
}

TEST_CASE("split domain: at least two productions and two occurrences, never START", "[domain]") {
  auto d = domains_of(parse("START -> A x | A y ; A -> a | b", kAbc));
  CHECK(d.split == std::vector<std::uint32_t>{1});
  d = domains_of(parse("START -> A x ; A -> a | b", kAbc));
  CHECK(d.split.empty());
  d = domains_of(parse("START -> A x | A y ; A -> a", kAbc));
  CHECK(d.split.empty());
  d = domains_of(parse("START -> a | b", kAbc));
  CHECK(d.split.empty());
}

TEST_CASE("insert domain: one production of length >= 2, never START, never a unit", "[domain]") {
  auto d = domains_of(parse("START -> A ; A -> B ; B -> a b", kAbc));
  CHECK(d.insert == std::vector<std::uint32_t>{2});
  d = domains_of(parse("START -> A | B ; A -> a b ; B -> c d | a", kAbc));
  CHECK(d.insert == std::vector<std::uint32_t>{1});
}

TEST_CASE("chunk domain: distinct subsequences of length >= 2", "[domain]") {
  auto d = domains_of(parse("START -> A | B ; A -> a b c ; B -> a b", kAbc));
  // "a b", "b c"; the whole sole productions "a b c" and "a b" are only wrappers of A and B,
  // but "a b" still enters through A.
  REQUIRE(d.chunk.size() == 2);
  CHECK(d.find_chunk(Rhs{0, 1}) != SIZE_MAX);
  CHECK(d.find_chunk(Rhs{1, 2}) != SIZE_MAX);
  d = domains_of(parse("START -> a b a b | c", kAbc));
  // a b, b a, a b a, b a b, a b a b (START has two productions, so its whole one counts).
  CHECK(d.chunk.size() == 5);
}

TEST_CASE("merge domain follows the first/last Con sets of Sec. 7.2.2", "[domain]") {
  // Everything connectible: every pair of non-START non-terminals.
  auto d = domains_of(parse("START -> A | B | C ; A -> a ; B -> b ; C -> c", kAbc));
  CHECK(d.merge.size() == 3);
  // a, b, c, d in category 0 (hand: x, y in category 1). Con←(a) = {c}, Con←(b) = {c, d}.
  ConnectivityRelation rel;
  rel.alphabet_size = kAbc.size();
  rel.category_names = {"arm", "hand"};
  rel.categories = {{0}, {0}, {0}, {0}, {1}, {1}};
  rel.connectible.assign(6, std::vector<char>(6, 1));
  rel.connectible[3][0] = 0;  // d ↛ a
  const auto g = parse("START -> A c | B c | E c ; A -> a ; B -> b ; E -> x a", kAbc);
  const Domains dd = compute_domains(g, rel, ProposalOptions{}, {});
  // A and E share first_arm = {a} (x is a hand primitive and skipped), but E is not transparent
  // for the hand and A is; B differs from both in Con←.
  CHECK(dd.merge.empty());
  const auto g2 = parse("START -> A c | B c | E c ; A -> a ; B -> b ; E -> a x", kAbc);
  rel.connectible[3][0] = 1;
  const Domains d2 = compute_domains(g2, rel, ProposalOptions{}, {});
  // Now Con←(a) = Con←(b): A ~ B; E has a hand primitive, A and B do not.
  CHECK(d2.merge == std::vector<std::pair<std::uint32_t, std::uint32_t>>{{1, 2}});
  const BoundarySets b = boundary_sets(g2, rel);
  CHECK(b.transparent[3][0] == 0);
  CHECK(b.transparent[3][1] == 0);
  CHECK(b.transparent[1][1] == 1);
  CHECK(b.first[3][0][0] == 1u);        // first_arm(E) = {a}
  CHECK(b.last[3][0][0] == 1u);         // last_arm(E) = {a}, x skipped
  CHECK(b.last[3][1][0] == (1u << 4));  // last_hand(E) = {x}
}

TEST_CASE("merge unites productions and keeps duplicates; split undoes it", "[apply]") {
  const auto g = parse("START -> A | B ; A -> a ; B -> a | b", kAbc);
  const auto m = apply_merge(g, 1, 2);
  CHECK(canonicalize(m).grammar ==
        canonicalize(parse("START -> M | M ; M -> a | a | b", kAbc)).grammar);
  CHECK(dedup(m).grammar.production_count() == 3);  // START -> M ; M -> a | b
  const std::vector<char> ps = {0, 1, 1}, os = {0, 1};
  CHECK(h(apply_split(m, 1, ps, os)) == h(g));
}

TEST_CASE("chunk replaces every occurrence; insert undoes it", "[apply]") {
  const auto g = parse("START -> A | a b c ; A -> a b x a b", kAbc);
  const auto c = apply_chunk(g, Rhs{0, 1});
  CHECK(h(c) == h(parse("START -> A | C c ; A -> C x C ; C -> a b", kAbc)));
  CHECK(h(apply_insert(c, 2)) == h(g));
  // Non-overlapping, left to right.
  const auto g2 = parse("START -> a a a | b", kAbc);
  CHECK(h(apply_chunk(g2, Rhs{0, 0})) == h(parse("START -> C a | b ; C -> a a", kAbc)));
}

TEST_CASE("validity: reachability, productivity and unit cycles", "[apply]") {
  CHECK(is_valid(parse("START -> A ; A -> a", kAbc), kAbc.size()));
  CHECK_FALSE(is_valid(parse("START -> a ; A -> a", kAbc), kAbc.size()));
  CHECK_FALSE(is_valid(parse("START -> A ; A -> A x", kAbc), kAbc.size()));
  CHECK_FALSE(is_valid(parse("START -> A ; A -> B | a ; B -> A | b", kAbc), kAbc.size()));
  CHECK(is_valid(parse("START -> A ; A -> B x | a ; B -> A | b", kAbc), kAbc.size()));
}

TEST_CASE("Eq. 16 and Eq. 17 by formula", "[probability]") {
  Domains d;
  d.split = {1};
  d.chunk = {Rhs{0, 1}};
  d.chunk_prob = {1.0};
  OpWeights w;
  w.eta = {1.0, 1.0, 2.0, 2.0};
  CHECK(std::exp(log_op_prob(d, w, Op::Split)) == Approx(1.0 / 3.0));
  CHECK(std::exp(log_op_prob(d, w, Op::Chunk)) == Approx(2.0 / 3.0));
  CHECK(log_op_prob(d, w, Op::Merge) == -INFINITY);
  CHECK(std::exp(log_split_assignment(2, 2)) == Approx(2.0 / (2.0 * 2.0)));
  CHECK(std::exp(log_split_assignment(3, 4)) == Approx(2.0 / (6.0 * 14.0)));
  CHECK(log_split_assignment(80, 90) == Approx(std::log(2.0) - 170 * std::log(2.0)));
}

namespace {

// Every move of G with its probability, by brute force: p(op) × P(choice), grouped by the
// canonical hash of the result (invalid results under hash 0).
std::map<std::pair<int, std::uint64_t>, double> enumerate_moves(const InductionGrammar& g,
                                                                const Domains& d,
                                                                const OpWeights& w) {
  std::map<std::pair<int, std::uint64_t>, double> out;
  auto add = [&](Op op, const InductionGrammar& r, double p) {
    const std::uint64_t key = is_valid(r, SIZE_MAX) ? canonicalize(r).hash : 0;
    out[{static_cast<int>(op), key}] += std::exp(log_op_prob(d, w, op)) * p;
  };
  for (const auto& [j, k] : d.merge) add(Op::Merge, apply_merge(g, j, k), 1.0 / d.merge.size());
  for (std::uint32_t a : d.insert) add(Op::Insert, apply_insert(g, a), 1.0 / d.insert.size());
  for (std::size_t i = 0; i < d.chunk.size(); ++i)
    add(Op::Chunk, apply_chunk(g, d.chunk[i]), d.chunk_prob[i]);
  for (std::uint32_t a : d.split) {
    const std::size_t r = g.rules[a].size(), n = occurrences(g, a);
    const double each = 1.0 / d.split.size() / ((std::exp2(r) - 2) * (std::exp2(n) - 2));
    for (std::uint64_t pm = 1; pm + 1 < (1ull << r); ++pm)
      for (std::uint64_t om = 1; om + 1 < (1ull << n); ++om) {
        std::vector<char> ps(r), os(n);
        for (std::size_t i = 0; i < r; ++i) ps[i] = static_cast<char>((pm >> i) & 1);
        for (std::size_t i = 0; i < n; ++i) os[i] = static_cast<char>((om >> i) & 1);
        add(Op::Split, apply_split(g, a, ps, os), each);
      }
  }
  return out;
}

}  // namespace

TEST_CASE("exact move probabilities match enumeration, forward and reverse, on a tiny space",
          "[probability]") {
  const auto problem = induce_test::problem({"a", "b", "c"}, "a b x2 ; c b ; a b b");
  const ProposalOptions opts{OpWeights{}, ChunkProposal::Uniform, 0.1};
  // Breadth-first over every valid grammar reachable from Table 3's initial grammar.
  std::vector<CanonicalGrammar> states{canonicalize(initial_grammar(problem.corpus))};
  std::map<std::uint64_t, std::size_t> seen{{states[0].hash, 0}};
  std::size_t moves_checked = 0, reversible = 0;
  std::map<std::string, int> irreversible;
  for (std::size_t s = 0; s < states.size() && states.size() < 400; ++s) {
    const CanonicalGrammar cur = states[s];
    const Domains d = compute_domains(cur.grammar, problem.relation, opts, {});
    const auto table = enumerate_moves(cur.grammar, d, opts.weights);
    double total = 0.0;
    for (const auto& [key, p] : table) total += p;
    CHECK(total == Approx(1.0));
    for (const auto& [key, p] : table) {
      if (key.second == 0) continue;
      const Op op = static_cast<Op>(key.first);
      const double exact =
          log_op_prob(d, opts.weights, op) + exact_log_move_prob(cur.grammar, d, op, key.second);
      CHECK(std::exp(exact) == Approx(p));
      ++moves_checked;
      // The reverse move from G' by enumeration there.
      InductionGrammar target;
      // Recover G' itself: apply the first choice that gives it.
      bool found = false;
      const auto target_hash = key.second;  // a structured binding: clang 14 cannot capture it
      auto try_one = [&](const InductionGrammar& r) {
        if (!found && is_valid(r, SIZE_MAX) && canonicalize(r).hash == target_hash) {
          target = canonicalize(r).grammar;
          found = true;
        }
      };
      for (const auto& [j, k] : d.merge)
        if (op == Op::Merge) try_one(apply_merge(cur.grammar, j, k));
      for (std::uint32_t a : d.insert)
        if (op == Op::Insert) try_one(apply_insert(cur.grammar, a));
      for (std::size_t i = 0; i < d.chunk.size(); ++i)
        if (op == Op::Chunk) try_one(apply_chunk(cur.grammar, d.chunk[i]));
      if (op == Op::Split) {
        Rng rng(7);
        for (int t = 0; t < 2000 && !found; ++t) {
          const Move m = sample_move(
              cur.grammar, d, ProposalOptions{OpWeights{{0, 1, 0, 0}}, ChunkProposal::Uniform, 0.1},
              rng);
          try_one(apply_move(cur.grammar, m));
        }
      }
      REQUIRE(found);
      const Domains dr = compute_domains(target, problem.relation, opts, {});
      const auto back = enumerate_moves(target, dr, opts.weights);
      const auto it = back.find({static_cast<int>(complement(op)), cur.hash});
      const double rev = log_op_prob(dr, opts.weights, complement(op)) +
                         exact_log_move_prob(target, dr, complement(op), cur.hash);
      if (it == back.end()) {
        CHECK(rev == -INFINITY);
        ++irreversible[std::string(op_name(op))];
      } else {
        CHECK(std::exp(rev) == Approx(it->second));
        ++reversible;
      }
      if (!seen.count(key.second)) {
        seen[key.second] = states.size();
        states.push_back(CanonicalGrammar{target, key.second, {}});
      }
    }
  }
  CHECK(states.size() > 5);
  CHECK(moves_checked > 20);
  for (const auto& [op, n] : irreversible) WARN(op << " irreversible: " << n);
  // Merge, split and chunk can always be undone; an insert cannot when its production also occurs
  // elsewhere (the reverse chunk would replace that occurrence too).
  CHECK(irreversible.count("merge") == 0);
  CHECK(irreversible.count("split") == 0);
  CHECK(irreversible.count("chunk") == 0);
  CHECK(reversible + static_cast<std::size_t>(irreversible["insert"]) == moves_checked);
}

TEST_CASE("sampled moves follow the enumerated proposal distribution", "[probability]") {
  const auto g = parse("START -> A | B | C ; A -> a b ; B -> a c ; C -> a b c", {"a", "b", "c"});
  const ProposalOptions opts{OpWeights{}, ChunkProposal::Uniform, 0.1};
  const Domains d = compute_domains(g, ConnectivityRelation::everything(3), opts, {});
  const auto table = enumerate_moves(g, d, opts.weights);
  std::map<std::pair<int, std::uint64_t>, int> counts;
  Rng rng(42);
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Move m = sample_move(g, d, opts, rng);
    const InductionGrammar r = apply_move(g, m);
    ++counts[{static_cast<int>(m.op), is_valid(r, SIZE_MAX) ? canonicalize(r).hash : 0}];
  }
  double chi2 = 0.0;
  for (const auto& [key, p] : table) {
    const double e = p * n;
    const double o = counts.count(key) ? counts[key] : 0;
    chi2 += (o - e) * (o - e) / e;
  }
  for (const auto& [key, c] : counts) CHECK(table.count(key) == 1);
  // df = table.size() − 1 ≤ 40; the 0.999 quantile of χ²(40) is 73.4.
  CHECK(table.size() <= 41);
  CHECK(chi2 < 73.4);
}
