// SPDX-License-Identifier: Apache-2.0
// Unit tests of the PEGTL grammar and the AST it builds (frontend/).
#include <catch2/catch.hpp>
#include <tao/pegtl/contrib/analyze.hpp>

#include "frontend/parser.hpp"
#include "frontend/parser_grammar.hpp"

using namespace mpg;

TEST_CASE("the grammar has no infinite loops or left recursion") {
  CHECK(tao::pegtl::analyze<frontend::peg::file>(-1) == 0);
}

namespace {
std::optional<frontend::ast::File> parse_text(const std::string& text, Diagnostics& d) {
  static SourceManager sources;
  FileId id = sources.add("p.mpg", text);
  return frontend::parse(sources, id, d);
}
}  // namespace

TEST_CASE("rules, alternatives, probabilities and blocks become AST nodes") {
  Diagnostics d;
  auto f = parse_text(
      "grammar g\nterminal a, b { keywords = [\"x\"] }\nS -> a S b (0.3) { assert S[1].n > 0 }\n"
      "  | a b (0.7)\nT -> a\n",
      d);
  REQUIRE(f);
  CHECK(f->name.text == "g");
  REQUIRE(f->terminals.size() == 1);
  CHECK(f->terminals[0].symbols.size() == 2);
  CHECK(f->terminals[0].values.size() == 1);
  REQUIRE(f->rules.size() == 2);
  const auto& s = f->rules[0];
  REQUIRE(s.alternatives.size() == 2);
  CHECK(s.alternatives[0].symbols.size() == 3);
  CHECK(*s.alternatives[0].probability == Approx(0.3));
  CHECK(s.alternatives[0].block.size() == 1);
  CHECK(s.alternatives[0].block[0].kind == frontend::ast::StmtKind::Assert);
  CHECK_FALSE(f->rules[1].alternatives[0].probability.has_value());
}

TEST_CASE("operators bind by precedence and associate to the left") {
  Diagnostics d;
  auto f = parse_text("grammar g\nS -> a (1.0) { x = 1 - 2 - 3 * 4 }\n", d);
  REQUIRE(f);
  const auto& stmt = f->rules[0].alternatives[0].block[0];
  REQUIRE(stmt.kind == frontend::ast::StmtKind::Assign);
  const auto& top = *stmt.value;  // (1 - 2) - (3 * 4)
  REQUIRE(top.kind == frontend::ast::ExprKind::Binary);
  CHECK(static_cast<ir::BinaryOp>(top.op) == ir::BinaryOp::Sub);
  CHECK(top.args[0]->kind == frontend::ast::ExprKind::Binary);
  CHECK(static_cast<ir::BinaryOp>(top.args[1]->op) == ir::BinaryOp::Mul);
}

TEST_CASE("keywords are not identifiers, but may prefix them") {
  Diagnostics d;
  CHECK_FALSE(parse_text("grammar g\nterminal in\n", d));
  Diagnostics ok;
  auto f = parse_text("grammar g\nterminal input, format\nS -> input format (1.0)\n", ok);
  REQUIRE(f);
  CHECK(f->terminals[0].symbols[1].text == "format");
}

TEST_CASE("comments are kept with their positions") {
  Diagnostics d;
  auto f = parse_text("grammar g // trailing\n/* block */\n// own line\nS -> a (1.0)\n", d);
  REQUIRE(f);
  REQUIRE(f->comments.size() == 3);
  CHECK_FALSE(f->comments[0].own_line);
  CHECK(f->comments[1].own_line);
  CHECK(f->comments[2].text == "// own line");
}

TEST_CASE("syntax errors carry a position; nesting is bounded") {
  Diagnostics d;
  CHECK_FALSE(parse_text("grammar g\nS -> a (0.5\n", d));
  REQUIRE(d.all().size() == 1);
  CHECK(d.all()[0].message == "expected ')'");
  Diagnostics deep;
  std::string text = "grammar g\nS -> a (1.0) { x = " + std::string(5000, '(') + "1" +
                     std::string(5000, ')') + " }\n";
  CHECK_FALSE(parse_text(text, deep));
  CHECK(deep.all()[0].message.find("nesting is too deep") == 0);
  Diagnostics nul;
  CHECK_FALSE(parse_text(std::string("grammar g\n\0", 11), nul));
  CHECK(nul.all()[0].message.find("NUL") != std::string::npos);
}

