// SPDX-License-Identifier: Apache-2.0
// Unit tests of the attribute interpreter (runtime/) on tiny hand-written grammars: a^n b^n,
// weighted order, chronological backtracking with restored values, unproducibility, budgets.
#include <catch2/catch.hpp>
#include <map>

#include "helpers.hpp"

using namespace mpg;

namespace {

runtime::RunResult run(const test::Compiled& c, std::uint64_t seed,
                       std::vector<std::optional<runtime::Value>> params = {}, bool memo = true) {
  runtime::RunOptions o;
  o.seed = seed;
  o.params = std::move(params);
  o.memoise = memo;
  o.sources = &c.sources;
  return runtime::run(*c.exe, o);
}

std::string sequence(const test::Compiled& c, const runtime::RunResult& r) {
  REQUIRE(r.ok);
  return runtime::format_sequence(*c.exe, *r.tree);
}

}  // namespace

TEST_CASE("anbn: max_depth = k bounds the recursion, every sequence is in the language") {
  auto c = test::compile(test::read_example("examples/anbn/anbn.mpg"));
  REQUIRE(c->exe);
  // With max_depth = 0 no sequence qualifies (n >= 1): START is not producible.
  CHECK_FALSE(run(*c, 7, {runtime::Value::make_int(0)}).tree);
  for (int k : {1, 3}) {
    int longest = 0;
    for (std::uint64_t seed = 0; seed < 300; ++seed) {
      auto r = run(*c, seed, {runtime::Value::make_int(k)});
      std::string s = sequence(*c, r);
      // a^n b^n: n a's then n b's.
      std::size_t n = 0;
      while (n * 2 < s.size() && s.compare(n * 2, 2, "a ") == 0) ++n;
      std::string expect;
      for (std::size_t i = 0; i < n; ++i) expect += "a ";
      for (std::size_t i = 0; i < n; ++i) expect += i + 1 < n ? "b " : "b";
      REQUIRE(s == expect);
      // At most k a's.
      REQUIRE(static_cast<int>(n) <= k);
      // START.depth (synthesized) is the number of a's.
      REQUIRE(r.tree->attributes[1].integer == static_cast<std::int64_t>(n));
      longest = std::max(longest, static_cast<int>(n));
    }
    CHECK(longest == k);  // the bound is reached for some seed
  }
}

TEST_CASE("same seed gives the same result; orders follow the production probabilities") {
  auto c = test::compile(R"(grammar w
terminal x, y
start S
S -> x (0.9) | y (0.1)
)");
  REQUIRE(c->exe);
  int xs = 0;
  for (std::uint64_t seed = 0; seed < 4000; ++seed) {
    std::string s = sequence(*c, run(*c, seed));
    REQUIRE(s == sequence(*c, run(*c, seed)));
    xs += s == "x";
  }
  CHECK(xs > 3500);  // 0.9 * 4000 = 3600, sd 19
  CHECK(xs < 3700);
}

TEST_CASE("a later assert that fails forces the next result set, with values restored") {
  auto c = test::compile(R"(grammar bt
terminal x, y, z
attributes S, B {
  inherited base: int
  synthesized v: int
}
start S(base: int = 5) {
  S.base = base
}
S -> B z (1.0) {
       B.base = S.base
       let acc = S.base
       acc = acc + B.v
       S.v = acc
       assert acc == 7
     }
B -> x (0.9) {
       B.v = 1
     }
   | y (0.1) {
       B.v = 2
     }
)");
  REQUIRE(c->errors.empty());
  REQUIRE(c->exe);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    auto r = run(*c, seed);
    // Without restoring `acc`, the second set would give 5 + 1 + 2 = 8 and fail.
    REQUIRE(sequence(*c, r) == "y z");
    REQUIRE(r.tree->attributes[1].integer == 7);
  }
}

TEST_CASE("backtracking goes to the most recent evaluation point first") {
  auto c = test::compile(R"(grammar two
terminal x, y
attributes S, B, C { synthesized v: int }
start S
S -> B C (1.0) {
       assert B.v + 10 * C.v == 21
       S.v = B.v + 10 * C.v
     }
B -> x (0.5) {
       B.v = 1
     }
   | y (0.5) {
       B.v = 2
     }
C -> x (0.5) {
       C.v = 1
     }
   | y (0.5) {
       C.v = 2
     }
)");
  REQUIRE(c->exe);
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    auto with = run(*c, seed, {}, true), without = run(*c, seed, {}, false);
    REQUIRE(sequence(*c, with) == "x y");
    REQUIRE(sequence(*c, without) == "x y");
  }
}

TEST_CASE("unproducible propagates to the start, with the failed assert explained") {
  auto c = test::compile(R"(grammar none
terminal x
attributes S, B { synthesized v: int }
start S
S -> B (1.0) {
       assert B.v == 3
     }
B -> x (1.0) {
       B.v = 1
     }
)");
  REQUIRE(c->exe);
  auto r = run(*c, 1);
  REQUIRE_FALSE(r.ok);
  REQUIRE_FALSE(r.error);
  REQUIRE(r.explanation);
  std::string why = runtime::format_explanation(*c->exe, *r.explanation, &c->sources);
  CHECK_THAT(why, Catch::Contains("S is not producible"));
  CHECK_THAT(why, Catch::Contains("S -> B: test.mpg:6:8: `assert B.v == 3` failed"));
}

TEST_CASE("the budgets stop a search that needs more than they allow, with a trace") {
  // Only S^100 x… satisfies the base case's assert: 100 recursive levels, then x.
  auto c = test::compile(R"(grammar deep
terminal x
attributes nonterminal {
  inherited n: int = 0
}
start S
S -> x S (0.5) {
  assert S[1].n >= 0
  S[2].n = S[1].n + 1
} | x (0.5) {
  assert S.n >= 100
}
)");
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.limits.max_depth = 50;
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("within the depth budget of 50") &&
                                   Catch::Contains("the cycle S -> S repeats"));
  o.limits.max_depth = 1000;
  o.limits.max_steps = 300;
  r = runtime::run(*c->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("step budget of 300 exceeded"));
  // Each level takes at most 7 steps (two production starts, two asserts, an assignment, the
  // Eval of S and the terminal's), so the trace is at least 300 / 7 levels deep.
  CHECK(r.error->trace.size() >= 300 / 7);
  o.limits.max_steps = 100'000;
  r = runtime::run(*c->exe, o);
  REQUIRE(r.ok);
  CHECK(runtime::leaves(*r.tree).size() == 101);
}

TEST_CASE("ProMP builtins without a library are a clear error") {
  auto c = test::compile(R"(grammar g
use sequencing
terminal a
start S
S -> a (1.0)
)");
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.params = {runtime::Value::make_point(Eigen::VectorXd::Zero(2))};
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("reachable(a, …) needs a ProMP library"));
}

TEST_CASE("lowering reports a terminal without a primitive") {
  auto c = test::compile("grammar g\nterminal a, nothere\nstart S\nS -> a nothere (1.0)\n",
                         std::string(MPG_SOURCE_DIR) + "/examples/tictactoe/tictactoe.promp.json");
  CHECK_FALSE(c->exe);
  CHECK_THAT(c->errors, Catch::Contains("terminal 'a' has no primitive in the library"));
  CHECK_THAT(c->errors, Catch::Contains("terminal 'nothere' has no primitive"));
}
