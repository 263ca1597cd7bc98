// SPDX-License-Identifier: Apache-2.0
// Unit tests of Leo's right-recursion optimization (grammar/leo.cpp): right recursion against the
// left-recursive equivalent and closed forms at 1 to 100,000 terminals (probabilities, Viterbi
// trees, parse counts, expected counts, a linear chart), and random grammars parsed with and
// without Leo items (ParseWorkspace::set_leo), which must agree to 1e-12.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "grammar/chart.hpp"
#include "grammar/earley.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;
using test::build;
using test::cat;
using test::compile_ok;

namespace {

bool close_to(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

// A tree is a derivation of `s`: every inner node's children spell its production's right-hand
// side over contiguous spans, the leaves are `s`, and Σ ln ρ over its nodes is `viterbi`.
void check_tree(const CompiledGrammar& g, const Sequence& s, const ParseTree& t, double viterbi) {
  double log_prob = 0.0;
  std::vector<ir::SymbolId> leaves;
  std::vector<std::uint32_t> stack{0};
  bool shape_ok = t.nodes[0].begin == 0 && t.nodes[0].end == s.size();
  while (!stack.empty()) {
    const ParseTree::Node& nd = t.nodes[stack.back()];
    const auto kids = t.children(stack.back());
    stack.pop_back();
    if (nd.production == kNone) {
      leaves.push_back(nd.symbol);
      shape_ok = shape_ok && kids.empty() && nd.end == nd.begin + 1;
      continue;
    }
    log_prob += g.log_prob(nd.production);
    const auto rhs = g.rhs(nd.production);
    shape_ok =
        shape_ok && g.symbol_of(g.lhs(nd.production)) == nd.symbol && rhs.size() == kids.size();
    std::uint32_t pos = nd.begin;
    for (std::size_t k = 0; shape_ok && k < rhs.size(); ++k) {
      const ParseTree::Node& kid = t.nodes[kids[k]];
      shape_ok = kid.symbol == g.symbol_of(rhs[k]) && kid.begin == pos;
      pos = kid.end;
    }
    shape_ok = shape_ok && pos == nd.end;
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  CHECK(shape_ok);
  CHECK(leaves == s);
  CHECK(close_to(log_prob, viterbi, 1e-12));
}

std::string fmt17(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A random grammar over N0..N{k-1} and terminals a, b, c whose derivations end with
// probability 1: each rule has a terminal production of mass ≥ 0.3, right-recursive `t Nb` and
// `t t Nb` (which Leo items shorten), unit productions (cycles included), left-corner `Nb t`, and
// at most 0.1 of `Nb Nc` (ambiguity), so a node has fewer than one non-terminal child on average.
std::string random_leo_grammar(Rng& rng, int k) {
  const char* terminal[3] = {"a", "b", "c"};
  auto t = [&] { return std::string(terminal[rng.next() % 3]); };
  auto nt = [&] { return cat("N", std::to_string(rng.next() % static_cast<std::uint64_t>(k))); };
  std::string spec;
  for (int a = 0; a < k; ++a) {
    std::vector<std::string> rhs;
    std::vector<double> w;
    const int forms = 1 + static_cast<int>(rng.next() % 4);
    for (int f = 0; f < forms; ++f) {
      switch (rng.next() % 5) {
        case 0:
          rhs.push_back(cat(t(), " ", nt()));
          break;
        case 1:
          rhs.push_back(cat(t(), " ", t(), " ", nt()));
          break;
        case 2:
          rhs.push_back(nt());
          break;
        case 3:
          rhs.push_back(cat(nt(), " ", t()));
          break;
        default:
          rhs.push_back(cat(t(), " ", nt()));
          break;
      }
      w.push_back(0.05 + rng.uniform());
    }
    double total = 0;
    for (double x : w) total += x;
    const double binary = 0.1 * rng.uniform();
    const double stop = 0.3 + 0.3 * rng.uniform();
    spec += cat("N", std::to_string(a), " ->");
    for (std::size_t f = 0; f < rhs.size(); ++f)
      spec += cat(" ", rhs[f], " : ", fmt17((1 - stop - binary) * w[f] / total), " |");
    spec += cat(" ", nt(), " ", nt(), " : ", fmt17(binary), " |");
    spec += cat(" ", t(), " : ", fmt17(stop), "\n");
  }
  return spec;
}

}  // namespace

TEST_CASE("right recursion = left recursion = closed form, 1 to 100,000 terminals", "[leo]") {
  auto right = build("START -> L : 1.0\nL -> a L : 0.6 | a : 0.4\n");
  auto left = build("START -> L : 1.0\nL -> L a : 0.6 | a : 0.4\n");
  const CompiledGrammar gr = compile_ok(right), gl = compile_ok(left);
  ParseWorkspace ws, reference;
  reference.set_leo(false);
  for (std::size_t n : {1, 10, 1000, 100000}) {
    CAPTURE(n);
    const Sequence s = test::repeat(right.symbols, "a", n);
    const Sequence sl = test::repeat(left.symbols, "a", n);
    const double closed = static_cast<double>(n - 1) * std::log(0.6) + std::log(0.4);
    const double tol = n > 1000 ? 1e-10 : 1e-12;
    const ParseResult r = parse(gr, s, ws, {.tree = true});
    // Leo items keep the chart linear: a handful of items per position, not n.
    CHECK(ws.chart().items.size() <= 4 * n + 4);
    const ParseResult l = parse(gl, sl, ws, {.tree = true});
    REQUIRE(r.ok);
    REQUIRE(l.ok);
    CHECK(close_to(r.log_prob, closed, tol));
    CHECK(close_to(l.log_prob, closed, tol));
    CHECK(close_to(r.viterbi_log_prob, closed, tol));
    CHECK(r.parse_count == 1);
    REQUIRE(r.tree);
    CHECK(r.tree->nodes.size() == 2 * n + 1);  // START, n × L, n × a
    check_tree(gr, s, *r.tree, r.viterbi_log_prob);
    // Expected counts: L → a L is used n − 1 times, L → a and START → L once.
    std::vector<double> cr(gr.production_count()), cl(gl.production_count());
    REQUIRE(expected_counts(gr, s, ws, 1.0, cr).ok);
    REQUIRE(expected_counts(gl, sl, ws, 1.0, cl).ok);
    for (const auto* c : {&cr, &cl}) {
      CHECK(close_to((*c)[0], 1.0, tol));
      CHECK(close_to((*c)[1], static_cast<double>(n - 1), tol));
      CHECK(close_to((*c)[2], 1.0, tol));
    }
    if (n <= 1000) {  // the reference parser is quadratic here
      const ParseResult ref = parse(gr, s, reference, {.tree = true});
      CHECK((n < 10 || ws.chart().items.size() < reference.chart().items.size()));
      CHECK(close_to(ref.log_prob, r.log_prob, 1e-12));
      CHECK(format_tree(gr, *ref.tree) == format_tree(gr, *r.tree));
    }
  }
}

TEST_CASE("right-recursive turns with unit productions, 100,000 terminals", "[leo]") {
  auto b = build(
      "START -> TURNS : 1.0\n"
      "TURNS -> TURN TURNS : 0.9 | TURN : 0.1\n"
      "TURN -> BOARD : 0.5 | SCREW : 0.5\n"
      "BOARD -> take_board close_board give_board open_board home : 1.0\n"
      "SCREW -> take_screw close_screw give_screw open_screw home : 1.0\n");
  const CompiledGrammar g = compile_ok(b);
  const Sequence board = test::seq(b.symbols, "take_board close_board give_board open_board home");
  const Sequence screw = test::seq(b.symbols, "take_screw close_screw give_screw open_screw home");
  ParseWorkspace ws;
  for (int turns : {1, 2, 200, 20000}) {
    CAPTURE(turns);
    Sequence s;
    int screws = 0;
    for (int k = 0; k < turns; ++k) {
      const bool is_screw = k % 3 == 0;
      screws += is_screw ? 1 : 0;
      s.insert(s.end(), (is_screw ? screw : board).begin(), (is_screw ? screw : board).end());
    }
    const ParseResult r = parse(g, s, ws, {.tree = true});
    REQUIRE(r.ok);
    const double closed = (turns - 1) * std::log(0.9) + std::log(0.1) + turns * std::log(0.5);
    CHECK(close_to(r.log_prob, closed, 1e-10));
    CHECK(close_to(r.viterbi_log_prob, closed, 1e-10));
    CHECK(r.parse_count == 1);
    CHECK(ws.chart().items.size() <= 8 * s.size());
    check_tree(g, s, *r.tree, r.viterbi_log_prob);
    std::vector<double> c(g.production_count());
    REQUIRE(expected_counts(g, s, ws, 2.0, c).ok);
    // Flat order: START → TURNS, TURNS → TURN TURNS, TURNS → TURN, TURN → BOARD, TURN → SCREW,
    // BOARD → …, SCREW → …; weight 2.
    const double expected[] = {
        1, turns - 1.0, 1, turns - 1.0 * screws, 1.0 * screws, turns - 1.0 * screws, 1.0 * screws};
    for (std::size_t p = 0; p < 7; ++p) {
      CAPTURE(p);
      CHECK(close_to(c[p], 2.0 * expected[p], 1e-10));
    }
  }
}

TEST_CASE("Leo items agree with the plain parser on random grammars to 1e-12", "[leo]") {
  Rng rng(1991);
  ParseWorkspace ws, reference;
  reference.set_leo(false);
  std::size_t compared = 0, links = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::string spec = random_leo_grammar(rng, 2 + trial % 4);
    CAPTURE(spec);
    auto b = build(spec);
    auto compiled = CompiledGrammar::compile(b.symbols, b.grammar);
    if (!compiled) continue;  // an inconsistent unit or left-corner closure
    const CompiledGrammar& g = *compiled;
    for (int k = 0; k < 15; ++k) {
      auto s = sample(g, rng, {.max_depth = 200, .max_length = 60});
      if (!s || s->empty()) continue;
      CAPTURE(s->size());
      const ParseResult r = parse(g, *s, ws, {.tree = true});
      links += ws.chart().links.size();
      const ParseResult ref = parse(g, *s, reference, {.tree = true});
      REQUIRE(r.ok);
      REQUIRE(ref.ok);
      CHECK(close_to(r.log_prob, ref.log_prob, 1e-12));
      CHECK(close_to(r.viterbi_log_prob, ref.viterbi_log_prob, 1e-12));
      CHECK(r.parse_count == ref.parse_count);
      check_tree(g, *s, *r.tree, r.viterbi_log_prob);
      std::vector<double> c(g.production_count()), cref(g.production_count());
      REQUIRE(expected_counts(g, *s, ws, 1.0, c).ok);
      REQUIRE(expected_counts(g, *s, reference, 1.0, cref).ok);
      for (std::size_t p = 0; p < c.size(); ++p) {
        CAPTURE(p);
        CHECK(close_to(c[p], cref[p], 1e-12));
      }
      ++compared;
    }
  }
  CHECK(compared > 300);
  CHECK(links > 100);  // the optimization was exercised, not bypassed
}
