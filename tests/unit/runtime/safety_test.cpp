// SPDX-License-Identifier: Apache-2.0
// Unit tests of the runtime's defences (runtime/): checked integer arithmetic, the depth budget
// and its stack, iterative trees and printers on deep results, and targets as a contract.
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cstdint>
#include <stdexcept>
#include <thread>

#include "helpers.hpp"
#include "runtime/recursion.hpp"
#include "runtime/stack.hpp"
#include "runtime/targets.hpp"

using namespace mpg;

namespace {

/// Runs a grammar whose start block asserts `condition` on start parameters a and b (ints).
runtime::RunResult run_ints(const std::string& condition, std::int64_t a, std::int64_t b,
                            bool strict) {
  auto c = test::compile("grammar arith\nterminal x\nstart S(a: int, b: int) {\n  assert " +
                         condition + "\n}\nS -> x (1.0)\n");
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.params = {runtime::Value::make_int(a), runtime::Value::make_int(b)};
  o.sources = &c->sources;
  o.strict = strict;
  return runtime::run(*c->exe, o);
}

/// A -> A nested `levels` deep: each level passes n + 1 down, and only y at n = levels ends it.
std::string nested_chain(int levels) {
  return fmt::format(R"(grammar deep
terminal y
attributes nonterminal {{
  inherited n: int = 0
}}
start S
S -> A (1.0)
A -> A (0.5) {{
  assert A[1].n < {0}
  A[2].n = A[1].n + 1
}} | y (0.5) {{
  assert A.n >= {0}
}}
)",
                     levels);
}

}  // namespace

TEST_CASE("integer overflow, division by zero and INT64_MIN % -1 are errors, not UB") {
  constexpr std::int64_t kMin = INT64_MIN, kMax = INT64_MAX;
  struct Case {
    const char* condition;
    std::int64_t a, b;
    const char* error;  // nullptr: no error
  };
  const Case cases[] = {
      {"a + b > 0", kMax, 1, "integer overflow: 9223372036854775807 + 1"},
      {"a - b < 0", kMin, 1, "integer overflow: -9223372036854775808 - 1"},
      {"a * b > 0", kMax / 2 + 1, 2, "integer overflow"},
      {"-a > 0", kMin, 0, "integer overflow: -(-9223372036854775808)"},
      {"a % b == 0", 5, 0, "modulo by zero"},
      {"a / b > 0", 5, 0, "division by zero"},
      {"a % b == 0", kMin, -1, nullptr},  // mathematically 0; the hardware division traps
      {"a + b == 9223372036854775807", kMax - 1, 1, nullptr},
      {"a * b < 0", kMin / 2, 2, nullptr},  // exactly INT64_MIN
  };
  for (const Case& k : cases) {
    CAPTURE(k.condition, k.a, k.b);
    auto r = run_ints(k.condition, k.a, k.b, true);
    if (k.error) {
      REQUIRE(r.error);
      CHECK_THAT(r.error->message, Catch::Contains(k.error));
      CHECK(r.error->range.valid());  // at the operator
      // Not strict: the error fails the start block's assert, and the explanation says why.
      r = run_ints(k.condition, k.a, k.b, false);
      CHECK_FALSE(r.error);
      REQUIRE(r.explanation);
      CHECK(r.explanation->failures.at(0).message.find(k.error) != std::string::npos);
    } else {
      CHECK_FALSE(r.error);
      CHECK(r.ok);
    }
  }
}

TEST_CASE("a depth budget beyond the documented maximum is refused") {
  auto c = test::compile("grammar g\nterminal x\nstart S\nS -> x (1.0)\n");
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.limits.max_depth = runtime::Limits::kMaxDepth + 1;
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("outside [0, 20000]"));
  o.limits.max_depth = runtime::Limits::kMaxDepth;
  CHECK(runtime::run(*c->exe, o).ok);
}

TEST_CASE("10^6 nested productions end in a clean error at the maximum depth") {
  // A -> A nests once per level until n reaches 10^6; the budget stops it at 20,000.
  auto c = test::compile(nested_chain(1000000));
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.limits.max_depth = runtime::Limits::kMaxDepth;
  o.limits.max_steps = 100'000'000;
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("within the depth budget of 20000") &&
                                   Catch::Contains("the cycle A -> A repeats"));
}

