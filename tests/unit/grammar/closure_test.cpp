// SPDX-License-Identifier: Apache-2.0
// Unit tests of the sparse unit and left-corner closures of grammar/compiled_grammar.hpp
// (Stolcke 1995, Sec. 4.5, 4.7): against the dense formula R = Σₖ Pᵏ = (I − P)⁻¹ on random
// grammars with cycles, and on the inducer's initial grammar shape, a 1000-way unit fan.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;
using test::build;
using test::cat;
using test::compile_ok;

namespace {

using Matrix = std::vector<std::vector<double>>;

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A random grammar over N0..N{n-1}: each rule has unit productions (self-loops included),
// left-corner productions `Nk x`, and a terminal production with at least a fifth of the mass,
// so every row of P_U and P_L sums to at most 0.8 and both closures converge.
std::string random_grammar(Rng& rng, int n) {
  std::string spec;
  for (int a = 0; a < n; ++a) {
    std::vector<std::string> rhs;
    std::vector<double> w;
    const int units = static_cast<int>(rng.uniform() * 3);
    const int corners = static_cast<int>(rng.uniform() * 3);
    for (int k = 0; k < units + corners; ++k) {
      const int b = static_cast<int>(rng.uniform() * n);
      rhs.push_back(cat("N", std::to_string(b), k < units ? "" : " x"));
      w.push_back(0.05 + rng.uniform());
    }
    double total = 0;
    for (double x : w) total += x;
    const double terminal = 0.2 + 0.3 * rng.uniform();
    spec += cat("N", std::to_string(a), " ->");
    for (std::size_t k = 0; k < rhs.size(); ++k)
      spec += cat(" ", rhs[k], " : ", fmt((1 - terminal) * w[k] / total), " |");
    spec += cat(" t : ", fmt(rhs.empty() ? 1.0 : terminal), "\n");
  }
  return spec;
}

// The dense reference closures of one relation over the codes 0..n-1.
struct Dense {
  Matrix value, viterbi;
  std::vector<std::vector<std::uint64_t>> chains;
  std::vector<std::vector<bool>> reach;
};

Dense dense_closure(const CompiledGrammar& g, bool unit_only) {
  const std::uint32_t n = g.nonterminal_count();
  Matrix p(n, std::vector<double>(n, 0.0)), best(n, std::vector<double>(n, -INFINITY));
  std::vector<std::vector<std::uint64_t>> mult(n, std::vector<std::uint64_t>(n, 0));
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t q : g.productions_of(a)) {
      const std::uint32_t b = g.rhs(q)[0];
      if (!g.is_nonterminal(b) || (unit_only && !g.is_unit(q))) continue;
      p[a][b] += g.prob(q);
      best[a][b] = std::max(best[a][b], g.log_prob(q));
      ++mult[a][b];
    }
  Dense d;
  // R = Σₖ Pᵏ, summed until the terms vanish (row sums ≤ 0.8).
  d.value.assign(n, std::vector<double>(n, 0.0));
  Matrix term(n, std::vector<double>(n, 0.0));
  for (std::uint32_t a = 0; a < n; ++a) term[a][a] = 1.0;
  for (int k = 0; k < 400; ++k) {
    Matrix next(n, std::vector<double>(n, 0.0));
    for (std::uint32_t a = 0; a < n; ++a)
      for (std::uint32_t b = 0; b < n; ++b) {
        d.value[a][b] += term[a][b];
        for (std::uint32_t c = 0; c < n; ++c) next[a][c] += term[a][b] * p[b][c];
      }
    term = std::move(next);
  }
  // Reachability, Viterbi (Bellman–Ford in log space) and chain counts Σ_{k<n} Mᵏ.
  d.reach.assign(n, std::vector<bool>(n, false));
  d.viterbi.assign(n, std::vector<double>(n, -INFINITY));
  for (std::uint32_t a = 0; a < n; ++a) {
    d.reach[a][a] = true;
    d.viterbi[a][a] = 0.0;
  }
  for (std::uint32_t round = 0; round < n; ++round)
    for (std::uint32_t a = 0; a < n; ++a)
      for (std::uint32_t c = 0; c < n; ++c)
        for (std::uint32_t b = 0; b < n; ++b)
          if (d.reach[a][c] && mult[c][b]) {
            d.reach[a][b] = true;
            if (a != b) d.viterbi[a][b] = std::max(d.viterbi[a][b], d.viterbi[a][c] + best[c][b]);
          }
  std::vector<bool> cyclic(n, false);
  for (std::uint32_t v = 0; v < n; ++v)
    for (std::uint32_t w = 0; w < n; ++w)
      if (mult[v][w] && d.reach[w][v]) cyclic[v] = true;
  d.chains.assign(n, std::vector<std::uint64_t>(n, 0));
  std::vector<std::vector<std::uint64_t>> power(n, std::vector<std::uint64_t>(n, 0));
  for (std::uint32_t a = 0; a < n; ++a) power[a][a] = 1;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::vector<std::vector<std::uint64_t>> next(n, std::vector<std::uint64_t>(n, 0));
    for (std::uint32_t a = 0; a < n; ++a)
      for (std::uint32_t b = 0; b < n; ++b) {
        d.chains[a][b] += power[a][b];
        for (std::uint32_t c = 0; c < n; ++c) next[a][c] += power[a][b] * mult[b][c];
      }
    power = std::move(next);
  }
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = 0; b < n; ++b)
      for (std::uint32_t v = 0; v < n; ++v)
        if (cyclic[v] && d.reach[a][v] && d.reach[v][b]) d.chains[a][b] = UINT64_MAX;
  return d;
}

