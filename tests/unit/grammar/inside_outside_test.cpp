// SPDX-License-Identifier: Apache-2.0
// Unit tests of inside–outside re-estimation (grammar/inside_outside.hpp): expected counts against
// finite differences, EM against closed-form maximum-likelihood estimates, the zero-count floor.
#include <catch2/catch.hpp>
#include <cmath>

#include "grammar/inside_outside.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;
using test::build;
using test::compile_ok;
using test::seq;

namespace {

double prob_of(const CompiledGrammar& g, const std::vector<double>& lp, std::uint32_t rule,
               std::uint32_t alt) {
  for (std::uint32_t p = 0; p < g.production_count(); ++p)
    if (g.ref(p).rule == rule && g.ref(p).alternative == alt) return std::exp(lp[p]);
  return -1.0;
}

Corpus tictactoe_demos(ir::SymbolTable& symbols) {
  std::vector<Sequence> demos;
  auto add = [&](int n, const char* text) {
    for (int i = 0; i < n; ++i) demos.push_back(seq(symbols, text));
  };
  add(5, "pick_far close place_right open home");
  add(3, "pick_near close place_right open home");
  add(4, "pick_far close place_left open home");
  add(3, "pick_near close place_left open home");
  return Corpus::from(demos);
}

constexpr const char* kTable2 =
    "START -> MOVE : 1.0\n"
    "MOVE -> pick_near TO : 0.5 | pick_far TO : 0.5\n"
    "TO -> LEFT home : 0.5 | RIGHT home : 0.5\n"
    "LEFT -> close place_left open : 1.0\n"
    "RIGHT -> close place_right open : 1.0\n";

}  // namespace

TEST_CASE("expected counts are the derivatives d ln P / d ln rho", "[inside-outside]") {
  // Ambiguous, left-recursive, with a unit cycle A ⇒ B ⇒ A.
  auto b = build(
      "S -> S S : 0.3 | A : 0.5 | S b : 0.2\n"
      "A -> B : 0.3 | a : 0.7\n"
      "B -> A : 0.4 | b : 0.3 | A a : 0.3\n");
  CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  for (const char* text : {"a", "a b", "a b a a b", "b a a b b a", "a a a a a a a"}) {
    const Sequence s = seq(b.symbols, text);
    std::vector<double> counts(g.production_count(), 0.0);
    const ParseResult r = expected_counts(g, s, ws, 1.0, counts);
    REQUIRE(r.ok);
    CHECK(r.log_prob == Approx(parse(g, s, ws).log_prob).epsilon(1e-13));
    const std::vector<double> base = g.log_probs();
    const double h = 1e-5;
    for (std::uint32_t p = 0; p < g.production_count(); ++p) {
      std::vector<double> lp = base;
      lp[p] = base[p] + h;
      REQUIRE(g.set_log_probs(lp));
      const double up = parse(g, s, ws).log_prob;
      lp[p] = base[p] - h;
      REQUIRE(g.set_log_probs(lp));
      const double down = parse(g, s, ws).log_prob;
      REQUIRE(g.set_log_probs(base));
      INFO(text << ": production " << p);
      CHECK(counts[p] == Approx((up - down) / (2 * h)).epsilon(1e-6).margin(1e-8));
    }
  }
}

