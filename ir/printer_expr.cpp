// SPDX-License-Identifier: Apache-2.0
// Canonical printing of expressions (ir/): precedence-aware, shortest round-trip numbers.
#include "ir/printer_expr.hpp"

#include <fmt/format.h>
#include <cmath>

namespace mpg::ir {

namespace {

// Binding strength: if < or < and < not < comparison < additive < multiplicative < unary < postfix.
// Each operand is printed at the least strength its position parses (see min_left, min_right),
// in parentheses when it binds more loosely.
int precedence(const Program& p, ExprId id) {
  const Expr& e = p.exprs[id];
  if (e.kind == ExprKind::Cond) return 0;
  if (e.kind == ExprKind::Unary) return static_cast<UnaryOp>(e.op) == UnaryOp::Not ? 3 : 7;
  if (e.kind != ExprKind::Binary) return 8;
  switch (static_cast<BinaryOp>(e.op)) {
    case BinaryOp::Or:
      return 1;
    case BinaryOp::And:
      return 2;
    case BinaryOp::Add:
    case BinaryOp::Sub:
      return 5;
    case BinaryOp::Mul:
    case BinaryOp::Div:
    case BinaryOp::Mod:
      return 6;
    default:
      return 4;
  }
}

constexpr const char* kBinary[] = {"+",  "-", "*",  "/",   "%",  "==", "!=",    "<",
                                   "<=", ">", ">=", "and", "or", "in", "not in"};

void print(const Program& p, ExprId id, const OccurrenceNamer& name, std::string& out);

void print_at(const Program& p, ExprId id, int min_prec, const OccurrenceNamer& name,
              std::string& out) {
  bool parens = precedence(p, id) < min_prec;
  if (parens) out += '(';
  print(p, id, name, out);
  if (parens) out += ')';
}

void print_list(const Program& p, const std::vector<ExprId>& args, const OccurrenceNamer& name,
                std::string& out) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i) out += ", ";
    print(p, args[i], name, out);
  }
}

void print(const Program& p, ExprId id, const OccurrenceNamer& name, std::string& out) {
  const Expr& e = p.exprs[id];
  switch (e.kind) {
    case ExprKind::Number:
      out += format_number(e.number);
      break;
    case ExprKind::Int:
      out += fmt::format("{}", e.integer);
      break;
    case ExprKind::Bool:
      out += e.integer ? "true" : "false";
      break;
    case ExprKind::String:
      out += quote(e.text);
      break;
    case ExprKind::List:
      out += '[';
      print_list(p, e.args, name, out);
      out += ']';
      break;
    case ExprKind::Map:
      out += '{';
      for (std::size_t i = 0; i + 1 < e.args.size(); i += 2) {
        if (i) out += ", ";
        print(p, e.args[i], name, out);
        out += ": ";
        print(p, e.args[i + 1], name, out);
      }
      out += '}';
      break;
    case ExprKind::Attr:
      out += name(e.index) + "." + e.text;
      break;
    case ExprKind::Var:
    case ExprKind::Param:
      out += e.text;
      break;
    case ExprKind::Symbol:
      out += name(e.index);
      break;
    case ExprKind::Call:
      out += e.text + "(";
      print_list(p, e.args, name, out);
      out += ')';
      break;
    case ExprKind::Unary:
      // `not` parses a comparison as its operand (`not x in l` is `not (x in l)`), but the
      // parentheses are kept so that it reads that way too; `-` takes a unary or postfix operand.
      out += static_cast<UnaryOp>(e.op) == UnaryOp::Not ? "not " : "-";
      print_at(p, e.args[0], static_cast<UnaryOp>(e.op) == UnaryOp::Not ? 5 : 7, name, out);
      break;
    case ExprKind::Binary: {
      int prec = precedence(p, id);
      // Left-associative; comparisons do not chain, so both sides bind tighter.
      print_at(p, e.args[0], prec == 4 ? 5 : prec, name, out);
      out += fmt::format(" {} ", kBinary[e.op]);
      print_at(p, e.args[1], prec + 1, name, out);
      break;
    }
    case ExprKind::Cond:
      // Any expression fits between the keywords; a conditional in the condition or after
      // `then` is parenthesised all the same, so that only `else if` chains read without them.
      out += "if ";
      print_at(p, e.args[0], 1, name, out);
      out += " then ";
      print_at(p, e.args[1], 1, name, out);
      out += " else ";
      print(p, e.args[2], name, out);
      break;
    case ExprKind::Index:
      print_at(p, e.args[0], 8, name, out);
      out += '[';
      print(p, e.args[1], name, out);
      out += ']';
      break;
  }
}

}  // namespace

std::string print_expr(const Program& program, ExprId e, const OccurrenceNamer& name) {
  std::string out;
  print(program, e, name, out);
  return out;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "(0.0 / 0.0)";
  if (std::isinf(value)) return value > 0 ? "1e999" : "-1e999";
  std::string s = fmt::format("{}", value);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else
      out += c;
  }
  return out + "\"";
}

}  // namespace mpg::ir
