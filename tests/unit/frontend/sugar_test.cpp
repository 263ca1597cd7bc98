// SPDX-License-Identifier: Apache-2.0
// Repetition, options and groups (frontend/desugar.cpp, ir/printer_sugar.cpp): the desugared
// rules give the closed-form string probabilities and the same language as the grammar written
// out by hand, the generated rules have their documented names, and fmt writes the sugar back.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "compile_helper.hpp"
#include "grammar/earley.hpp"
#include "grammar/sampler.hpp"
#include "ir/printer.hpp"
#include "ir/printer_sugar.hpp"

using namespace mpg;

namespace {

/// The compiled program of `text`; a diagnostic fails the test.
std::unique_ptr<test::Compiled> compile_ok(const std::string& text) {
  auto c = test::compile(text);
  INFO(c->messages());
  REQUIRE(c->program);
  return c;
}

grammar::CompiledGrammar engine(const ir::Program& p) {
  auto g = grammar::CompiledGrammar::compile(p.symbols, p.grammar);
  REQUIRE(g);
  return std::move(*g);
}

/// p(words | G) by the Earley parser, 0 outside the language.
double probability(const test::Compiled& c, const std::vector<std::string>& words) {
  const grammar::CompiledGrammar g = engine(*c.program);
  ir::Sequence seq;
  for (const std::string& w : words) seq.push_back(*c.program->symbols.find(w));
  grammar::ParseWorkspace ws;
  const grammar::ParseResult r = grammar::parse(g, seq, ws);
  return r.ok ? std::exp(r.log_prob) : 0.0;
}

std::vector<std::string> repeat(const std::string& word, int n) {
  return std::vector<std::string>(static_cast<std::size_t>(n), word);
}

std::vector<std::string> join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

constexpr const char* kHeader = "grammar g\nterminal a, b, c\nstart S\n";

}  // namespace

TEST_CASE("a+ gives p(a^n) = p^(n-1) (1 - p), as the grammar written by hand", "[sugar]") {
  auto sugar = compile_ok(std::string(kHeader) + "S -> a+[0.7] (1.0)\n");
  auto hand = compile_ok(std::string(kHeader) + "S -> A (1.0)\nA -> a A (0.7) | a (0.3)\n");
  for (int n = 1; n <= 8; ++n) {
    const double expected = std::pow(0.7, n - 1) * 0.3;
    CHECK(probability(*sugar, repeat("a", n)) == Approx(expected).epsilon(1e-12));
    CHECK(probability(*hand, repeat("a", n)) == Approx(expected).epsilon(1e-12));
  }
  CHECK(probability(*sugar, {"b"}) == 0.0);
  // The same language and distribution: the same sequences for the same seed, since both
  // grammars choose with the same probabilities in the same order.
  auto x = grammar::sample(engine(*sugar->program), 2000, 11);
  auto y = grammar::sample(engine(*hand->program), 2000, 11);
  REQUIRE(x);
  REQUIRE(y);
  CHECK(*x == *y);
  // The mean length of a geometric repetition is 1 / (1 - p).
  double mean = 0.0;
  for (const ir::Sequence& s : *x) mean += static_cast<double>(s.size()) / 2000.0;
  CHECK(mean == Approx(1.0 / 0.3).epsilon(0.05));
}