TEST_CASE("EM on Table 2 gives the closed-form MLE 0.40/0.60 and 7/15, 8/15", "[inside-outside]") {
  auto b = build(kTable2);
  const Corpus corpus = tictactoe_demos(b.symbols);
  REQUIRE(corpus.distinct() == 4);
  REQUIRE(corpus.total() == 15);
  for (bool parallel : {false, true}) {
    CompiledGrammar g = compile_ok(b);
    auto r = reestimate(g, corpus, {.parallel = parallel});
    REQUIRE(r);
    CHECK(r->converged);
    // One parse tree per demonstration: one E-step, and the counts by hand (flat order).
    CHECK(r->unambiguous);
    CHECK(r->iterations == 1);
    CHECK(r->counts == std::vector<double>{15, 6, 9, 7, 8, 7, 8});
    CHECK(prob_of(g, r->log_probs, 1, 0) == Approx(6.0 / 15).epsilon(1e-12));  // pick_near
    CHECK(prob_of(g, r->log_probs, 1, 1) == Approx(9.0 / 15).epsilon(1e-12));  // pick_far
    CHECK(prob_of(g, r->log_probs, 2, 0) == Approx(7.0 / 15).epsilon(1e-12));  // LEFT
    CHECK(prob_of(g, r->log_probs, 2, 1) == Approx(8.0 / 15).epsilon(1e-12));  // RIGHT
    CHECK(prob_of(g, r->log_probs, 0, 0) == Approx(1.0));
    // The maximum likelihood: Σ_counts ln(ρ_move ρ_to).
    const double mle = 3 * std::log(0.4 * 8 / 15.0) + 5 * std::log(0.6 * 8 / 15.0) +
                       4 * std::log(0.6 * 7 / 15.0) + 3 * std::log(0.4 * 7 / 15.0);
    CHECK(r->log_likelihood == Approx(mle).epsilon(1e-12));
    CHECK(r->initial_log_likelihood == Approx(15 * std::log(0.25)).epsilon(1e-12));
    // The compiled grammar now carries the estimate.
    CHECK(score(g, corpus).log_likelihood == Approx(mle).epsilon(1e-12));
  }
}

TEST_CASE("EM on a recursive unambiguous grammar: relative frequencies", "[inside-outside]") {
  auto b = build(
      "START -> A : 1.0\n"
      "A -> a b : 0.5 | a A b : 0.5\n");
  std::vector<Sequence> demos;
  demos.reserve(6);
  for (int i = 0; i < 3; ++i) demos.push_back(seq(b.symbols, "a b"));
  for (int i = 0; i < 2; ++i) demos.push_back(seq(b.symbols, "a a b b"));
  demos.push_back(seq(b.symbols, "a a a b b b"));
  CompiledGrammar g = compile_ok(b);
  auto r = reestimate(g, Corpus::from(demos));
  REQUIRE(r);
  // A → a b is used 6 times, A → a A b 0·3 + 1·2 + 2·1 = 4 times.
  CHECK(prob_of(g, r->log_probs, 1, 0) == Approx(0.6).epsilon(1e-12));
  CHECK(prob_of(g, r->log_probs, 1, 1) == Approx(0.4).epsilon(1e-12));
  CHECK(r->unambiguous);
  CHECK(r->counts == std::vector<double>{6, 6, 4});
  // ln p(D|G) at the estimate, by parsing again: 6 ln 0.6 + 4 ln 0.4.
  CHECK(r->log_likelihood == Approx(6 * std::log(0.6) + 4 * std::log(0.4)).epsilon(1e-12));
  CHECK(score(g, Corpus::from(demos)).log_likelihood == Approx(r->log_likelihood).epsilon(1e-12));
}

TEST_CASE("EM stops at a fixed point when every tree of a sequence uses the same productions",
          "[inside-outside]") {
  // S → S S | a on "a a a": two trees, each with S → S S twice and S → a three times, so the
  // counts are 2 and 3 at any ρ, and the second E-step gives back the first M-step.
  auto b = build("S -> S S : 0.5 | a : 0.5\n");
  const std::vector<Sequence> demos = {seq(b.symbols, "a a a")};
  const Corpus corpus = Corpus::from(demos);
  CompiledGrammar g = compile_ok(b);
  auto r = reestimate(g, corpus);
  REQUIRE(r);
  CHECK(r->converged);
  CHECK(!r->unambiguous);
  CHECK(r->iterations == 2);
  REQUIRE(r->counts.size() == 2);
  CHECK(r->counts[0] == Approx(2.0).epsilon(1e-12));
  CHECK(r->counts[1] == Approx(3.0).epsilon(1e-12));
  CHECK(prob_of(g, r->log_probs, 0, 0) == Approx(0.4).epsilon(1e-12));
  CHECK(prob_of(g, r->log_probs, 0, 1) == Approx(0.6).epsilon(1e-12));
  // Two trees of probability 0.4² · 0.6³ each.
  const double ll = std::log(2.0) + 2 * std::log(0.4) + 3 * std::log(0.6);
  CHECK(r->log_likelihood == Approx(ll).epsilon(1e-12));
  CHECK(score(g, corpus).log_likelihood == Approx(ll).epsilon(1e-12));
}

