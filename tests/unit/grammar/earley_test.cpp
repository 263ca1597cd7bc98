// SPDX-License-Identifier: Apache-2.0
// Unit tests of the probabilistic Earley parser (grammar/earley.hpp): exact probabilities, parse
// counts, Viterbi trees, unit cycles, left recursion, long sequences and inconsistent grammars.
#include <catch2/catch.hpp>
#include <cmath>

#include "grammar/chart.hpp"
#include "grammar/earley.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;
using test::build;
using test::compile_ok;
using test::seq;

namespace {

// ln C_k, the k-th Catalan number.
double log_catalan(int k) {
  return std::lgamma(2.0 * k + 1) - std::lgamma(k + 1.0) - std::lgamma(k + 2.0);
}

// C_k by the convolution C_k = Σ C_i C_{k−1−i}: every term is at most C_k, exact up to C_35.
std::uint64_t catalan(int k) {
  std::vector<std::uint64_t> c(static_cast<std::size_t>(k) + 1, 0);
  c[0] = 1;
  for (int m = 1; m <= k; ++m)
    for (int i = 0; i < m; ++i)
      c[static_cast<std::size_t>(m)] +=
          c[static_cast<std::size_t>(i)] * c[static_cast<std::size_t>(m - 1 - i)];
  return c[static_cast<std::size_t>(k)];
}

}  // namespace

TEST_CASE("Table 1: P(a a b b) = 0.3 * 0.7", "[earley]") {
  auto b = build(
      "START -> A : 1.0\n"
      "A -> a b : 0.7 | a A b : 0.3\n");
  const CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  const ParseResult r = parse(g, seq(b.symbols, "a a b b"), ws, {.tree = true});
  REQUIRE(r.ok);
  CHECK(std::exp(r.log_prob) == Approx(0.21).epsilon(1e-12));
  CHECK(std::exp(r.viterbi_log_prob) == Approx(0.21).epsilon(1e-12));
  CHECK(r.parse_count == 1);
  REQUIRE(r.tree);
  // START → A → a A b, A → a b: 7 nodes with START as root spanning all four terminals.
  const ParseTree& t = *r.tree;
  REQUIRE(t.nodes.size() == 7);
  CHECK(b.symbols.name(t.nodes[0].symbol) == "START");
  CHECK(t.nodes[0].begin == 0);
  CHECK(t.nodes[0].end == 4);
  CHECK(format_tree(g, t) ==
        "START -> A  (1)\n"
        "  A -> a A b  (0.3)\n"
        "    a\n"
        "    A -> a b  (0.7)\n"
        "      a\n"
        "      b\n"
        "    b\n");

  // a^n b^n for several n, and sequences outside the language.
  for (int n = 1; n <= 12; ++n) {
    Sequence s = test::repeat(b.symbols, "a", n);
    Sequence bs = test::repeat(b.symbols, "b", n);
    s.insert(s.end(), bs.begin(), bs.end());
    const ParseResult rn = parse(g, s, ws);
    REQUIRE(rn.ok);
    CHECK(rn.log_prob == Approx((n - 1) * std::log(0.3) + std::log(0.7)).epsilon(1e-12));
  }
  const ParseResult bad = parse(g, seq(b.symbols, "a a b a"), ws);
  CHECK_FALSE(bad.ok);
  CHECK(bad.fail_position == 3);
  const ParseResult short_one = parse(g, seq(b.symbols, "a a b"), ws);
  CHECK_FALSE(short_one.ok);
  CHECK(short_one.fail_position == 3);
  const ParseResult unknown = parse(g, seq(b.symbols, "a zzz"), ws);
  CHECK_FALSE(unknown.ok);
  CHECK(unknown.fail_position == 1);
  CHECK_FALSE(parse(g, Sequence{}, ws).ok);
}

