// SPDX-License-Identifier: Apache-2.0
// Tests of the generated task suite (bench/suite/task_suite.hpp): the generator's promises, the
// metrics on grammars whose scores follow from their construction (the truth itself, the
// memorising initial grammar, the universal grammar), the bounded languages against hand-listed
// sets, and the ctest slice of the suite with thresholds below the measured figures.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include "bench/suite/suite_engine.hpp"
#include "bench/suite/task_suite.hpp"
#include "grammar/earley.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/induce_report.hpp"
#include "induce_test_util.hpp"
#include "suite_fixture.hpp"

using namespace mpg;
using induce::InductionGrammar;
using induce::Rhs;
using test::task_named;
using test::the_suite;

namespace {

// START → t START | t for every terminal t: every non-empty string, ρ uniform.
InductionGrammar universal(std::size_t alphabet) {
  InductionGrammar g;
  g.rules.resize(1);
  for (std::size_t t = 0; t < alphabet; ++t) {
    g.rules[0].push_back({static_cast<induce::Sym>(t), induce::nonterminal_sym(0)});
    g.rules[0].push_back({static_cast<induce::Sym>(t)});
  }
  return g;
}

// The inducer's names for `g` over `alphabet` are unique, upper-case identifiers, never a
// primitive's name, START for START, and the same when computed again.
void check_names(const InductionGrammar& g, const std::vector<std::string>& alphabet) {
  const auto names = induce::nonterminal_names(g, alphabet);
  REQUIRE(names.size() == g.rules.size());
  CHECK(names[0] == "START");
  const std::set<std::string> unique(names.begin(), names.end());
  CHECK(unique.size() == names.size());
  for (const std::string& n : names) {
    INFO(n);
    CHECK(!n.empty());
    CHECK(std::isupper(static_cast<unsigned char>(n[0])));
    CHECK(std::all_of(n.begin(), n.end(), [](char c) {
      return std::isupper(static_cast<unsigned char>(c)) ||
             std::isdigit(static_cast<unsigned char>(c)) || c == '_';
    }));
    CHECK(std::find(alphabet.begin(), alphabet.end(), n) == alphabet.end());
  }
  CHECK(induce::nonterminal_names(g, alphabet) == names);
}

std::set<Rhs> strings_of(const suite::BoundedLanguage& l) {
  return {l.strings.begin(), l.strings.end()};
}

}  // namespace

TEST_CASE("suite: at least 40 tasks, every family, alphabets of 5-25 primitives") {
  const auto& tasks = the_suite();
  REQUIRE(tasks.size() >= 40);
  std::map<suite::Family, int> per_family;
  std::set<std::string> names;
  for (const suite::Task& t : tasks) {
    ++per_family[t.family];
    names.insert(t.name);
    CHECK(t.alphabet.size() >= 5);
    CHECK(t.alphabet.size() <= 25);
    CHECK_FALSE(t.subtasks.empty());
    REQUIRE(induce::is_valid(t.truth, t.alphabet.size()));
    // ρ sums to one per rule.
    std::size_t flat = 0;
    for (const auto& rule : t.truth.rules) {
      double total = 0;
      for (std::size_t i = 0; i < rule.size(); ++i) total += std::exp(t.log_probs[flat++]);
      CHECK(total == Approx(1.0).epsilon(1e-12));
    }
    CHECK(flat == t.log_probs.size());
    for (std::uint32_t k : t.subtasks) CHECK((k > 0 && k < t.truth.rules.size()));
    for (std::uint32_t k : t.repetitions) {
      // UNITS → UNIT UNITS | UNIT.
      const auto& rule = t.truth.rules[k];
      REQUIRE(rule.size() == 2);
      CHECK(rule[0] == Rhs{rule[1][0], induce::nonterminal_sym(k)});
    }
    // Every primitive is used.
    std::set<induce::Sym> used;
    for (const auto& rule : t.truth.rules)
      for (const Rhs& r : rule)
        for (induce::Sym s : r)
          if (!induce::is_nonterminal_sym(s)) used.insert(s);
    CHECK(used.size() == t.alphabet.size());
  }
  CHECK(names.size() == tasks.size());
  CHECK(per_family.size() == static_cast<std::size_t>(suite::kFamilyCount));
  for (const auto& [f, n] : per_family) CHECK(n >= 5);
  std::size_t smallest = 25, largest = 0;
  for (const suite::Task& t : tasks) {
    smallest = std::min(smallest, t.alphabet.size());
    largest = std::max(largest, t.alphabet.size());
  }
  CHECK(smallest <= 8);
  CHECK(largest >= 20);
}