TEST_CASE("repetitions, options and groups become items; (p) after them is the alternative's") {
  Diagnostics d;
  auto f = parse_text(
      "grammar g\nS -> a+ (0.4) | (b c (0.3) | 'q-x')*[0.2] d?[0.9] (0.6) { assert true }\n", d);
  REQUIRE(f);
  REQUIRE(f->rules.size() == 1);
  const auto& alts = f->rules[0].alternatives;
  REQUIRE(alts.size() == 2);
  REQUIRE(alts[0].items.size() == 1);
  CHECK(alts[0].items[0].repeat == frontend::ast::Repeat::Plus);
  CHECK(!alts[0].items[0].repeat_probability);
  CHECK(*alts[0].probability == Approx(0.4));  // `a+ (0.4)`: the alternative's probability
  const auto& items = alts[1].items;
  REQUIRE(items.size() == 2);
  REQUIRE(items[0].group.size() == 2);
  CHECK(items[0].group[0].items.size() == 2);
  CHECK(*items[0].group[0].probability == Approx(0.3));
  CHECK(!items[0].group[1].probability);
  CHECK(items[0].group[1].items[0].symbol.text == "q-x");
  CHECK(items[0].repeat == frontend::ast::Repeat::Star);
  CHECK(*items[0].repeat_probability == Approx(0.2));
  CHECK(items[1].repeat == frontend::ast::Repeat::Optional);
  CHECK(*items[1].repeat_probability == Approx(0.9));
  CHECK(*alts[1].probability == Approx(0.6));
  CHECK(alts[1].has_block);
  // Every symbol named, groups included, in source order (what the editors index).
  std::vector<std::string> names;
  for (const auto& n : alts[1].symbols) names.push_back(n.text);
  CHECK(names == std::vector<std::string>{"b", "c", "q-x", "d"});
}

TEST_CASE("bad repetitions and groups are positioned syntax errors") {
  const std::pair<const char*, const char*> cases[] = {
      {"grammar g\nS -> a+[x]\n", "expected a probability such as [0.5]"},
      {"grammar g\nS -> (a | b\n", "expected '|' or ')' to close the group"},
      {"grammar g\nS -> (a | )\n", "expected the symbols of an alternative of the group"},
      {"grammar g\nS -> a++\n", "expected a declaration"},
      {"grammar g\nS -> a+[0.5\n", "expected ']'"},
  };
  for (const auto& [text, message] : cases) {
    Diagnostics d;
    INFO(text);
    CHECK(!parse_text(text, d));
    REQUIRE(d.all().size() == 1);
    CHECK(d.all()[0].message.find(message) != std::string::npos);
  }
}

TEST_CASE("x not in l is one comparison, and not x in l negates the comparison") {
  Diagnostics d;
  auto f = parse_text("grammar g\nS -> a (1.0) { x = y not in l; z = not y in l }\n", d);
  REQUIRE(f);
  const auto& block = f->rules[0].alternatives[0].block;
  REQUIRE(block.size() == 2);
  const auto& negated = *block[0].value;
  REQUIRE(negated.kind == frontend::ast::ExprKind::Binary);
  CHECK(static_cast<ir::BinaryOp>(negated.op) == ir::BinaryOp::NotIn);
  CHECK(negated.args[0]->text == "y");
  const auto& outer = *block[1].value;  // not (y in l)
  REQUIRE(outer.kind == frontend::ast::ExprKind::Unary);
  CHECK(static_cast<ir::UnaryOp>(outer.op) == ir::UnaryOp::Not);
  CHECK(static_cast<ir::BinaryOp>(outer.args[0]->op) == ir::BinaryOp::In);
  Diagnostics bad;
  CHECK_FALSE(parse_text("grammar g\nS -> a (1.0) { x = (y not l) }\n", bad));
}
