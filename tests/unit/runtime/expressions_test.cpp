// SPDX-License-Identifier: Apache-2.0
// Unit tests of expression evaluation (runtime/interpreter.cpp, runtime/builtins.cpp): `not in`,
// the list and number builtins and the conditional, each value worked out by hand.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace mpg;

namespace {

/// The value of `expr` (of type `type`) assigned to a synthesized attribute of the start symbol,
/// printed by runtime::to_string; `l` is the list [3, 1, 3] and `m` the map {"k": 1}.
std::string value_of(const std::string& type, const std::string& expr) {
  std::string text = "grammar e\nterminal t\nattributes S {\n  synthesized v: " + type +
                     "\n  synthesized l: list<int>\n  synthesized m: map<int>\n}\nstart S\n"
                     "S -> t (1.0) {\n  S.l = [3, 1, 3]\n  S.m = {\"k\": 1}\n  S.v = " +
                     expr + "\n}\n";
  auto c = test::compile(text);
  INFO(c->errors);
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.seed = 1;
  o.sources = &c->sources;
  runtime::RunResult r = runtime::run(*c->exe, o);
  REQUIRE(r.ok);
  return runtime::to_string(r.tree->attributes[0], 6);
}

}  // namespace

TEST_CASE("not in is the negation of in, for lists and map keys") {
  CHECK(value_of("bool", "1 not in S.l") == "false");
  CHECK(value_of("bool", "2 not in S.l") == "true");
  CHECK(value_of("bool", "\"k\" not in S.m") == "false");
  CHECK(value_of("bool", "\"j\" not in S.m") == "true");
  CHECK(value_of("bool", "2 not in []") == "true");
  CHECK(value_of("bool", "not 1 in S.l") == "false");  // not (1 in S.l)
  CHECK(value_of("bool", "1 + 1 not in S.l and true") == "true");
}

TEST_CASE("min and max keep ints as ints and widen to number otherwise") {
  CHECK(value_of("int", "min(3, -2)") == "-2");
  CHECK(value_of("int", "max(3, -2)") == "3");
  CHECK(value_of("number", "min(1, 2.5)") == "1");
  CHECK(value_of("number", "max(1, 2.5)") == "2.5");
  CHECK(value_of("int", "max(S.l[0], len(S.l)) + min(0, S.l[1])") == "3");  // 3 + 0
}

TEST_CASE("range counts from 0, and append and remove give new lists") {
  CHECK(value_of("list<int>", "range(4)") == "[0, 1, 2, 3]");
  CHECK(value_of("list<int>", "range(0)") == "[]");
  CHECK(value_of("list<int>", "range(-3)") == "[]");
  CHECK(value_of("list<int>", "append(S.l, 7)") == "[3, 1, 3, 7]");
  CHECK(value_of("list<int>", "append([], 7)") == "[7]");
  CHECK(value_of("list<int>", "remove(S.l, 3)") == "[1, 3]");  // the first 3 only
  CHECK(value_of("list<int>", "remove(S.l, 5)") == "[3, 1, 3]");
  CHECK(value_of("list<int>", "remove([], 5)") == "[]");
  // Pure: the argument is unchanged.
  CHECK(value_of("list<int>", "append(remove(S.l, 1), len(append(S.l, 0))) + S.l") ==
        "[3, 3, 4, 3, 1, 3]");
  CHECK(value_of("int", "len(range(5)) + range(5)[4]") == "9");
}

TEST_CASE("the conditional takes one branch, and branches of int and number give a number") {
  CHECK(value_of("int", "if 1 in S.l then 10 else 20") == "10");
  CHECK(value_of("int", "if 2 in S.l then 10 else 20") == "20");
  CHECK(value_of("number", "if true then 1 else 0.5") == "1");
  CHECK(value_of("number", "(if false then 1 else 0.5) * 4") == "2");
  CHECK(value_of("list<int>", "if len(S.l) > 5 then [] else S.l") == "[3, 1, 3]");
  // else-if chains, and a branch not taken is not evaluated (S.l[9] would fail the run).
  CHECK(value_of("int", "if S.l[0] == 1 then 1 else if S.l[0] == 3 then 3 else S.l[9]") == "3");
  CHECK(value_of("int", "if true then 0 else S.l[9]") == "0");
  CHECK(value_of("int", "1 + (if S.m[\"k\"] == 1 then 2 else 3) * 2") == "5");
}