TEST_CASE("suite: the same seed gives the same tasks and demonstrations, another seed others") {
  const auto again = suite::make_suite(1);
  const auto other = suite::make_suite(2);
  REQUIRE(again.size() == the_suite().size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < again.size(); ++i) {
    CHECK(again[i].truth == the_suite()[i].truth);
    CHECK(again[i].log_probs == the_suite()[i].log_probs);
    differ += other[i].truth == again[i].truth ? 0 : 1;
  }
  CHECK(differ > again.size() / 2);
  const suite::Task& t = task_named("repeat-1");
  CHECK(suite::sample_demonstrations(t, 20, 7) == suite::sample_demonstrations(t, 20, 7));
  CHECK(suite::sample_demonstrations(t, 20, 7) != suite::sample_demonstrations(t, 20, 8));
}

TEST_CASE("suite: demonstrations are in the true language") {
  grammar::ParseWorkspace ws;
  for (const suite::Task& t : the_suite()) {
    const auto e = suite::EngineGrammar::make(t.alphabet, t.truth, t.log_probs);
    REQUIRE(e.compiled);
    const auto demos = suite::sample_demonstrations(t, 10, 3);
    REQUIRE(demos.size() == 10);
    for (const auto& d : demos) CHECK(grammar::parse(*e.compiled, d, ws).ok);
  }
}

TEST_CASE("suite: the truth scores perfectly against itself") {
  for (const char* name : {"repeat-1", "factorial-2", "nested-1", "mixed-1", "shared-1"}) {
    const suite::Task& t = task_named(name);
    const auto demos = suite::sample_demonstrations(t, 20, 1);
    const suite::Metrics m = suite::evaluate(t, demos, {t.truth, t.log_probs}, 5);
    INFO(name);
    CHECK(m.precision == 1.0);
    CHECK(m.recall == 1.0);
    CHECK(m.structure == 1.0);
    CHECK(m.subtasks_found == t.subtasks.size());
    CHECK(m.cuts_respected == 1.0);  // the spans of one tree nest, never cross
    CHECK(m.heldout_ll == m.truth_ll);
  }
}

TEST_CASE("suite: names are unique, stable identifiers on every task's truth") {
  for (const suite::Task& t : the_suite()) {
    INFO(t.name);
    check_names(induce::canonicalize(t.truth).grammar, t.alphabet);
  }
}

TEST_CASE("suite: a rule across two sub-tasks crosses a cut") {
  // Truth START → X Y, X → a b, Y → c d, one demonstration a b c d: the cuts are [0, 2) and
  // [2, 4). Spans are counted by hand for three induced grammars.
  suite::Task t;
  t.name = "two-steps";
  t.alphabet = {"a", "b", "c", "d"};
  t.truth = mpg::induce_test::parse("START -> X Y ; X -> a b ; Y -> c d", t.alphabet);
  t.log_probs = {0.0, 0.0, 0.0};
  t.subtasks = {1, 2};
  const std::vector<suite::Sequence> demos = {{0, 1, 2, 3}};
  auto cuts_of = [&](const char* text) {
    const InductionGrammar g = mpg::induce_test::parse(text, t.alphabet);
    return suite::evaluate(t, demos, {g, std::vector<double>(g.production_count(), 0.0)}, 1)
        .cuts_respected;
  };
  CHECK(cuts_of("START -> a Z d ; Z -> b c") == 0.0);           // [1, 3) crosses both
  CHECK(cuts_of("START -> X c d ; X -> a b") == 1.0);           // [0, 2) is a cut
  CHECK(cuts_of("START -> W d ; W -> V c ; V -> a b") == 0.5);  // [0, 3) crosses, [0, 2) not
  CHECK(std::isnan(cuts_of("START -> a b c d")));               // no span to judge
}