TEST_CASE("S -> S S | a: parse counts are the Catalan numbers", "[earley]") {
  auto b = build("S -> S S : 0.4 | a : 0.6\n");
  const CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  for (int n = 1; n <= 36; ++n) {
    const ParseResult r = parse(g, test::repeat(b.symbols, "a", n), ws);
    REQUIRE(r.ok);
    CHECK(r.parse_count == catalan(n - 1));
    const double expected = log_catalan(n - 1) + (n - 1) * std::log(0.4) + n * std::log(0.6);
    CHECK(r.log_prob == Approx(expected).epsilon(1e-11));
    CHECK(r.viterbi_log_prob == Approx((n - 1) * std::log(0.4) + n * std::log(0.6)).epsilon(1e-12));
  }
  // C_37 > 2^64: saturates.
  CHECK(parse(g, test::repeat(b.symbols, "a", 38), ws).parse_count == UINT64_MAX);
  // Many origins per position: the scaling must still give the exact total.
  const int n = 300;
  const ParseResult r = parse(g, test::repeat(b.symbols, "a", n), ws);
  REQUIRE(r.ok);
  CHECK(r.log_prob ==
        Approx(log_catalan(n - 1) + (n - 1) * std::log(0.4) + n * std::log(0.6)).epsilon(1e-10));
  CHECK(r.parse_count == UINT64_MAX);
}

TEST_CASE("a unit cycle has its closed form", "[earley]") {
  // A ⇒ B ⇒ A … : P_A(a) = 0.5 / (1 − 0.5·0.4), P_A(b) = 0.5·0.6 / (1 − 0.5·0.4).
  auto b = build(
      "S -> A : 1.0\n"
      "A -> B : 0.5 | a : 0.5\n"
      "B -> A : 0.4 | b : 0.6\n");
  const CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  const ParseResult ra = parse(g, seq(b.symbols, "a"), ws, {.tree = true});
  REQUIRE(ra.ok);
  CHECK(std::exp(ra.log_prob) == Approx(0.5 / 0.8).epsilon(1e-12));
  CHECK(std::exp(ra.viterbi_log_prob) == Approx(0.5).epsilon(1e-12));
  CHECK(ra.parse_count == UINT64_MAX);  // infinitely many trees
  const ParseResult rb = parse(g, seq(b.symbols, "b"), ws, {.tree = true});
  REQUIRE(rb.ok);
  CHECK(std::exp(rb.log_prob) == Approx(0.3 / 0.8).epsilon(1e-12));
  CHECK(std::exp(rb.viterbi_log_prob) == Approx(0.3).epsilon(1e-12));
  REQUIRE(rb.tree);
  CHECK(format_tree(g, *rb.tree) ==
        "S -> A  (1)\n"
        "  A -> B  (0.5)\n"
        "    B -> b  (0.6)\n"
        "      b\n");
  CHECK_FALSE(parse(g, seq(b.symbols, "a b"), ws).ok);

  // The cycle inside a longer derivation: L → X L | X, X → Y | c, Y → X | d.
  auto c = build(
      "L -> X L : 0.5 | X : 0.5\n"
      "X -> Y : 0.3 | c : 0.7\n"
      "Y -> X : 0.2 | d : 0.8\n");
  const CompiledGrammar gc = compile_ok(c);
  const double px_c = 0.7 / (1 - 0.3 * 0.2), px_d = 0.3 * 0.8 / (1 - 0.3 * 0.2);
  const ParseResult r = parse(gc, seq(c.symbols, "c d d c"), ws);
  REQUIRE(r.ok);
  CHECK(r.log_prob == Approx(std::log(0.5 * 0.5 * 0.5 * 0.5 * px_c * px_d * px_d * px_c)));
}

TEST_CASE("acyclic unit chains are counted and summed", "[earley]") {
  // S ⇒ A ⇒ C, S ⇒ B ⇒ C, S ⇒ B ⇒ A ⇒ C: three unit chains to C, two to D through B.
  auto b = build(
      "S -> A : 0.5 | B : 0.3 | x : 0.2\n"
      "A -> C : 0.6 | a : 0.4\n"
      "B -> C : 0.1 | A : 0.7 | D : 0.2\n"
      "C -> c : 1.0\n"
      "D -> C : 0.5 | d : 0.5\n");
  const CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  const ParseResult r = parse(g, seq(b.symbols, "c"), ws, {.tree = true});
  REQUIRE(r.ok);
  CHECK(r.parse_count == 4);  // S-A-C, S-B-C, S-B-A-C, S-B-D-C
  const double p = 0.5 * 0.6 + 0.3 * (0.1 + 0.7 * 0.6 + 0.2 * 0.5);
  CHECK(std::exp(r.log_prob) == Approx(p).epsilon(1e-12));
  CHECK(std::exp(r.viterbi_log_prob) == Approx(0.3).epsilon(1e-12));
  REQUIRE(r.tree);
  CHECK(format_tree(g, *r.tree) ==
        "S -> A  (0.5)\n"
        "  A -> C  (0.6)\n"
        "    C -> c  (1)\n"
        "      c\n");
  CHECK(parse(g, seq(b.symbols, "a"), ws).parse_count == 2);  // S-A-a, S-B-A-a
}

