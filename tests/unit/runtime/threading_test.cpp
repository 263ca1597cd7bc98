// SPDX-License-Identifier: Apache-2.0
// Unit tests of threaded attributes (issue 25, item 1): the implied copy rules thread a value
// through a production left to right without hand-written copies, and an explicit assignment
// replaces the implied copy it would have made.
#include <catch2/catch.hpp>
#include <set>
#include <sstream>

#include "helpers.hpp"

using namespace mpg;

namespace {

// Three screws go into three holes; a hole may take one screw. `used` is threaded and no
// production copies it: the implied copies must carry it from screw to screw.
constexpr const char* kScrews = R"(grammar screws

terminal hole1, hole2, hole3, drive

attributes nonterminal {
  threaded used: list<int> = []
}

attributes HOLE {
  synthesized hole: int
}

START -> SCREW SCREW SCREW (1.0)
SCREW -> HOLE drive (1.0) {
           assert not (HOLE.hole in SCREW.used)
           SCREW.used = SCREW.used + [HOLE.hole]
         }
HOLE -> hole1 (0.5) {
          HOLE.hole = 1
        }
      | hole2 (0.3) {
          HOLE.hole = 2
        }
      | hole3 (0.2) {
          HOLE.hole = 3
        }
)";

runtime::RunResult run_seed(const test::Compiled& c, std::uint64_t seed) {
  runtime::RunOptions o;
  o.seed = seed;
  o.sources = &c.sources;
  return runtime::run(*c.exe, o);
}

// The words of a sequence.
std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

TEST_CASE("threaded: screws never reuse a hole in 1,000 runs without hand-written copies") {
  auto c = test::compile(kScrews);
  INFO(c->errors);
  REQUIRE(c->exe);
  std::set<std::vector<std::string>> orders;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    auto r = run_seed(*c, seed);
    REQUIRE(r.ok);
    std::vector<std::string> w = words(runtime::format_sequence(*c->exe, *r.tree));
    REQUIRE(w.size() == 6);
    std::vector<std::string> holes{w[0], w[2], w[4]};
    INFO("seed " << seed);
    REQUIRE(std::set<std::string>(holes.begin(), holes.end()).size() == 3);
    REQUIRE(w[1] == "drive");
    orders.insert(holes);
  }
  // Three holes for three screws: every sequence is a permutation. Each has the grammar's
  // probability 0.5 · 0.3 · 0.2, so a run draws each with probability 1/6 (docs/runtime.md), and
  // one is missing from 1,000 runs with probability below 6 · (5/6)^1000 < 1e-78: all 3! occur.
  CHECK(orders.size() == 6);
}

TEST_CASE("threaded: the implied copies pass the value on, an explicit assignment overrides") {
  // Each X appends 1 to `n`'s list on the way through. START -> X X gives [1, 1] at START
  // when the copies are implied; with `X[2].n = []` written, the second X starts afresh, so
  // START's result is that X's alone: [1].
  const char* implied = R"(grammar g
terminal x
attributes nonterminal { threaded n: list<int> = [] }
attributes START { synthesized out: list<int> }
start START
START -> Y (1.0) {
           START.out = Y.n
         }
Y -> X X (1.0)
X -> x (1.0) {
       X.n = X.n + [1]
     }
)";
  auto c = test::compile(implied);
  INFO(c->errors);
  REQUIRE(c->exe);
  auto r = run_seed(*c, 0);
  REQUIRE(r.ok);
  // START's attributes: `n` (threaded) first, then `out`.
  REQUIRE(r.tree->attributes.size() == 2);
  CHECK(runtime::to_string(r.tree->attributes[1]) == "[1, 1]");

  std::string overridden = implied;
  overridden.replace(overridden.find("Y -> X X (1.0)"), 14, "Y -> X X (1.0) {\n  X[2].n = []\n}");
  auto d = test::compile(overridden);
  INFO(d->errors);
  REQUIRE(d->exe);
  auto s = run_seed(*d, 0);
  REQUIRE(s.ok);
  CHECK(runtime::to_string(s.tree->attributes[1]) == "[1]");
}