// One sparse row against the dense closure: the same support, the diagonal first, equal values.
void check_row(std::uint32_t a, std::span<const ClosureEntry> row, const Dense& d) {
  const auto n = static_cast<std::uint32_t>(d.value.size());
  REQUIRE_FALSE(row.empty());
  CHECK(row[0].other == a);
  std::vector<int> seen(n, 0);
  for (const ClosureEntry& e : row) {
    REQUIRE(e.other < n);
    ++seen[e.other];
    CHECK(d.reach[a][e.other]);
    CHECK(e.value == Approx(d.value[a][e.other]).epsilon(1e-12));
    CHECK(e.viterbi_log == Approx(d.viterbi[a][e.other]).epsilon(1e-12).margin(1e-12));
    CHECK(e.chains == d.chains[a][e.other]);
  }
  for (std::uint32_t b = 0; b < n; ++b) CHECK(seen[b] == (d.reach[a][b] ? 1 : 0));
}

// Every table of two compiled grammars, bit for bit: the closures' rows and columns, the
// left-corner bitsets, the productions per non-terminal and by first symbol.
void check_same_tables(const CompiledGrammar& x, const CompiledGrammar& y) {
  REQUIRE(x.nonterminal_count() == y.nonterminal_count());
  REQUIRE(x.production_count() == y.production_count());
  CHECK(x.log_probs() == y.log_probs());
  auto same = [](std::span<const ClosureEntry> u, std::span<const ClosureEntry> v) {
    REQUIRE(u.size() == v.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      CHECK(u[i].other == v[i].other);
      CHECK(u[i].value == v[i].value);
      CHECK(u[i].viterbi_log == v[i].viterbi_log);
      CHECK(u[i].chains == v[i].chains);
      CHECK(u[i].first_production == v[i].first_production);
    }
  };
  auto same_ids = [](std::span<const std::uint32_t> u, std::span<const std::uint32_t> v) {
    CHECK(std::vector<std::uint32_t>(u.begin(), u.end()) ==
          std::vector<std::uint32_t>(v.begin(), v.end()));
  };
  for (std::uint32_t a = 0; a < x.nonterminal_count(); ++a) {
    same(x.unit_row(a), y.unit_row(a));
    same(x.unit_column(a), y.unit_column(a));
    same(x.left_corner_row(a), y.left_corner_row(a));
    for (std::uint32_t w = 0; w < x.bitset_words(); ++w)
      CHECK(x.left_corner_bits(a)[w] == y.left_corner_bits(a)[w]);
    same_ids(x.productions_of(a), y.productions_of(a));
  }
  for (std::uint32_t c = 0; c < x.code_count(); ++c)
    same_ids(x.starting_with(c), y.starting_with(c));
}

