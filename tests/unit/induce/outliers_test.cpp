// SPDX-License-Identifier: Apache-2.0
// Outliers by leave-one-out (grammar/induce/outliers.hpp) on the task suite: one corrupted
// demonstration of 20 (a primitive inserted, as a segmentation error would) is found on every
// family, and induced again without it the language is that of the clean induction; the same
// sequence shown 3 times of 20 (a rare but real variant) is not flagged.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "bench/suite/task_suite.hpp"
#include "grammar/earley.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/outliers.hpp"
#include "suite_fixture.hpp"

using namespace mpg;
using grammar::Sequence;
using induce::InductionGrammar;

namespace {

/// demos[0] with one primitive inserted in its middle: the first primitive that differs from
/// both neighbours and makes a sequence outside the truth's language.
Sequence corrupted(const suite::Task& task, const Sequence& d) {
  auto truth = induce::compile_induction_grammar(task.truth, task.alphabet.size());
  REQUIRE(truth);
  grammar::ParseWorkspace ws;
  for (std::size_t shift = 0; shift < d.size(); ++shift) {
    const std::size_t at = (d.size() / 2 + shift) % (d.size() + 1);
    for (std::size_t t = 0; t < task.alphabet.size(); ++t) {
      const auto x = static_cast<ir::SymbolId>(t);
      if ((at > 0 && d[at - 1] == x) || (at < d.size() && d[at] == x)) continue;
      Sequence c = d;
      c.insert(c.begin() + static_cast<std::ptrdiff_t>(at), x);
      if (!grammar::parse(*truth, c, ws).ok) return c;
    }
  }
  FAIL("no corruption outside the language");
  return d;
}

induce::InductionProblem problem_of(const suite::Task& task, const std::vector<Sequence>& demos) {
  induce::InductionProblem p;
  p.alphabet = task.alphabet;
  p.corpus = grammar::Corpus::from(demos);
  p.relation = induce::ConnectivityRelation::everything(task.alphabet.size());
  return p;
}

induce::InduceOptions quick() {
  induce::InduceOptions o;
  o.iterations = 30;
  o.chains = 2;
  o.trace = false;
  return o;
}

}  // namespace

TEST_CASE("outliers: one corrupted demonstration of 20 is found on every family",
          "[outliers][quality]") {
  for (int f = 0; f < suite::kFamilyCount; ++f) {
    const suite::Task& task =
        test::task_named(std::string(suite::family_name(static_cast<suite::Family>(f))) + "-1");
    INFO(task.name);
    std::vector<Sequence> demos = suite::sample_demonstrations(task, 19, 1);
    const Sequence bad = corrupted(task, demos[0]);
    demos.push_back(bad);
    const induce::InductionProblem problem = problem_of(task, demos);
    const induce::InduceResult r = induce::induce(problem, quick());
    REQUIRE(r.best_score.valid);
    const auto outliers =
        induce::leave_one_out(problem, r.best_dedup.grammar, r.best_score.log_probs);
    REQUIRE(outliers.size() == 1);
    CHECK(problem.corpus.sequences[outliers[0].sequence] == bad);
    CHECK(outliers[0].log_p_without < outliers[0].log_chance);
    CHECK(outliers[0].nats > 0.0);
    // Induced again without it: the grammar (so the language) of the clean induction.
    const induce::InduceResult dropped = induce::induce_without(problem, outliers, quick());
    demos.pop_back();
    const induce::InduceResult clean = induce::induce(problem_of(task, demos), quick());
    CHECK(dropped.best_dedup.grammar == clean.best_dedup.grammar);
    auto a = induce::compile_induction_grammar(dropped.best_dedup.grammar, task.alphabet.size());
    auto b = induce::compile_induction_grammar(clean.best_dedup.grammar, task.alphabet.size());
    REQUIRE(a);
    REQUIRE(b);
    grammar::ParseWorkspace ws;
    CHECK_FALSE(grammar::parse(*a, bad, ws).ok);
    for (const Sequence& d : suite::sample_demonstrations(task, 50, 7))
      CHECK(grammar::parse(*a, d, ws).ok == grammar::parse(*b, d, ws).ok);
  }
}

TEST_CASE("outliers: a rare but real variant, 3 of 20, is not flagged", "[outliers]") {
  for (int f = 0; f < suite::kFamilyCount; ++f) {
    const suite::Task& task =
        test::task_named(std::string(suite::family_name(static_cast<suite::Family>(f))) + "-1");
    INFO(task.name);
    std::vector<Sequence> demos = suite::sample_demonstrations(task, 17, 1);
    const Sequence variant = corrupted(task, demos[0]);
    for (int i = 0; i < 3; ++i) demos.push_back(variant);
    const induce::InductionProblem problem = problem_of(task, demos);
    const induce::InduceResult r = induce::induce(problem, quick());
    REQUIRE(r.best_score.valid);
    const auto outliers =
        induce::leave_one_out(problem, r.best_dedup.grammar, r.best_score.log_probs);
    for (const induce::Outlier& x : outliers)
      CHECK(problem.corpus.sequences[x.sequence] != variant);
  }
}