TEST_CASE("a result 9,990 levels deep prints, walks and frees without recursion") {
  auto c = test::compile(nested_chain(9990));
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.limits.max_depth = 10000;
  o.limits.max_steps = 100'000'000;
  o.memoise = false;
  // Only the chain that goes all the way down succeeds (y needs n >= 9990).
  std::size_t deepest = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    o.seed = seed;
    auto r = runtime::run(*c->exe, o);
    REQUIRE(r.ok);
    std::size_t depth = 0;
    for (const runtime::TreeNode* n = r.tree.get(); n && !n->children.empty();
         n = n->children.back().get())
      ++depth;
    deepest = std::max(deepest, depth);
    std::string text = runtime::format_tree(*c->exe, *r.tree);
    // One line per node, none longer than the indentation cap allows.
    std::size_t lines = 0, longest = 0, begin = 0;
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') {
        ++lines;
        longest = std::max(longest, i - begin);
        begin = i + 1;
      }
    CHECK(lines == depth + 1);
    CHECK(longest < 200);
    std::string json = runtime::run_json(*c->exe, r, seed, nullptr);
    CHECK(json.find("\"tree\":") != std::string::npos);
  }
  CHECK(deepest == 9992);  // S, then A with n = 0 … 9990, each with one child
}

TEST_CASE("keyword capacity: how many targets of a key a grammar can hand over") {
  auto c = test::compile(R"(grammar cap
use sequencing
terminal take { keywords = ["screw"] }
terminal rest
start S
S -> T T (0.5) | T T T (0.5)
T -> take rest (0.5) | rest (0.5)
)");
  REQUIRE(c->exe);
  // At most 3 'take's (S -> T T T, each T -> take rest); 'spoon' is nobody's keyword.
  CHECK(runtime::keyword_capacity(*c->exe, "screw") == 3);
  CHECK(runtime::keyword_capacity(*c->exe, "spoon") == 0);
  runtime::Value targets = runtime::Value::make_map();
  targets.at_key("screw") = runtime::Value::make_list();
  targets.at_key("spoon") = runtime::Value::make_list();
  CHECK(runtime::unknown_target_keys(*c->exe, targets) == std::vector<std::string>{"spoon"});
  auto rec = test::compile(R"(grammar rec
use sequencing
terminal take { keywords = ["screw"] }
start S
S -> take S (0.5) | take (0.5)
)");
  REQUIRE(rec->exe);
  CHECK_FALSE(runtime::keyword_capacity(*rec->exe, "screw"));  // unbounded
}

TEST_CASE("left and mutual recursion with a way out lower and run, and are not reported") {
  // P -> P close | Q, Q -> P open | open: the language is `open` followed by any word over
  // {close, open}; P evaluates P first, before anything can fail.
  auto c = test::compile(
      "grammar p\nterminal close, open\nstart S\nS -> P (1.0)\n"
      "P -> P close (0.5) | Q (0.5)\nQ -> P open (0.5) | open (0.5)\n");
  REQUIRE(c->exe);
  CHECK(c->errors.find("endless recursion") == std::string::npos);
  std::size_t longest = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    runtime::RunOptions o;
    o.seed = seed;
    auto r = runtime::run(*c->exe, o);
    REQUIRE(r.ok);
    auto word = runtime::leaves(*r.tree);
    REQUIRE(c->exe->symbols[word.front()->symbol].name == "open");
    longest = std::max(longest, word.size());
  }
  // P(length 1) = 1/4 (P -> Q -> open), P(length 2) = 1/8 + 1/16: P(length >= 3) = 9/16 per run.
  CHECK(longest >= 3);
}

TEST_CASE("run_on_stack runs on the calling thread when its stack has the room", "[runtime]") {
  // On a std::thread, whose stack is glibc's default (at most a few MiB), not the main thread's;
  // the results are checked on the main thread (Catch2 assertions are not thread-safe).
  bool small_ran = false, small_inline = false, big_ran = false, big_inline = true;
  bool rethrown = false;
  std::thread([&] {
    const std::thread::id caller = std::this_thread::get_id();
    // 64 KiB: any thread's stack has that much room below this frame.
    small_ran = runtime::run_on_stack(std::size_t{64} * 1024,
                                      [&] { small_inline = std::this_thread::get_id() == caller; });
    // 1 GiB is more than that stack: a thread of its own, which rethrows what it throws.
    const std::size_t big = std::size_t{1} << 30;
    big_ran =
        runtime::run_on_stack(big, [&] { big_inline = std::this_thread::get_id() == caller; });
    try {
      runtime::run_on_stack(big, [] { throw std::runtime_error("x"); });
    } catch (const std::runtime_error&) {
      rethrown = true;
    }
  }).join();
  CHECK(small_ran);
  CHECK(small_inline);
  CHECK(big_ran);
  CHECK_FALSE(big_inline);
  CHECK(rethrown);
}
