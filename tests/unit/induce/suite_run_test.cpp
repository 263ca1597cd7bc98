// SPDX-License-Identifier: Apache-2.0
// Tests of the induced grammars run on the suite (bench/suite/suite_run.hpp, issue 23 item 5):
// the synthetic library's promises (designed goals, distinct ends, every transition within the
// reachability radius), the held-out sequences, and the ctest slice of bench_suite_run: on a
// few tasks with repetitions, every held-out sequence (longer ones included) runs and lands in
// the true language.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench/suite/suite_engine.hpp"
#include "bench/suite/suite_run.hpp"
#include "runtime/promp/promp.hpp"
#include "suite_fixture.hpp"

using namespace mpg;

using test::task_named;

TEST_CASE("suite run: every joint's goals are a permutation of evenly spaced angles") {
  const suite::Task& task = task_named("mixed-1");
  const suite::LibraryOptions options;
  const Eigen::MatrixXd goals = suite::task_goals(task, options);
  const auto n = static_cast<Eigen::Index>(task.alphabet.size());
  REQUIRE(goals.rows() == n);
  REQUIRE(goals.cols() == 7);
  for (Eigen::Index j = 0; j < 7; ++j) {
    std::vector<double> column(goals.col(j).data(), goals.col(j).data() + n);
    std::sort(column.begin(), column.end());
    for (Eigen::Index i = 0; i < n; ++i)
      CHECK(column[static_cast<std::size_t>(i)] ==
            Approx(-1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1)).margin(1e-12));
  }
}

TEST_CASE("suite run: the library ends at the designed goals and connects everything") {
  const suite::Task& task = task_named("repeat-1");
  const Eigen::MatrixXd goals = suite::task_goals(task);
  const promp::Library lib = suite::task_library(task);
  REQUIRE(lib.primitives.size() == task.alphabet.size());
  for (std::size_t p = 0; p < task.alphabet.size(); ++p) {
    INFO(task.alphabet[p]);
    const Eigen::VectorXd end = promp::position_distribution(*lib.find(task.alphabet[p]), 1.0).mean;
    // n + 1 goals drawn with sd 0.005 rad: their mean is within 0.01 rad of the design.
    for (int j = 0; j < 7; ++j)
      CHECK(std::abs(end(j) - goals(static_cast<Eigen::Index>(p), j)) < 0.01);
    CHECK(std::abs(end(7)) < 0.01);  // the hand stays open
  }
  CHECK(suite::worst_transition_sigmas(lib) <= 2.0);
}

TEST_CASE("suite run: held-out sequences are true, the longer ones beyond the demonstrations") {
  const suite::Task& task = task_named("repeat-1");
  const auto demos = suite::sample_demonstrations(task, 20, 1);
  const auto held = suite::heldout_sequences(task, demos, 3, 3, 1000);
  REQUIRE(held.size() == 6);
  std::size_t longest_demo = 0;
  for (const suite::Sequence& d : demos) longest_demo = std::max(longest_demo, d.size());
  const auto truth = suite::EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  grammar::ParseWorkspace ws;
  for (const suite::HeldOut& h : held) {
    CHECK(grammar::parse(*truth.compiled, h.sequence, ws).ok);
    // repeat-1 is one repetition inside a fixed sequence: more units, more terminals.
    if (h.longer) CHECK(h.sequence.size() > longest_demo);
  }
}

TEST_CASE(
    "suite run: a grammar of the wrong order runs outside, one that lacks it is unsatisfiable") {
  const suite::Task& task = task_named("exclusive-1");
  const auto demos = suite::sample_demonstrations(task, 20, 1);
  const suite::Sequence truth = suite::heldout_sequences(task, demos, 1, 0, 1000).front().sequence;
  REQUIRE(truth.size() >= 2);
  const auto engine = suite::EngineGrammar::make(task.alphabet, task.truth, task.log_probs);
  grammar::ParseWorkspace ws;
  // One production, the true sequence reversed: the only derivation, and not a true sequence.
  suite::Induced reversed;
  reversed.grammar.rules = {{induce::Rhs(truth.rbegin(), truth.rend())}};
  reversed.log_probs = {0.0};
  REQUIRE_FALSE(grammar::parse(*engine.compiled, reversed.grammar.rules[0][0], ws).ok);
  const suite::TaskRun backwards(task, reversed, suite::task_library(task));
  REQUIRE(backwards.error().empty());
  const suite::RunCase outside = backwards.run(truth);
  CHECK(outside.outcome == suite::Outcome::Outside);
  CHECK(outside.produced == reversed.grammar.rules[0][0]);
  CHECK_FALSE(outside.truth_generated);
  // One production, the first primitive alone: the other targets cannot be traversed.
  suite::Induced first;
  first.grammar.rules = {{induce::Rhs{truth.front()}}};
  first.log_probs = {0.0};
  const suite::TaskRun short_run(task, first, suite::task_library(task));
  CHECK(short_run.run(truth).outcome == suite::Outcome::NotGenerated);
}

TEST_CASE("suite run slice: induced grammars run every held-out sequence in the true language") {
  // One task per family, and mixed-1 (its optional runs beside `i+`, over-generalised before
  // names were free under Eq. D1: docs/runtime.md). Under AddressSanitizer, where induction is
  // several times slower, the recursive families and a mixed task only.
#if defined(__SANITIZE_ADDRESS__)
  const std::vector<const char*> names = {"repeat-1", "nested-1", "mixed-2"};
#else
  const std::vector<const char*> names = {"exclusive-1", "factorial-1", "optional-1", "repeat-1",
                                          "nested-1",    "shared-1",    "mixed-1",    "mixed-2"};
#endif
  for (const char* name : names) {
    const suite::Task& task = task_named(name);
    const auto demos = suite::sample_demonstrations(task, 20, 1);
    induce::InduceOptions options;
    options.trace = false;
    const suite::TaskRun runner(task, suite::induce_task(task, demos, options),
                                suite::task_library(task));
    INFO(task.name << "\n" << runner.source());
    REQUIRE(runner.error().empty());
    for (const suite::HeldOut& h : suite::heldout_sequences(task, demos, 3, 3, 1000)) {
      const suite::RunCase c = runner.run(h.sequence);
      INFO((h.longer ? "longer" : "plain")
           << ": " << suite::outcome_name(c.outcome) << " " << c.message);
      CHECK(c.outcome == suite::Outcome::InLanguage);
    }
  }
}