// New ln ρ for a grammar of random_grammar(): per rule, the last (terminal) production keeps at
// least a fifth of the mass, so both closures still converge; with `drop`, the first production
// of every third rule gets ρ = 0 (a different set of productions with ρ > 0).
std::vector<double> random_log_probs(const CompiledGrammar& g, Rng& rng, bool drop) {
  std::vector<double> w(g.production_count());
  for (std::uint32_t p = 0; p < g.production_count(); ++p) w[p] = 0.05 + rng.uniform();
  std::vector<double> lp(g.production_count());
  for (std::uint32_t b = 0; b < g.production_count();) {
    std::uint32_t e = b + 1;
    while (e < g.production_count() && g.ref(e).rule == g.ref(b).rule) ++e;
    const double terminal = e - b == 1 ? 1.0 : 0.2 + 0.3 * rng.uniform();
    double total = 0.0;
    for (std::uint32_t p = b; p + 1 < e; ++p) total += w[p];
    for (std::uint32_t p = b; p + 1 < e; ++p) lp[p] = std::log((1 - terminal) * w[p] / total);
    lp[e - 1] = std::log(terminal);
    if (drop && e - b > 1 && g.ref(b).rule % 3 == 0) lp[b] = -INFINITY;
    b = e;
  }
  return lp;
}

}  // namespace

TEST_CASE("set_log_probs reuses the closures' structure: the bits of a full compile", "[closure]") {
  // The closures' arcs and components are kept while the productions with ρ > 0 stay the same,
  // and only their values are computed again; a full compile of the grammar with the same ρ
  // is the reference, table by table and bit for bit. Step 2 changes which productions have
  // ρ > 0 and step 3 changes them back: two full rebuilds between reuses.
  Rng rng(2026);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 7;
    const std::string spec = random_grammar(rng, n);
    INFO(spec);
    test::Built b = build(spec);
    CompiledGrammar g = compile_ok(b);
    for (int step = 0; step < 4; ++step) {
      const std::vector<double> lp = random_log_probs(g, rng, step == 2);
      REQUIRE(g.set_log_probs(lp));
      test::Built fresh = b;
      apply_log_probs(g, lp, fresh.grammar);
      check_same_tables(g, compile_ok(fresh));
    }
    // A copy starts without the kept structure and gives the same tables.
    CompiledGrammar copy = g;
    const std::vector<double> lp = random_log_probs(g, rng, false);
    REQUIRE(g.set_log_probs(lp));
    REQUIRE(copy.set_log_probs(lp));
    check_same_tables(g, copy);
  }
}

TEST_CASE("a singular set_log_probs on the kept structure leaves the grammar as it was",
          "[closure]") {
  // The same productions with ρ > 0, but the unit cycle S → S now carries probability 1.
  test::Built b = build("S -> S : 0.5 | A : 0.25 | a : 0.25\nA -> S a : 0.5 | a : 0.5\n");
  CompiledGrammar g = compile_ok(b);
  const std::vector<double> before = g.log_probs();
  const auto bad = g.set_log_probs(
      std::vector<double>{0.0, std::log(0.25), std::log(0.25), std::log(0.5), std::log(0.5)});
  REQUIRE_FALSE(bad);
  CHECK(bad.error().find("inconsistent grammar") != std::string::npos);
  CHECK(g.log_probs() == before);
  check_same_tables(g, compile_ok(b));
  // And the kept structure still serves the next change.
  const std::vector<double> lp{std::log(0.3), std::log(0.3), std::log(0.4), std::log(0.9),
                               std::log(0.1)};
  REQUIRE(g.set_log_probs(lp));
  test::Built fresh = b;
  apply_log_probs(g, lp, fresh.grammar);
  check_same_tables(g, compile_ok(fresh));
}

