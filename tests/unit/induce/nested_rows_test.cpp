// SPDX-License-Identifier: Apache-2.0
// Nested repetition on a generated task (issue 26 item 3): rows of screws, each row
// `align (pick_screw drive)+ retract`, the rows repeated, then home. The induced grammar has
// nested rules, no rule whose yield crosses a row boundary, and the true language: its strings
// up to 17 terminals equal those listed by hand, so no sample has an empty row.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include "bench/suite/task_suite.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using induce::nonterminal_sym;
using induce::Rhs;

namespace {

constexpr induce::Sym kAlign = 0, kPick = 1, kDrive = 2, kRetract = 3, kHome = 4;

suite::Task screw_rows() {
  suite::Task t;
  t.name = "nested-rows";
  t.family = suite::Family::Nested;
  t.alphabet = {"align", "pick_screw", "drive", "retract", "home"};
  t.truth.rules = {
      {{nonterminal_sym(1), kHome}},                                     // START → ROWS home
      {{nonterminal_sym(2), nonterminal_sym(1)}, {nonterminal_sym(2)}},  // ROWS → ROW ROWS | ROW
      {{kAlign, nonterminal_sym(3), kRetract}},  // ROW → align SCREWS retract
      {{nonterminal_sym(4), nonterminal_sym(3)}, {nonterminal_sym(4)}},  // SCREWS
      {{kPick, kDrive}},  // SCREW → pick_screw drive
  };
  t.log_probs = {0.0, std::log(0.45), std::log(0.55), 0.0, std::log(0.5), std::log(0.5), 0.0};
  t.names = {"START", "ROWS", "ROW", "SCREWS", "SCREW"};
  t.subtasks = {1, 2, 3, 4};
  t.repetitions = {1, 3};
  return t;
}

// (align (pick_screw drive)+ retract)+ home with at most `bound` terminals, listed directly.
std::set<Rhs> true_strings(std::size_t bound) {
  std::set<Rhs> out;
  std::vector<Rhs> prefixes{Rhs{}};  // whole rows
  while (!prefixes.empty()) {
    std::vector<Rhs> next;
    for (const Rhs& p : prefixes)
      for (std::size_t screws = 1; p.size() + 2 * screws + 3 <= bound; ++screws) {
        Rhs row = p;
        row.push_back(kAlign);
        for (std::size_t s = 0; s < screws; ++s) row.insert(row.end(), {kPick, kDrive});
        row.push_back(kRetract);
        Rhs whole = row;
        whole.push_back(kHome);
        out.insert(whole);
        next.push_back(std::move(row));
      }
    prefixes = std::move(next);
  }
  return out;
}

// A yield crosses a row boundary when it holds the end of one row (a retract before its last
// symbol) without being whole rows: starting with align and ending with retract or home.
bool crosses_rows(const Rhs& w) {
  bool inner_end = false;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) inner_end = inner_end || w[i] == kRetract;
  return inner_end && !(w.front() == kAlign && (w.back() == kRetract || w.back() == kHome));
}

}  // namespace

TEST_CASE("rows of screws are induced as nested repetitions", "[suite][nested][quality]") {
  const suite::Task task = screw_rows();
  CHECK(true_strings(9).size() == 4);  // the lister itself: one row of 1-3 screws, two of 1
  for (std::uint64_t seed : {1, 2}) {
    INFO("seed " << seed);
    const auto demos = suite::sample_demonstrations(task, 20, seed);
    induce::InduceOptions options;
    options.trace = false;
    options.iterations = 50;
    options.chains = 2;
    options.seed = seed;
    const suite::Induced induced = suite::induce_task(task, demos, options);
    INFO(suite::induced_source(task, induced));
    constexpr std::size_t kBound = 17;
    const auto langs = suite::bounded_languages(induced.grammar, kBound, 100'000);
    REQUIRE_FALSE(langs[0].saturated);
    const std::set<Rhs> got(langs[0].strings.begin(), langs[0].strings.end());
    CHECK(got == true_strings(kBound));
    // Nested rules: one non-terminal for a row's screws, one for the rows.
    bool screws = false, rows = false;
    for (std::uint32_t k = 1; k < induced.grammar.rules.size(); ++k) {
      screws = screws || suite::bounded_equal(induced.grammar, k, task.truth, 3, 13, 100'000);
      rows = rows || suite::bounded_equal(induced.grammar, k, task.truth, 1, 13, 100'000);
      for (const Rhs& w : langs[k].strings) {
        INFO("non-terminal " << k);
        CHECK_FALSE(crosses_rows(w));
      }
    }
    CHECK(screws);
    CHECK(rows);
    const suite::Metrics m = suite::evaluate(task, demos, induced, seed);
    CHECK(m.precision == 1.0);
    CHECK(m.recall == 1.0);
    CHECK(m.cuts_respected == 1.0);
  }
}