TEST_CASE("X*, X? and groups take their documented probabilities", "[sugar]") {
  // a*[0.6]: p(b a^n) = 0.6^n 0.4 for n >= 0.
  auto star = compile_ok(std::string(kHeader) + "S -> b a*[0.6] (1.0)\n");
  for (int n = 0; n <= 5; ++n)
    CHECK(probability(*star, join({"b"}, repeat("a", n))) ==
          Approx(std::pow(0.6, n) * 0.4).epsilon(1e-12));
  // a?[0.3] between b and c.
  auto opt = compile_ok(std::string(kHeader) + "S -> b a?[0.3] c (1.0)\n");
  CHECK(probability(*opt, {"b", "a", "c"}) == Approx(0.3).epsilon(1e-12));
  CHECK(probability(*opt, {"b", "c"}) == Approx(0.7).epsilon(1e-12));
  // A repeated group: (a b (0.3) | c (0.7))+[0.4].
  auto group = compile_ok(std::string(kHeader) + "S -> (a b (0.3) | c (0.7))+[0.4] (1.0)\n");
  CHECK(probability(*group, {"c"}) == Approx(0.7 * 0.6).epsilon(1e-12));
  CHECK(probability(*group, {"a", "b", "c"}) == Approx(0.3 * 0.4 * 0.7 * 0.6).epsilon(1e-12));
  // The defaults: 0.5 for the operators, alternatives without a probability share the rest.
  auto defaults = compile_ok(std::string(kHeader) + "S -> (a | b | c) c? (0.5) | a+ b (0.5)\n");
  CHECK(probability(*defaults, {"b", "c"}) == Approx(0.5 / 3 * 0.5).epsilon(1e-12));
  CHECK(probability(*defaults, {"a"}) == Approx(0.5 / 3 * 0.5 + 0.5 * 0.0).margin(1e-15));
  CHECK(probability(*defaults, {"a", "a", "b"}) == Approx(0.5 * 0.5 * 0.5).epsilon(1e-12));
  // An alternative's own probability multiplies its expansions.
  auto shared = compile_ok(std::string(kHeader) + "S -> a b? (0.4) | c (0.6)\n");
  CHECK(probability(*shared, {"a"}) == Approx(0.4 * 0.5).epsilon(1e-12));
  CHECK(probability(*shared, {"a", "b"}) == Approx(0.4 * 0.5).epsilon(1e-12));
}

TEST_CASE("generated rules have deterministic, collision-free names", "[sugar]") {
  auto c = compile_ok(
      "grammar g\nterminal a, b, a_PLUS\nstart S\n"
      "S -> a+ a_PLUS (0.5) | (a | b)+[0.7] (0.25) | a+[0.7] (0.25)\n");
  const ir::SymbolTable& s = c->program->symbols;
  CHECK(s.find("a_PLUS_2"));  // a+ at 0.5: a_PLUS is the user's terminal
  CHECK(s.find("a_PLUS_3"));  // a+ at 0.7 is a repetition of its own
  CHECK(s.find("S_G1"));
  CHECK(s.find("S_G1_PLUS"));
  CHECK(c->program->grammar.rules.size() == 5);
}

TEST_CASE("fmt writes the sugar back and is idempotent", "[sugar]") {
  const std::string loose =
      "grammar g\nterminal a, b, c\nstart S\n"
      "S -> a+ b? (0.6) // first\n | ( a b|c (0.25) )*[0.3] c\n"
      "T -> (a (b | c)?)+[0.7] (1.0)\n";
  auto once = test::compile(loose);
  INFO(once->messages());
  REQUIRE(once->program);
  const std::string printed = ir::print_mpg(*once->program);
  CHECK(printed ==
        "grammar g\n\nterminal a, b, c\n\nstart S\n\n"
        "S -> a+[0.5] b?[0.5] (0.6) // first\n"
        "   | (a b (0.75) | c (0.25))*[0.3] c (0.4)\n"
        "T -> (a (b (0.5) | c (0.5))?[0.5] (1.0))+[0.7] (1.0)\n");
  auto twice = compile_ok(printed);
  CHECK(ir::print_mpg(*twice->program) == printed);
  CHECK(twice->program->grammar == once->program->grammar);
}

TEST_CASE("re-estimated probabilities print through the sugar, or as plain rules", "[sugar]") {
  auto c = compile_ok(std::string(kHeader) + "S -> a+[0.7] b?[0.5] (1.0)\n");
  ir::Program& p = *c->program;
  ir::Rule* plus = p.grammar.find_rule(*p.symbols.find("a_PLUS"));
  REQUIRE(plus);
  plus->productions[0].log_prob = std::log(0.8);
  plus->productions[1].log_prob = std::log(0.2);
  ir::Rule* start = p.grammar.find_rule(p.grammar.start);
  start->productions[0].log_prob = std::log(0.25);  // a_PLUS b
  start->productions[1].log_prob = std::log(0.75);  // a_PLUS
  CHECK(ir::print_mpg(p).find("S -> a+[0.8] b?[0.25] (1.0)\n") != std::string::npos);
  // A repetition whose two productions no longer sum to 1 cannot be written as `a+`.
  plus->productions[1].log_prob = std::log(0.5);
  const std::string plain = ir::print_mpg(p);
  CHECK(plain.find("a_PLUS -> a a_PLUS (0.8)\n") != std::string::npos);
  CHECK(plain.find("S -> a_PLUS b (0.25)\n") != std::string::npos);
}