TEST_CASE("sparse closures equal the dense formula on random grammars with cycles", "[closure]") {
  Rng rng(1995);
  int cyclic_trials = 0;  // trials whose unit relation has a cycle
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 7;
    const std::string spec = random_grammar(rng, n);
    INFO(spec);
    const test::Built b = build(spec);
    const CompiledGrammar g = compile_ok(b);
    const Dense unit = dense_closure(g, true), lc = dense_closure(g, false);
    const std::uint32_t nnt = g.nonterminal_count();
    bool cyclic = false;
    for (std::uint32_t a = 0; a < nnt; ++a) cyclic = cyclic || unit.chains[a][a] == UINT64_MAX;
    cyclic_trials += cyclic ? 1 : 0;
    for (std::uint32_t a = 0; a < nnt; ++a) {
      check_row(a, g.unit_row(a), unit);
      check_row(a, g.left_corner_row(a), lc);
      for (std::uint32_t x = 0; x < nnt; ++x)
        CHECK(((g.left_corner_bits(a)[x / 64] >> (x % 64)) & 1U) == (lc.reach[a][x] ? 1U : 0U));
      // Columns are the transposed rows, the diagonal first.
      const auto col = g.unit_column(a);
      REQUIRE_FALSE(col.empty());
      CHECK(col[0].other == a);
      std::size_t support = 0;
      for (std::uint32_t x = 0; x < nnt; ++x) support += unit.reach[x][a] ? 1 : 0;
      CHECK(col.size() == support);
      for (const ClosureEntry& e : col) {
        CHECK(e.value == Approx(unit.value[e.other][a]).epsilon(1e-12));
        // The best chain e.other ⇒* a, followed production by production, has its score.
        double ln = 0.0;
        std::uint32_t x = e.other;
        for (int step = 0; x != a && step <= n; ++step) {
          std::uint32_t prod = kNone;
          for (const ClosureEntry& f : col)
            if (f.other == x) prod = f.first_production;
          REQUIRE(prod != kNone);
          REQUIRE(g.is_unit(prod));
          REQUIRE(g.lhs(prod) == x);
          ln += g.log_prob(prod);
          x = g.rhs(prod)[0];
        }
        CHECK(x == a);
        CHECK(ln == Approx(e.viterbi_log).epsilon(1e-12).margin(1e-12));
      }
    }
  }
  CHECK(cyclic_trials >= 10);
}

TEST_CASE("a 1000-way unit fan (the inducer's initial grammar) compiles and fits exactly",
          "[closure]") {
  // START → D_i with ρ_i ∝ i + 1, D_i → a<i/32> b<i%32>: one unit production per demonstration.
  const int n = 1000;
  const double total = n * (n + 1) / 2.0;
  std::string spec = "START ->";
  for (int i = 0; i < n; ++i)
    spec += cat(i ? " |" : "", " D", std::to_string(i), " : ", fmt((i + 1) / total));
  spec += "\n";
  auto words = [](int i) { return cat("a", std::to_string(i / 32), " b", std::to_string(i % 32)); };
  for (int i = 0; i < n; ++i) spec += cat("D", std::to_string(i), " -> ", words(i), " : 1\n");
  test::Built b = build(spec);
  CompiledGrammar g = compile_ok(b);
  REQUIRE(g.nonterminal_count() == n + 1);
  CHECK(g.unit_row(g.start()).size() == n + 1);
  CHECK(g.left_corner_row(g.start()).size() == n + 1);
  for (std::uint32_t d = 0; d < g.nonterminal_count(); ++d) {
    if (d == g.start()) continue;
    CHECK(g.unit_row(d).size() == 1);
    REQUIRE(g.unit_column(d).size() == 2);
    CHECK(g.unit_column(d)[1].other == g.start());
  }
  ParseWorkspace ws;
  for (int i : {0, 1, 517, 999}) {
    const ParseResult r = parse(g, test::seq(b.symbols, words(i)), ws, {.tree = true});
    REQUIRE(r.ok);
    CHECK(r.log_prob == Approx(std::log((i + 1) / total)).epsilon(1e-12));
    CHECK(r.viterbi_log_prob == Approx(r.log_prob).epsilon(1e-12));
    CHECK(r.parse_count == 1);
    REQUIRE(r.tree);
    CHECK(r.tree->nodes.size() == 4);  // START → D_i → a b
    CHECK(b.symbols.name(r.tree->nodes[1].symbol) == cat("D", std::to_string(i)));
  }
  // One EM step gives relative frequencies: demonstration i seen 1 + i % 3 times.
  Corpus corpus;
  double seen = 0;
  for (int i = 0; i < n; ++i) {
    corpus.add(test::seq(b.symbols, words(i)), 1 + static_cast<std::uint64_t>(i % 3));
    seen += 1 + i % 3;
  }
  auto em = reestimate(g, corpus, {.max_iterations = 1});
  REQUIRE(em);
  for (std::uint32_t p = 0; p < g.production_count(); ++p)
    if (g.lhs(p) == g.start())
      CHECK(std::exp(em->log_probs[p]) ==
            Approx((1 + g.ref(p).alternative % 3) / seen).epsilon(1e-12));
}