TEST_CASE(
    "suite: the memorising initial grammar is precise, recalls no novel sequence and has no "
    "structure") {
  const suite::Task& t = task_named("repeat-1");
  const auto demos = suite::sample_demonstrations(t, 20, 2);
  const grammar::Corpus corpus = grammar::Corpus::from(demos);
  const suite::Induced g = suite::fit(t, demos, induce::initial_grammar(corpus));
  const suite::Metrics m = suite::evaluate(t, demos, g, 9);
  CHECK(m.precision == 1.0);
  CHECK(m.novel > 0);
  CHECK(m.recall_novel == 0.0);
  CHECK(m.recall < 1.0);
  CHECK(m.structure == 0.0);
  // Held-out ln p by hand: the ML ρ of the initial grammar is the demonstrations' frequency; a
  // sequence never demonstrated gets the back-off −(|d| + 1) ln(|A| + 1).
  suite::EvalOptions o;
  auto heldout =
      grammar::sample(*suite::EngineGrammar::make(t.alphabet, t.truth, t.log_probs).compiled,
                      o.heldout_samples, induce::chain_seed(9, 2));
  REQUIRE(heldout);
  double expected = 0;
  for (const auto& d : *heldout) {
    const auto n = static_cast<double>(std::count(demos.begin(), demos.end(), d));
    expected += n > 0 ? std::log(n / static_cast<double>(demos.size()))
                      : -static_cast<double>(d.size() + 1) *
                            std::log(static_cast<double>(t.alphabet.size() + 1));
  }
  CHECK(m.heldout_ll == Approx(expected / static_cast<double>(heldout->size())).epsilon(1e-9));
}

TEST_CASE("suite: the universal grammar recalls everything and is imprecise") {
  const suite::Task& t = task_named("factorial-1");
  const auto demos = suite::sample_demonstrations(t, 20, 1);
  const suite::Induced g = suite::fit(t, demos, universal(t.alphabet.size()));
  const suite::Metrics m = suite::evaluate(t, demos, g, 3);
  CHECK(m.recall == 1.0);
  CHECK(m.recall_novel == 1.0);
  CHECK(m.precision < 0.05);
  CHECK(m.structure == 0.0);
  CHECK(m.heldout_ll < m.truth_ll);
}

TEST_CASE(
    "suite: novel sequences are true, not demonstrated, and repeat beyond the demonstrations") {
  const suite::Task& t = task_named("repeat-1");
  const auto demos = suite::sample_demonstrations(t, 10, 4);
  // A grammar that parses only the novel sequences would need them; the truth parses them all,
  // so recall_novel = 1 checks that each one is true.
  const suite::Metrics m = suite::evaluate(t, demos, {t.truth, t.log_probs}, 4);
  REQUIRE(m.novel > 0);
  CHECK(m.recall_novel == 1.0);
  // The memorising grammar rejects every novel one: none is a demonstration.
  const suite::Induced g =
      suite::fit(t, demos, induce::initial_grammar(grammar::Corpus::from(demos)));
  CHECK(suite::evaluate(t, demos, g, 4).recall_novel == 0.0);
}

TEST_CASE("suite: bounded languages match hand-listed sets") {
  const std::vector<std::string> ab{"a", "b"};
  const auto units = induce_test::parse("START -> a START | a", ab);
  const auto l = suite::bounded_languages(units, 4, 100);
  CHECK(strings_of(l[0]) == std::set<Rhs>{{0}, {0, 0}, {0, 0, 0}, {0, 0, 0, 0}});
  const auto pairs = induce_test::parse("START -> A A ; A -> a b | a", ab);
  const auto p = suite::bounded_languages(pairs, 3, 100);
  CHECK(strings_of(p[1]) == std::set<Rhs>{{0, 1}, {0}});
  CHECK(strings_of(p[0]) == std::set<Rhs>{{0, 0}, {0, 1, 0}, {0, 0, 1}});
  CHECK(suite::bounded_languages(units, 4, 3)[0].saturated);
  // Right and left recursion have one language; odd counts only do not.
  const auto left = induce_test::parse("START -> START a | a", ab);
  const auto odd = induce_test::parse("START -> a a START | a", ab);
  CHECK(suite::bounded_equal(units, 0, left, 0, 12, 100));
  CHECK_FALSE(suite::bounded_equal(units, 0, odd, 0, 12, 100));
  CHECK_FALSE(suite::bounded_equal(units, 0, left, 0, 12, 5));  // saturated: not equal
}

