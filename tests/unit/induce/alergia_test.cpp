// SPDX-License-Identifier: Apache-2.0
// ALERGIA, the suite's classical peer (bench/suite/alergia.hpp), against closed forms: a prefix
// tree that nothing merges, the loop that a^n b closes, and the right-linear grammar that gives
// the automaton's probabilities.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bench/suite/alergia.hpp"
#include "bench/suite/suite_engine.hpp"
#include "grammar/earley.hpp"

using namespace mpg;
using suite::Sequence;

namespace {

std::vector<Sequence> copies(const Sequence& s, int n) {
  return std::vector<Sequence>(n, s);
}

void append(std::vector<Sequence>& to, const std::vector<Sequence>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

}  // namespace

TEST_CASE("alergia: states with different futures stay apart", "[alergia]") {
  // a x50, b b x50: the root ends never, the state after a always, the one after b never.
  std::vector<Sequence> demos = copies({0}, 50);
  append(demos, copies({1, 1}, 50));
  const suite::Pfa pfa = suite::alergia(demos, 2, 0.05);
  CHECK(pfa.log_prob(Sequence{0}) == Approx(std::log(0.5)));
  CHECK(pfa.log_prob(Sequence{1, 1}) == Approx(std::log(0.5)));
  CHECK(std::isinf(pfa.log_prob(Sequence{1})));
  CHECK(std::isinf(pfa.log_prob(Sequence{0, 0})));
}

TEST_CASE("alergia: a^n b closes a loop with the pooled frequencies", "[alergia]") {
  // a b x8, a a b x4, a a a b x2, a a a a b x1. At α = 0.9 the root stays apart from the state
  // after a (a: 15/15 against 7/15), the states after a, aa, aaa, aaaa fold into one, visited 26
  // times, 11 times on a and 15 on b; the state after b ends always.
  std::vector<Sequence> demos;
  for (int n = 1, c = 8; n <= 4; ++n, c /= 2) {
    Sequence s(static_cast<std::size_t>(n), 0);
    s.push_back(1);
    append(demos, copies(s, c));
  }
  const suite::Pfa pfa = suite::alergia(demos, 2, 0.9);
  for (int k = 1; k <= 7; ++k) {
    Sequence s(static_cast<std::size_t>(k), 0);
    s.push_back(1);
    INFO("a^" << k << " b");
    CHECK(pfa.log_prob(s) == Approx((k - 1) * std::log(11.0 / 26.0) + std::log(15.0 / 26.0)));
  }
  // The same distribution as a right-linear grammar, through the PCFG engine.
  const suite::Induced g = suite::pfa_grammar(pfa, 2);
  const std::vector<std::string> ab = {"a", "b"};
  const auto engine = suite::EngineGrammar::make(ab, g.grammar, g.log_probs);
  REQUIRE(engine.compiled);
  grammar::ParseWorkspace ws;
  for (int k = 1; k <= 5; ++k) {
    Sequence s(static_cast<std::size_t>(k), 0);
    s.push_back(1);
    CHECK(grammar::parse(*engine.compiled, s, ws).log_prob == Approx(pfa.log_prob(s)));
  }
  CHECK_FALSE(grammar::parse(*engine.compiled, Sequence{1}, ws).ok);
}

TEST_CASE("alergia: alpha is chosen on held-out folds", "[alergia]") {
  // With few demonstrations of a loop, held-out folds reward the merge: the chosen α must
  // give a finite probability to a count never demonstrated.
  std::vector<Sequence> demos;
  for (int n = 1; n <= 4; ++n)
    for (int c = 0; c < 5 - n; ++c) {
      Sequence s(static_cast<std::size_t>(n), 0);
      s.push_back(1);
      demos.push_back(s);
    }
  const double alpha = suite::choose_alpha(demos, 2);
  const auto grid = suite::alpha_grid();
  CHECK(std::find(grid.begin(), grid.end(), alpha) != grid.end());
  Sequence six(6, 0);
  six.push_back(1);
  CHECK(std::isfinite(suite::alergia(demos, 2, alpha).log_prob(six)));
}
