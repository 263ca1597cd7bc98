// SPDX-License-Identifier: Apache-2.0
// Unit tests of parse forests (grammar/forest.cpp, ParseForest in inside_outside.hpp): on random
// grammars with unit cycles, left and right recursion and ambiguity, a forest built under one ρ
// and recounted under another gives the expected counts, ln p(d|G) and the parse count of a new
// Earley parse under the second ρ, bit for bit (Leo items on and off); EM with forests returns
// the bits of EM without them.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "grammar/chart.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;
using test::build;
using test::cat;

namespace {

std::string fmt17(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A random grammar over N0..N{k-1} and terminals a, b, c whose derivations end with probability
// 1: every rule has a terminal production of mass ≥ 0.3 and up to four of `t Nb` (right
// recursion, and `t t Nb`), `Nb t` (left recursion, Nb = the rule itself included), `Nb` (unit
// productions, cycles included) and `t Nb t`, and at most 0.1 of `Nb Nc` (ambiguity).
std::string random_cyclic_grammar(Rng& rng, int k) {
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
          rhs.push_back(cat(nt(), " ", t()));
          break;
        case 2:
          rhs.push_back(nt());
          break;
        case 3:
          rhs.push_back(cat(t(), " ", nt(), " ", t()));
          break;
        default:
          rhs.push_back(cat(t(), " ", t(), " ", nt()));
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

// New ln ρ with the same support: each production's ρ times a random factor in [0.5, 1.5),
// renormalized per rule (flat order is rule-major).
std::vector<double> perturbed(const CompiledGrammar& g, Rng& rng) {
  std::vector<double> rho(g.production_count());
  for (std::uint32_t p = 0; p < rho.size(); ++p) rho[p] = g.prob(p) * (0.5 + rng.uniform());
  std::vector<double> out(rho.size());
  for (std::uint32_t b = 0; b < rho.size();) {
    std::uint32_t e = b;
    double sum = 0.0;
    while (e < rho.size() && g.ref(e).rule == g.ref(b).rule) sum += rho[e++];
    for (std::uint32_t p = b; p < e; ++p) out[p] = std::log(rho[p] / sum);
    b = e;
  }
  return out;
}

bool close_to(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

}  // namespace

TEST_CASE("a forest recounted under new rho equals a new parse, bit for bit", "[forest]") {
  Rng rng(2026);
  std::size_t compared = 0, ambiguous = 0, links = 0;
  for (bool leo : {true, false}) {
    ParseWorkspace ws, fresh;
    ws.set_leo(leo);
    fresh.set_leo(leo);
    for (int trial = 0; trial < 60; ++trial) {
      const std::string spec = random_cyclic_grammar(rng, 2 + trial % 4);
      CAPTURE(leo, spec);
      auto b = build(spec);
      auto compiled = CompiledGrammar::compile(b.symbols, b.grammar);
      if (!compiled) continue;  // an inconsistent unit or left-corner closure
      CompiledGrammar& g = *compiled;
      const std::vector<double> original = g.log_probs();
      for (int k = 0; k < 15; ++k) {
        auto s = sample(g, rng, {.max_depth = 200, .max_length = 60});
        if (!s || s->empty()) continue;
        CAPTURE(s->size());
        REQUIRE(g.set_log_probs(original));
        const std::size_t np = g.production_count();
        std::vector<double> built(np), direct(np);
        ParseForest forest;
        const ParseResult r0 = forest.build(g, *s, ws, 1.0, built);
        REQUIRE(r0.ok);
        REQUIRE(!forest.empty());
        links += ws.chart().links.size();
        const ParseResult d0 = expected_counts(g, *s, fresh, 1.0, direct);
        CHECK(built == direct);
        // Three more ρ of the same support, each recounted on the one forest.
        for (int step = 0; step < 3; ++step) {
          if (!g.set_log_probs(perturbed(g, rng))) break;
          std::vector<double> recounted(np, 0.0), reference(np, 0.0);
          const ParseResult r = forest.recount(g, ws, 2.0, recounted);
          const ParseResult ref = expected_counts(g, *s, fresh, 2.0, reference);
          REQUIRE(ref.ok);
          REQUIRE(r.ok);
          CHECK(r.log_prob == ref.log_prob);
          CHECK(close_to(r.log_prob, ref.log_prob, 1e-12));
          CHECK(r.parse_count == ref.parse_count);
          CHECK(std::isnan(r.viterbi_log_prob));
          CHECK(recounted == reference);
          for (std::size_t p = 0; p < np; ++p) {
            CAPTURE(p);
            CHECK(close_to(recounted[p], reference[p], 1e-12));
          }
          ambiguous += ref.parse_count > 1 ? 1 : 0;
          ++compared;
        }
        // The workspace still parses on its own after holding the forest.
        std::vector<double> again(np, 0.0), again_ref(np, 0.0);
        CHECK(expected_counts(g, *s, ws, 1.0, again).log_prob ==
              expected_counts(g, *s, fresh, 1.0, again_ref).log_prob);
        CHECK(again == again_ref);
        (void)d0;
      }
    }
  }
  CHECK(compared > 300);
  CHECK(ambiguous > 50);  // the sums over several trees were exercised
  CHECK(links > 100);     // and the Leo links' products
}

TEST_CASE("EM with parse forests gives the bits of EM without them", "[forest]") {
  Rng rng(77);
  int ambiguous_runs = 0, long_runs = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::string spec = random_cyclic_grammar(rng, 2 + trial % 3);
    CAPTURE(spec);
    auto b = build(spec);
    auto compiled = CompiledGrammar::compile(b.symbols, b.grammar);
    if (!compiled) continue;
    std::vector<Sequence> demos;
    for (int k = 0; k < 12; ++k)
      if (auto s = sample(*compiled, rng, {.max_depth = 200, .max_length = 25}); s && !s->empty())
        demos.push_back(*s);
    if (demos.empty()) continue;
    const Corpus corpus = Corpus::from(demos);
    for (bool parallel : {false, true})
      for (double floor : {1e-6, 0.0}) {
        CAPTURE(parallel, floor);
        CompiledGrammar without = *compiled, with = *compiled, capped = *compiled;
        EmOptions base{.max_iterations = 60, .floor = floor, .parallel = parallel};
        EmOptions none = base, tiny = base;
        none.forest_bytes = 0;
        tiny.forest_bytes = 1;  // no forest fits: every sequence parsed every time
        auto r0 = reestimate(without, corpus, none);
        auto r1 = reestimate(with, corpus, base);
        auto r2 = reestimate(capped, corpus, tiny);
        REQUIRE(r0.has_value() == r1.has_value());
        REQUIRE(r0.has_value() == r2.has_value());
        if (!r0) continue;  // an M-step gave an inconsistent grammar, the same way each time
        for (const auto* r : {&*r1, &*r2}) {
          CHECK(r->log_probs == r0->log_probs);
          CHECK(r->log_likelihood == r0->log_likelihood);
          CHECK(r->initial_log_likelihood == r0->initial_log_likelihood);
          CHECK(r->iterations == r0->iterations);
          CHECK(r->converged == r0->converged);
          CHECK(r->unambiguous == r0->unambiguous);
          CHECK(r->counts == r0->counts);
        }
        CHECK(with.log_probs() == without.log_probs());
        ambiguous_runs += r0->unambiguous ? 0 : 1;
        long_runs += r0->iterations > 3 ? 1 : 0;
      }
  }
  CHECK(ambiguous_runs > 20);
  CHECK(long_runs > 10);  // E-steps on forests, not only the one that builds them
}

TEST_CASE("a forest is empty after a failed parse and after clear", "[forest]") {
  auto b = build("S -> a S : 0.5 | b : 0.5\n");
  const CompiledGrammar g = test::compile_ok(b);
  ParseWorkspace ws;
  std::vector<double> counts(g.production_count(), 0.0);
  ParseForest forest;
  const ParseResult bad = forest.build(g, test::seq(b.symbols, "a a"), ws, 1.0, counts);
  CHECK(!bad.ok);
  CHECK(forest.empty());
  CHECK(counts == std::vector<double>(g.production_count(), 0.0));
  CHECK(!forest.recount(g, ws, 1.0, counts).ok);
  const ParseResult good = forest.build(g, test::seq(b.symbols, "a a b"), ws, 1.0, counts);
  REQUIRE(good.ok);
  CHECK(!forest.empty());
  CHECK(forest.memory_bytes() > 0);
  // S → a S twice and S → b once: closed form.
  CHECK(close_to(counts[0], 2.0, 1e-12));
  CHECK(close_to(counts[1], 1.0, 1e-12));
  std::vector<double> again(g.production_count(), 0.0);
  const ParseResult r = forest.recount(g, ws, 1.0, again);
  CHECK(r.ok);
  CHECK(close_to(r.log_prob, 3.0 * std::log(0.5), 1e-15));
  CHECK(again == counts);
  forest.clear();
  CHECK(forest.empty());
  CHECK(forest.memory_bytes() == 0);
}