TEST_CASE("left recursion", "[earley]") {
  auto b = build(
      "S -> S a : 0.4 | T : 0.6\n"
      "T -> T b : 0.25 | c : 0.75\n");
  const CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  const ParseResult r = parse(g, seq(b.symbols, "c b b a a a"), ws, {.tree = true});
  REQUIRE(r.ok);
  const double p = std::pow(0.4, 3) * 0.6 * std::pow(0.25, 2) * 0.75;
  CHECK(std::exp(r.log_prob) == Approx(p).epsilon(1e-12));
  CHECK(r.parse_count == 1);
  REQUIRE(r.tree);
  CHECK(r.tree->nodes.size() == 13);
  CHECK_FALSE(parse(g, seq(b.symbols, "c a b"), ws).ok);
  CHECK(parse(g, seq(b.symbols, "c a b"), ws).fail_position == 2);
}

TEST_CASE("100,000 terminals neither underflow nor overflow", "[earley][long]") {
  ParseWorkspace ws;
  SECTION("a^n b^n") {
    auto b = build(
        "START -> A : 1.0\n"
        "A -> a b : 0.7 | a A b : 0.3\n");
    const CompiledGrammar g = compile_ok(b);
    const int n = 50000;
    Sequence s = test::repeat(b.symbols, "a", n);
    Sequence bs = test::repeat(b.symbols, "b", n);
    s.insert(s.end(), bs.begin(), bs.end());
    const ParseResult r = parse(g, s, ws, {.tree = true});
    REQUIRE(r.ok);
    CHECK(std::isfinite(r.log_prob));
    CHECK(r.log_prob == Approx((n - 1) * std::log(0.3) + std::log(0.7)).epsilon(1e-10));
    CHECK(r.viterbi_log_prob == Approx(r.log_prob).epsilon(1e-10));
    REQUIRE(r.tree);
    CHECK(r.tree->nodes.size() == 1 + n + 2 * std::size_t{n});
  }
  SECTION("left-recursive turns with units") {
    auto b = build(
        "START -> TURNS : 1.0\n"
        "TURNS -> TURNS TURN : 0.9 | TURN : 0.1\n"
        "TURN -> BOARD : 0.5 | SCREW : 0.5\n"
        "BOARD -> take_board close_board give_board open_board home : 1.0\n"
        "SCREW -> take_screw close_screw give_screw open_screw home : 1.0\n");
    const CompiledGrammar g = compile_ok(b);
    Sequence s;
    const int turns = 20000;
    const Sequence board = seq(b.symbols, "take_board close_board give_board open_board home");
    const Sequence screw = seq(b.symbols, "take_screw close_screw give_screw open_screw home");
    for (int k = 0; k < turns; ++k) {
      const Sequence& t = (k % 3 == 0) ? screw : board;
      s.insert(s.end(), t.begin(), t.end());
    }
    const ParseResult r = parse(g, s, ws);
    REQUIRE(r.ok);
    const double expected = (turns - 1) * std::log(0.9) + std::log(0.1) + turns * std::log(0.5);
    CHECK(r.log_prob == Approx(expected).epsilon(1e-10));
    CHECK(r.parse_count == 1);
  }
}

TEST_CASE("inconsistent grammars are reported, never NaN", "[earley]") {
  SECTION("a unit cycle with probability 1") {
    auto b = build(
        "S -> A : 0.5 | a : 0.5\n"
        "A -> B : 1.0\n"
        "B -> A : 1.0\n");
    auto g = CompiledGrammar::compile(b.symbols, b.grammar);
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error(), Catch::Contains("inconsistent grammar"));
    CHECK_THAT(g.error(), Catch::Contains("unit-production"));
    CHECK_THAT(g.error(), Catch::Contains("A, B"));
  }
  SECTION("left recursion with probability 1") {
    auto b = build("S -> S a : 1.0\n");
    auto g = CompiledGrammar::compile(b.symbols, b.grammar);
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error(), Catch::Contains("inconsistent grammar"));
    CHECK_THAT(g.error(), Catch::Contains("left-corner"));
  }
  SECTION("unnormalized mass above 1 does not converge") {
    auto b = build(
        "S -> A : 0.5 | a : 0.5\n"
        "A -> B : 0.9 | b : 0.1\n"
        "B -> A : 0.7 | A : 0.7\n");
    auto g = CompiledGrammar::compile(b.symbols, b.grammar);
    REQUIRE_FALSE(g);
    CHECK_THAT(g.error(), Catch::Contains("inconsistent grammar"));
  }
  SECTION("set_log_probs keeps the old probabilities on failure") {
    auto b = build(
        "S -> A : 0.5 | a : 0.5\n"
        "A -> S : 0.5 | b : 0.5\n");
    auto g = CompiledGrammar::compile(b.symbols, b.grammar);
    REQUIRE(g);
    const std::vector<double> bad = {0.0, -1000.0, 0.0, -1000.0};
    CHECK_FALSE(g->set_log_probs(bad));
    ParseWorkspace ws;
    const ParseResult r = parse(*g, seq(b.symbols, "b"), ws);
    REQUIRE(r.ok);
    CHECK(std::exp(r.log_prob) == Approx(0.25 / 0.75));
  }
}