TEST_CASE("a plain repetition rule prints as X+ once recorded, as the inducer's do", "[sugar]") {
  // ITEMS -> item ITEMS (0.6) | item (0.4), written in the other order and used by S: printed as
  // item+[0.6] inside S, and the rule itself left out. Not the start, nor `T`'s two-item rule.
  auto plain = compile_ok(
      "grammar g\nterminal open, item, close\nstart S\n"
      "S -> open ITEMS close (1.0)\nITEMS -> item (0.4) | item ITEMS (0.6)\n");
  ir::Program p = *plain->program;
  ir::sugar_repetitions(p);
  const std::string printed = ir::print_mpg(p);
  CHECK(printed ==
        "grammar g\n\nterminal open, item, close\n\nstart S\n\n"
        "S -> open item+[0.6] close (1.0)\n");
  // Read back, the string probabilities are those of the plain grammar: p(open item^n close)
  // = 0.6^(n-1) 0.4.
  auto back = compile_ok(printed);
  for (int n = 1; n <= 6; ++n)
    CHECK(probability(*back, join(join({"open"}, repeat("item", n)), {"close"})) ==
          Approx(std::pow(0.6, n - 1) * 0.4));
  // A start rule of that shape stays as it is: nothing to record.
  auto start = compile_ok("grammar g\nterminal a\nstart S\nS -> a S (0.5) | a (0.5)\n");
  ir::Program q = *start->program;
  ir::sugar_repetitions(q);
  CHECK(q.sugar.empty());
}

TEST_CASE("round_probabilities rounds the written numbers, each rule summing to 1", "[sugar]") {
  // A fit of S -> a b?[p] (ρ) | c (1 - ρ) from 3 × `a b`, 1 × `a`, 3 × `c`: ρ = 4/7, p = 3/4.
  // At 4 digits the written numbers are 0.5714, 0.4286 (4/7 = 0.571428…: floors 5714 and 4285,
  // the missing unit to the larger remainder, 3/7's .71) and 0.75; the expansions are their
  // products, so the sugar stays.
  auto c = compile_ok(std::string(kHeader) + "S -> a b?[0.5] (0.5)\n   | c (0.5)\n");
  ir::Program& p = *c->program;
  ir::Rule* start = p.grammar.find_rule(p.grammar.start);
  REQUIRE(start->productions.size() == 3);
  start->productions[0].log_prob = std::log(3.0 / 7.0);  // a b
  start->productions[1].log_prob = std::log(1.0 / 7.0);  // a
  start->productions[2].log_prob = std::log(3.0 / 7.0);  // c
  ir::round_probabilities(p, 4);
  const std::string printed = ir::print_mpg(p);
  CHECK(printed.find("S -> a b?[0.75] (0.5714)\n   | c (0.4286)\n") != std::string::npos);
  CHECK(std::exp(start->productions[0].log_prob) == Approx(0.5714 * 0.75).epsilon(1e-12));
  CHECK(std::exp(start->productions[1].log_prob) == Approx(0.5714 * 0.25).epsilon(1e-12));
  // Read back, it is the same grammar.
  auto back = compile_ok(printed);
  CHECK(probability(*back, {"a", "b"}) == Approx(0.5714 * 0.75).epsilon(1e-12));
  CHECK(probability(*back, {"c"}) == Approx(0.4286).epsilon(1e-12));

  // Plain rules: thirds become 0.3334, 0.3333, 0.3333 (equal remainders: the unit to the first).
  auto thirds = compile_ok(std::string(kHeader) + "S -> a (0.2) | b (0.3) | c (0.5)\n");
  ir::Program& q = *thirds->program;
  for (ir::Production& pr : q.grammar.find_rule(q.grammar.start)->productions)
    pr.log_prob = std::log(1.0 / 3.0);
  ir::round_probabilities(q, 4);
  CHECK(ir::print_mpg(q).find("S -> a (0.3334)\n   | b (0.3333)\n   | c (0.3333)\n") !=
        std::string::npos);
  // No probability rounds to 0: 10^-6 becomes 0.0001 (one unit). The others, 4999.995 units
  // each, floor to 4999; the one unit missing goes to the first of the equal remainders.
  for (std::size_t k = 0; k < 3; ++k)
    q.grammar.find_rule(q.grammar.start)->productions[k].log_prob =
        std::log(k == 0 ? 1e-6 : (1.0 - 1e-6) / 2.0);
  ir::round_probabilities(q, 4);
  CHECK(ir::print_mpg(q).find("S -> a (0.0001)\n   | b (0.5)\n   | c (0.4999)\n") !=
        std::string::npos);
}