TEST_CASE("suite: summaries take the median and the nearest-rank 10th percentile") {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  v.push_back(std::nan(""));
  const suite::Summary s = suite::summarize(v);
  CHECK(s.count == 20);
  CHECK(s.median == 10.5);
  CHECK(s.worst_decile == 2.0);  // ⌈0.1 · 20⌉ = 2nd smallest
  CHECK(suite::summarize({3.0}).worst_decile == 3.0);
}

// The ctest slice of the suite: the first task of every family, N = 20, seed 1, the default
// options of `mpgc induce` with 50 iterations of 2 chains. The thresholds sit below what the
// method measured (docs/induction.md, "Task suite"); raise them when the method improves.
TEST_CASE("suite slice: the inducer's figures on one task per family do not regress") {
  induce::InduceOptions options;
  options.iterations = 50;
  options.chains = 2;
  options.trace = false;
  std::vector<double> precision, recall, gap, cuts;
  std::size_t found = 0, subtasks = 0;
  for (int f = 0; f < suite::kFamilyCount; ++f) {
    const suite::Task& t =
        task_named(std::string(suite::family_name(static_cast<suite::Family>(f))) + "-1");
    const auto demos = suite::sample_demonstrations(t, 20, 1);
    options.seed = 1;
    const suite::Induced induced = suite::induce_task(t, demos, options);
    check_names(induced.grammar, t.alphabet);
    // One parse tree per demonstration (rules a person keeps).
    const auto engine = suite::EngineGrammar::make(t.alphabet, induced.grammar, induced.log_probs);
    REQUIRE(engine.compiled);
    grammar::ParseWorkspace ws;
    for (const suite::Sequence& d : demos)
      CHECK(grammar::parse(*engine.compiled, d, ws).parse_count == 1);
    const suite::Metrics m = suite::evaluate(t, demos, induced, 1);
    INFO(t.name << ": precision " << m.precision << ", recall " << m.recall << ", cuts respected "
                << m.cuts_respected << ", structure " << m.subtasks_found << "/"
                << t.subtasks.size() << ", held-out ln p " << m.heldout_ll << " (truth "
                << m.truth_ll << ")");
    // Measured 25 December 2026: 1.0 on every task (mixed-1 was 0.84 before names were free
    // under Eq. D1).
    CHECK(m.precision >= 0.80);
    precision.push_back(m.precision);
    recall.push_back(m.recall);
    gap.push_back(m.heldout_ll - m.truth_ll);
    if (!std::isnan(m.cuts_respected)) cuts.push_back(m.cuts_respected);
    CHECK((std::isnan(m.cuts_respected) || m.cuts_respected >= 0.75));  // measured: 1.0
    found += m.subtasks_found;
    subtasks += t.subtasks.size();
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  // Measured with the description prior, the merged-automaton candidates and the readable
  // rewrite (15 December 2026): recall 1.0 on every task, 10 of 15 sub-tasks, mean gap −0.11 nats;
  // with names free under Eq. D1 (25 December 2026): recall 1.0, 14 of 15 sub-tasks.
  CHECK(mean(recall) >= 0.95);
  INFO("sub-tasks found " << found << " of " << subtasks);
  CHECK(found >= 9);
  CHECK(mean(gap) >= -0.5);
  // Cuts respected, measured 25 December 2026: 1.0 on six tasks (mixed-1 was 0.89 before names
  // were free), none to judge on exclusive-1 (its grammar has START only).
  REQUIRE(cuts.size() >= 5);
  CHECK(mean(cuts) >= 0.95);
}