TEST_CASE("a chart that would outgrow the memory budget stops cleanly", "[earley][budget]") {
  auto b = build("START -> L : 1.0\nL -> a L : 0.6 | a : 0.4\n");
  const CompiledGrammar g = compile_ok(b);
  const Sequence s = test::repeat(b.symbols, "a", 10000);
  ParseWorkspace ws, plain;
  plain.set_leo(false);  // quadratic on right recursion: about 350 MiB at 10,000 terminals
  const std::size_t saved = memory_budget();
  REQUIRE(parse(g, s, ws).ok);
  // The estimate is a lower bound of what a parse holds.
  CHECK(ws.memory_bytes() >= chart_bytes_estimate(g.nonterminal_count(), g.code_count(), s.size()));
  set_memory_budget(std::size_t{32} << 20);
  const ParseResult over = parse(g, s, plain);
  CHECK(over.over_budget);
  CHECK_FALSE(over.ok);
  CHECK(plain.memory_bytes() < (std::size_t{1} << 20));  // the chart was freed
  std::vector<double> counts(g.production_count(), 0.0);
  CHECK(expected_counts(g, s, plain, 1.0, counts).over_budget);
  CHECK(counts == std::vector<double>(g.production_count(), 0.0));
  // Leo's linear chart fits the same budget; the workspace that stopped parses again.
  CHECK(parse(g, s, ws).ok);
  CHECK(parse(g, seq(b.symbols, "a a a"), plain).ok);
  // Tables alone over the budget: refused before they are allocated.
  set_memory_budget(1000);
  CHECK(parse(g, s, ws).over_budget);
  set_memory_budget(saved);
  CHECK(parse(g, s, ws).ok);
}

TEST_CASE("the chart's arrays own whole cache lines", "[earley][threads]") {
  // Two threads' charts must share no 64-byte line: each array starts at a line boundary and
  // its allocation is a whole number of lines, so the next allocation starts on a new line.
  for (std::size_t count : {1U, 3U, 15U, 16U, 17U, 1000U}) {
    grammar::detail::ChartArray<std::uint32_t> a(count), b(count);
    CHECK(reinterpret_cast<std::uintptr_t>(a.data()) % 64 == 0);
    CHECK(reinterpret_cast<std::uintptr_t>(b.data()) % 64 == 0);
    const auto lo = std::min(reinterpret_cast<std::uintptr_t>(a.data()),
                             reinterpret_cast<std::uintptr_t>(b.data()));
    const auto hi = std::max(reinterpret_cast<std::uintptr_t>(a.data()),
                             reinterpret_cast<std::uintptr_t>(b.data()));
    CHECK(hi - lo >= (count * sizeof(std::uint32_t) + 63) / 64 * 64);
  }
  // The rounding itself: whole lines, and no more than one line past the elements.
  using Words = grammar::detail::CacheLineAllocator<std::uint32_t>;
  CHECK(Words::bytes_for(1) == 64);
  CHECK(Words::bytes_for(16) == 64);
  CHECK(Words::bytes_for(17) == 128);
  CHECK(grammar::detail::CacheLineAllocator<double>::bytes_for(1000) == 8000);  // 125 lines
  CHECK(grammar::detail::CacheLineAllocator<double>::bytes_for(1001) == 8064);
  grammar::detail::CacheLineAllocator<double> allocator;
  CHECK_THROWS_AS(allocator.allocate(SIZE_MAX / 4), std::bad_array_new_length);
  CHECK(alignof(grammar::detail::Chart) == 64);
}