TEST_CASE("EM increases the likelihood on an ambiguous grammar", "[inside-outside]") {
  auto b = build(
      "S -> S S : 0.3 | A : 0.5 | S b : 0.2\n"
      "A -> B : 0.3 | a : 0.7\n"
      "B -> A : 0.4 | b : 0.3 | A a : 0.3\n");
  std::vector<Sequence> demos = {seq(b.symbols, "a b a"), seq(b.symbols, "a a"),
                                 seq(b.symbols, "b b a b"), seq(b.symbols, "a"),
                                 seq(b.symbols, "a a")};
  const Corpus corpus = Corpus::from(demos);
  CompiledGrammar g = compile_ok(b);
  double last = score(g, corpus).log_likelihood;
  std::vector<double> lp = g.log_probs();
  for (int i = 0; i < 20; ++i) {
    auto r = reestimate(g, corpus, {.max_iterations = 1});
    REQUIRE(r);
    const double now = score(g, corpus).log_likelihood;
    CHECK(now >= last - 1e-12);
    last = now;
  }
  // Probabilities of every rule still sum to one.
  lp = g.log_probs();
  std::vector<double> sums(3, 0.0);
  for (std::uint32_t p = 0; p < g.production_count(); ++p) sums[g.ref(p).rule] += std::exp(lp[p]);
  for (double s : sums) CHECK(s == Approx(1.0).epsilon(1e-12));
  // Convergence runs to the tolerance.
  auto r = reestimate(g, corpus, {.tolerance = 1e-12, .max_iterations = 5000});
  REQUIRE(r);
  CHECK(r->converged);
  CHECK(!r->unambiguous);
  CHECK(r->counts.empty());
}

TEST_CASE("zero expected counts get the floor, or zero without one", "[inside-outside]") {
  auto b = build(
      "S -> a : 0.5 | b : 0.3 | c : 0.2\n"
      "U -> a : 0.25 | b : 0.75\n");  // U is never used
  std::vector<Sequence> demos = {seq(b.symbols, "a"), seq(b.symbols, "a"), seq(b.symbols, "b")};
  SECTION("floor") {
    CompiledGrammar g = compile_ok(b);
    auto r = reestimate(g, Corpus::from(demos), {.floor = 1e-6});
    REQUIRE(r);
    const double s = 2.0 / 3 + 1.0 / 3 + 1e-6;
    CHECK(prob_of(g, r->log_probs, 0, 0) == Approx((2.0 / 3) / s).epsilon(1e-12));
    CHECK(prob_of(g, r->log_probs, 0, 2) == Approx(1e-6 / s).epsilon(1e-12));
    CHECK(prob_of(g, r->log_probs, 1, 0) == Approx(0.25).epsilon(1e-12));  // unused rule kept
    ParseWorkspace ws;
    CHECK(parse(g, seq(b.symbols, "c"), ws).ok);  // c is still in the language
  }
  SECTION("no floor") {
    CompiledGrammar g = compile_ok(b);
    auto r = reestimate(g, Corpus::from(demos), {.floor = 0.0});
    REQUIRE(r);
    CHECK(prob_of(g, r->log_probs, 0, 0) == Approx(2.0 / 3).epsilon(1e-12));
    CHECK(r->log_probs[2] == -std::numeric_limits<double>::infinity());
    ParseWorkspace ws;
    CHECK_FALSE(parse(g, seq(b.symbols, "c"), ws).ok);
  }
}

