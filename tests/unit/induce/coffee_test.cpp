// SPDX-License-Identifier: Apache-2.0
// The coffee task of issue 26 (espresso or lungo, an optional milk step grasp/pour/return, 0-3
// sugars, then stir, serve, home; 15 demonstrations written by hand): the induced grammar gives
// every demonstration exactly one parse, keeps the milk step whole and the brew first, and its
// probabilities print with at most 4 significant digits that still sum to 1.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "grammar/earley.hpp"
#include "grammar/induce/induce_api.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/induce_report.hpp"
#include "grammar/inside_outside.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;

namespace {

const std::vector<std::string> kCoffee = {"espresso",  "lungo",       "grasp_milk",
                                          "pour_milk", "return_milk", "add_sugar",
                                          "stir",      "serve",       "home"};

// 15 demonstrations: both brews, with and without milk, 0-3 sugars (written by hand, as the
// issue's user did; not every combination is shown).
const char* const kDemos =
    "espresso stir serve home ;"
    "lungo grasp_milk pour_milk return_milk add_sugar stir serve home ;"
    "espresso add_sugar add_sugar stir serve home ;"
    "lungo stir serve home ;"
    "espresso grasp_milk pour_milk return_milk stir serve home ;"
    "lungo add_sugar stir serve home ;"
    "espresso grasp_milk pour_milk return_milk add_sugar add_sugar add_sugar stir serve home ;"
    "lungo add_sugar add_sugar add_sugar stir serve home ;"
    "espresso add_sugar stir serve home ;"
    "lungo grasp_milk pour_milk return_milk add_sugar add_sugar stir serve home ;"
    "espresso grasp_milk pour_milk return_milk add_sugar stir serve home ;"
    "lungo grasp_milk pour_milk return_milk stir serve home ;"
    "espresso add_sugar add_sugar add_sugar stir serve home ;"
    "lungo add_sugar add_sugar stir serve home ;"
    "espresso stir serve home";

Sequence words(const std::string& text) {
  Sequence s;
  std::istringstream in(text);
  std::string w;
  while (in >> w) {
    std::size_t i = 0;
    while (kCoffee[i] != w) ++i;
    s.push_back(static_cast<ir::SymbolId>(i));
  }
  return s;
}

struct Parsed {
  std::optional<CompiledGrammar> compiled;
  ir::SymbolTable symbols;
};

Parsed compile(const InductionGrammar& g, std::span<const double> log_probs) {
  Parsed p;
  for (const std::string& t : kCoffee) p.symbols.intern(t, ir::SymbolKind::Terminal);
  std::vector<ir::SymbolId> ids;
  for (std::size_t k = 0; k < g.rules.size(); ++k)
    ids.push_back(p.symbols.intern(fmt::format("N{}", k), ir::SymbolKind::NonTerminal));
  auto c = CompiledGrammar::compile(p.symbols, to_ir(g, ids, log_probs));
  REQUIRE(c);
  p.compiled.emplace(std::move(*c));
  return p;
}

}  // namespace

TEST_CASE("coffee: one parse per demonstration, the milk step whole, every true sequence",
          "[coffee]") {
  InductionProblem problem = induce_test::problem(kCoffee, kDemos);
  InduceOptions options;
  options.iterations = 100;
  options.chains = 4;
  options.trace = false;
  const InduceResult r = induce::induce(problem, options);
  REQUIRE(r.best_score.valid);
  const InductionGrammar& g = r.best_dedup.grammar;
  INFO(induce_test::show(g, kCoffee));
  const Parsed p = compile(g, r.best_score.log_probs);
  ParseWorkspace ws;
  for (const Sequence& d : problem.corpus.sequences) {
    const ParseResult pr = parse(*p.compiled, d, ws);
    CHECK(pr.ok);
    CHECK(pr.parse_count == 1);
  }
  // The milk step stays whole, the brew is one and comes first. (Milk poured twice and sugar
  // before milk are still in the language: under the description prior the grammar
  // (milk | sugar)+ scores -126.82 against -143.24 for the hand-written one, docs/induction.md.)
  for (const char* bad : {"espresso grasp_milk pour_milk stir serve home",
                          "lungo grasp_milk add_sugar stir serve home", "add_sugar stir serve home",
                          "espresso lungo stir serve home", "stir espresso serve home"}) {
    INFO(bad);
    CHECK_FALSE(parse(*p.compiled, words(bad), ws).ok);
  }
  // Every brew with and without milk and with 0-3 sugars: the 16 sequences of the task,
  // 13 of them demonstrated.
  for (const char* brew : {"espresso", "lungo"})
    for (int milk = 0; milk < 2; ++milk)
      for (int sugars = 0; sugars <= 3; ++sugars) {
        std::string s = brew;
        if (milk) s += " grasp_milk pour_milk return_milk";
        for (int i = 0; i < sugars; ++i) s += " add_sugar";
        s += " stir serve home";
        INFO(s);
        CHECK(parse(*p.compiled, words(s), ws).ok);
      }
}

TEST_CASE("coffee: rounded probabilities sum to 1 and refit to the same likelihood", "[coffee]") {
  InductionProblem problem = induce_test::problem(kCoffee, kDemos);
  InduceOptions options;
  options.iterations = 50;
  options.chains = 2;
  options.trace = false;
  const InduceResult r = induce::induce(problem, options);
  REQUIRE(r.best_score.valid);
  const InductionGrammar& g = r.best_dedup.grammar;
  for (int digits : {1, 2, 4, 6}) {
    const std::vector<double> rounded = rounded_log_probs(g, r.best_score.log_probs, digits);
    REQUIRE(rounded.size() == r.best_score.log_probs.size());
    std::size_t flat = 0;
    for (const auto& rule : g.rules) {
      double sum = 0.0;
      for (std::size_t i = 0; i < rule.size(); ++i) {
        const double rho = std::exp(rounded[flat + i]);
        sum += rho;
        // A multiple of 10^-digits, at least one unit: at most `digits` significant digits.
        const double units = rho * std::pow(10.0, digits);
        CHECK(std::abs(units - std::round(units)) < 1e-6);
        CHECK(std::round(units) >= 1.0);
        // Within one unit (plus the largest-remainder carry) of the estimate.
        CHECK(std::abs(rho - std::exp(r.best_score.log_probs[flat + i])) <=
              1.0 / std::pow(10.0, digits) + 1e-12);
      }
      CHECK(std::abs(sum - 1.0) <= 1e-9);
      flat += rule.size();
    }
    // The rounded grammar parses every demonstration (no production lost to a zero), and a
    // refit (EM from the written ρ, as `mpgc fit` does) reaches the same likelihood.
    Scorer scorer(problem, options.eta);
    const Score as_written = scorer.score(g, false, rounded);
    REQUIRE(as_written.valid);
    const Parsed p = compile(g, rounded);
    CompiledGrammar refit = *p.compiled;
    auto em = reestimate(refit, problem.corpus);
    REQUIRE(em);
    CHECK(std::abs(em->log_likelihood - r.best_score.log_likelihood) <= 1e-3);
  }
}
