// SPDX-License-Identifier: Apache-2.0
// Printing expressions (ir/printer_expr.cpp) against parsing them (frontend/): for random
// expression trees, parse(print(e)) is the same tree and print → parse → print is a fixed point,
// so the printer keeps every parenthesis that changes the meaning.
#include <catch2/catch.hpp>
#include <random>

#include "frontend/parser.hpp"
#include "ir/printer_expr.hpp"

using namespace mpg;

namespace {

namespace ast = frontend::ast;

/// A random tree of at most `depth` levels over every operator and the conditional, with int
/// and name leaves.
ir::ExprId random_expr(ir::Program& p, std::mt19937& rng, int depth) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  ir::Expr e;
  int kind = depth <= 0 ? pick(2) : pick(9);
  auto child = [&] { return random_expr(p, rng, depth - 1); };
  switch (kind) {
    case 0:
      e.kind = ir::ExprKind::Int;
      e.integer = pick(10);
      break;
    case 1:
      e.kind = ir::ExprKind::Var;
      e.text = std::string(1, static_cast<char>('a' + pick(4)));
      break;
    case 2:
      e.kind = ir::ExprKind::Unary;
      e.op = static_cast<std::uint8_t>(pick(2));
      e.args = {child()};
      break;
    case 3:
      e.kind = ir::ExprKind::Index;
      e.args = {child(), child()};
      break;
    case 4:
      e.kind = ir::ExprKind::Call;
      e.text = "f";
      e.args = {child(), child()};
      break;
    case 5:
      e.kind = ir::ExprKind::Cond;
      e.args = {child(), child(), child()};
      break;
    default:
      e.kind = ir::ExprKind::Binary;
      e.op = static_cast<std::uint8_t>(pick(static_cast<int>(ir::BinaryOp::NotIn) + 1));
      e.args = {child(), child()};
      break;
  }
  p.exprs.push_back(std::move(e));
  return static_cast<ir::ExprId>(p.exprs.size() - 1);
}

/// The parsed tree, built again as IR (the subset random_expr makes).
ir::ExprId from_ast(ir::Program& p, const ast::Expr& a) {
  ir::Expr e;
  e.op = a.op;
  e.integer = a.integer;
  e.text = std::string(a.text);
  switch (a.kind) {
    case ast::ExprKind::Int:
      e.kind = ir::ExprKind::Int;
      break;
    case ast::ExprKind::Name:
      e.kind = ir::ExprKind::Var;
      break;
    case ast::ExprKind::Unary:
      e.kind = ir::ExprKind::Unary;
      break;
    case ast::ExprKind::Index:
      e.kind = ir::ExprKind::Index;
      break;
    case ast::ExprKind::Call:
      e.kind = ir::ExprKind::Call;
      break;
    case ast::ExprKind::Binary:
      e.kind = ir::ExprKind::Binary;
      break;
    case ast::ExprKind::Cond:
      e.kind = ir::ExprKind::Cond;
      break;
    default:
      FAIL("unexpected node kind " << static_cast<int>(a.kind));
  }
  for (const ast::Expr* c : a.args) e.args.push_back(from_ast(p, *c));
  p.exprs.push_back(std::move(e));
  return static_cast<ir::ExprId>(p.exprs.size() - 1);
}

/// Whether two IR trees have the same shape, operators and leaves.
bool same(const ir::Program& p, ir::ExprId x, const ir::Program& q, ir::ExprId y) {
  const ir::Expr& a = p.exprs[x];
  const ir::Expr& b = q.exprs[y];
  if (a.kind != b.kind || a.args.size() != b.args.size()) return false;
  if (a.kind == ir::ExprKind::Int && a.integer != b.integer) return false;
  if ((a.kind == ir::ExprKind::Var || a.kind == ir::ExprKind::Call) && a.text != b.text)
    return false;
  if ((a.kind == ir::ExprKind::Unary || a.kind == ir::ExprKind::Binary) && a.op != b.op)
    return false;
  for (std::size_t i = 0; i < a.args.size(); ++i)
    if (!same(p, a.args[i], q, b.args[i])) return false;
  return true;
}

std::string print(const ir::Program& p, ir::ExprId e) {
  return ir::print_expr(p, e, [](std::uint32_t) { return std::string("A"); });
}

}  // namespace

TEST_CASE("random expression trees print with the parentheses that keep their structure") {
  std::mt19937 rng(2512);
  SourceManager sources;
  for (int round = 0; round < 3000; ++round) {
    ir::Program p;
    ir::ExprId e = random_expr(p, rng, 1 + round % 5);
    std::string text = print(p, e);
    INFO(text);
    Diagnostics d;
    FileId id = sources.add("e.mpg", "grammar g\nS -> a (1.0) { x = " + text + " }\n");
    auto f = frontend::parse(sources, id, d);
    REQUIRE(f);
    ir::Program q;
    ir::ExprId back = from_ast(q, *f->rules[0].alternatives[0].block[0].value);
    CHECK(same(p, e, q, back));
    CHECK(print(q, back) == text);
  }
}

TEST_CASE("not keeps the parentheses around a comparison, and not in and if print as written") {
  SourceManager sources;
  auto reprint = [&](const std::string& text) {
    Diagnostics d;
    FileId id = sources.add("e.mpg", "grammar g\nS -> a (1.0) { x = " + text + " }\n");
    auto f = frontend::parse(sources, id, d);
    REQUIRE(f);
    ir::Program q;
    return print(q, from_ast(q, *f->rules[0].alternatives[0].block[0].value));
  };
  CHECK(reprint("not (x in l)") == "not (x in l)");
  CHECK(reprint("not x in l") == "not (x in l)");
  CHECK(reprint("x not in l") == "x not in l");
  CHECK(reprint("not (x not in l)") == "not (x not in l)");
  CHECK(reprint("(not x) == y") == "(not x) == y");
  CHECK(reprint("not a and not b") == "not a and not b");
  CHECK(reprint("not (a and b)") == "not (a and b)");
  CHECK(reprint("- (a + b) * -c") == "-(a + b) * -c");
  CHECK(reprint("a - (b - c)") == "a - (b - c)");
  CHECK(reprint("(a < b) == (c < d)") == "(a < b) == (c < d)");
  CHECK(reprint("(a + b)[0]") == "(a + b)[0]");
  CHECK(reprint("if a then b else if c then d else e") == "if a then b else if c then d else e");
  CHECK(reprint("if if a then b else c then d else e") == "if (if a then b else c) then d else e");
  CHECK(reprint("(if a then b else c) + 1") == "(if a then b else c) + 1");
  CHECK(reprint("if a then b else c + 1") == "if a then b else c + 1");
  CHECK(reprint("not (if a then b else c)") == "not (if a then b else c)");
  CHECK(reprint("f(if a then b else c, d)[if a then 0 else 1]") ==
        "f(if a then b else c, d)[if a then 0 else 1]");
}