TEST_CASE("EM reports a demonstration outside the language", "[inside-outside]") {
  auto b = build(kTable2);
  CompiledGrammar g = compile_ok(b);
  std::vector<Sequence> demos = {seq(b.symbols, "pick_far close place_right open home"),
                                 seq(b.symbols, "pick_far close open home")};
  auto r = reestimate(g, Corpus::from(demos));
  REQUIRE_FALSE(r);
  CHECK(r.error() == "demonstration 2 is not in the language (parsing fails at terminal 3)");
}

TEST_CASE("EM serially and in parallel gives the same bits, ambiguous or not", "[inside-outside]") {
  // "a a a" has two trees, the others one; the E-step's per-sequence rows are summed in corpus
  // order either way.
  auto b = build("S -> S S : 0.3 | a : 0.4 | b : 0.3\n");
  const std::vector<Sequence> demos = {seq(b.symbols, "a"), seq(b.symbols, "a b"),
                                       seq(b.symbols, "b"), seq(b.symbols, "a a a"),
                                       seq(b.symbols, "a b")};
  const Corpus corpus = Corpus::from(demos);
  CompiledGrammar serial = compile_ok(b), parallel = compile_ok(b);
  auto s = reestimate(serial, corpus, {.parallel = false});
  auto p = reestimate(parallel, corpus, {.parallel = true});
  REQUIRE(s);
  REQUIRE(p);
  CHECK(!s->unambiguous);
  CHECK(s->iterations == p->iterations);
  CHECK(s->iterations > 1);
  CHECK(s->log_likelihood == p->log_likelihood);
  CHECK(s->initial_log_likelihood == p->initial_log_likelihood);
  CHECK(s->log_probs == p->log_probs);
  CHECK(s->counts == p->counts);

  // Table 2 is unambiguous: the counts are the hand counts of the 15 demonstrations, exactly.
  auto t = build(kTable2);
  const Corpus demos2 = tictactoe_demos(t.symbols);
  CompiledGrammar g1 = compile_ok(t), g2 = compile_ok(t);
  auto r1 = reestimate(g1, demos2, {.parallel = false});
  auto r2 = reestimate(g2, demos2, {.parallel = true});
  REQUIRE(r1);
  REQUIRE(r2);
  CHECK(r1->unambiguous);
  // START → MOVE, MOVE → pick_near TO | pick_far TO, TO → LEFT home | RIGHT home, LEFT, RIGHT.
  CHECK(r1->counts == std::vector<double>{15, 6, 9, 7, 8, 7, 8});
  CHECK(r1->counts == r2->counts);
  CHECK(r1->log_probs == r2->log_probs);
  CHECK(r1->log_likelihood == r2->log_likelihood);
}

TEST_CASE("stop_if_ambiguous stops at the first sequence with two trees, before an M-step",
          "[inside-outside]") {
  auto b = build("S -> S S : 0.3 | a : 0.4 | b : 0.3\n");
  const std::vector<Sequence> demos = {seq(b.symbols, "a b"), seq(b.symbols, "a a a"),
                                       seq(b.symbols, "b")};
  const Corpus corpus = Corpus::from(demos);
  for (bool parallel : {false, true}) {
    CompiledGrammar g = compile_ok(b);
    const std::vector<double> before = g.log_probs();
    auto r = reestimate(g, corpus, {.parallel = parallel, .stop_if_ambiguous = true});
    REQUIRE(r);
    CHECK(!r->unambiguous);
    CHECK(r->iterations == 1);
    CHECK(r->counts.empty());
    CHECK(g.log_probs() == before);
  }
  // An unambiguous grammar is not stopped: the result of a plain EM, bit for bit.
  auto t = build(kTable2);
  const Corpus demos2 = tictactoe_demos(t.symbols);
  CompiledGrammar g1 = compile_ok(t), g2 = compile_ok(t);
  auto r1 = reestimate(g1, demos2, {.parallel = false, .stop_if_ambiguous = true});
  auto r2 = reestimate(g2, demos2, {.parallel = false});
  REQUIRE(r1);
  REQUIRE(r2);
  CHECK(r1->unambiguous);
  CHECK(r1->log_probs == r2->log_probs);
  CHECK(r1->counts == r2->counts);
  CHECK(r1->log_likelihood == r2->log_likelihood);
}
