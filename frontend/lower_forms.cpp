// SPDX-License-Identifier: Apache-2.0
// Typing of the expression forms whose result type follows from their operands (frontend/): the
// conditional, list and map literals, the unary operators, and the pure builtins min and max
// over numbers, range, and append and remove, which give a new list. The checker works these
// types out here rather than from a declared signature.
#include <fmt/format.h>

#include "frontend/checker.hpp"

namespace mpg::frontend {

bool is_pure_builtin(std::string_view name) {
  return name == "min" || name == "max" || name == "range" || name == "append" || name == "remove";
}

ir::TypeId StatementLowering::pure_builtin_type(const ast::Expr& e,
                                                const std::vector<ir::ExprId>& args,
                                                const Scope& scope) {
  auto& types = program_.types;
  const std::string name(e.text);
  std::size_t arity = name == "range" ? 1 : 2;
  auto fail = [&](SourceRange r, std::string msg) {
    if (!scope.template_mode) diagnostics_.error(r, std::move(msg));
    return ir::kErrorType;
  };
  if (args.size() != arity)
    return fail(e.range, fmt::format("{}() takes {} argument{}, not {}", name, arity,
                                     arity == 1 ? "" : "s", args.size()));
  std::vector<ir::TypeId> t;
  t.reserve(args.size());
  for (ir::ExprId a : args) t.push_back(program_.exprs[a].type);
  for (ir::TypeId x : t)
    if (x == ir::kErrorType) return ir::kErrorType;
  for (std::size_t i = 0; i < args.size(); ++i)
    if (program_.exprs[args[i]].kind == ir::ExprKind::Symbol)
      return fail(e.args[i]->range, fmt::format("{}() takes values, not symbols", name));
  if (name == "range") {
    if (t[0] != ir::kIntType)
      return fail(e.args[0]->range,
                  fmt::format("range() takes an int, not '{}'", types.name(t[0])));
    return types.list_of(ir::kIntType);
  }
  if (name == "min" || name == "max") {
    for (std::size_t i = 0; i < 2; ++i)
      if (!types.is_numeric(t[i]))
        return fail(e.args[i]->range, fmt::format("{}() takes numbers (int or number), not '{}'",
                                                  name, types.name(t[i])));
    return t[0] == ir::kIntType && t[1] == ir::kIntType ? ir::kIntType : ir::kNumberType;
  }
  // append(l, x) and remove(l, x): a list and a value its elements can hold.
  ir::TypeKind k = types.kind(t[0]);
  if (k != ir::TypeKind::List && k != ir::TypeKind::EmptyList)
    return fail(e.args[0]->range,
                fmt::format("{}() takes a list first, not '{}'", name, types.name(t[0])));
  if (k == ir::TypeKind::List) {
    if (!types.assignable(t[1], types.elem(t[0])))
      return fail(e.args[1]->range,
                  fmt::format("{}() on a '{}' needs an element of type '{}', not '{}'", name,
                              types.name(t[0]), types.name(types.elem(t[0])), types.name(t[1])));
    return t[0];
  }
  if (name == "remove") return ir::kEmptyListType;
  ir::TypeKind xk = types.kind(t[1]);
  if (xk == ir::TypeKind::EmptyList || xk == ir::TypeKind::EmptyMap)
    return fail(e.args[1]->range,
                "append([], …) needs an element whose type is known, not an "
                "empty list or map");
  return types.list_of(t[1]);
}

ir::ExprId StatementLowering::lower_cond(const ast::Expr& e, Scope& scope) {
  auto& types = program_.types;
  ir::ExprId test = lower_expr(*e.args[0], scope);
  ir::ExprId then = lower_expr(*e.args[1], scope);
  ir::ExprId otherwise = lower_expr(*e.args[2], scope);
  ir::TypeId tc = program_.exprs[test].type, ta = program_.exprs[then].type,
             tb = program_.exprs[otherwise].type;
  if (tc != ir::kErrorType && tc != ir::kBoolType && !scope.template_mode)
    diagnostics_.error(e.args[0]->range,
                       fmt::format("the condition of 'if' is a bool, not '{}'", types.name(tc)));
  // The branches have one type: the wider when one fits the other (int and number, [] and a list).
  ir::TypeId result = ir::kErrorType;
  if (ta == ir::kErrorType || tb == ir::kErrorType)
    result = ir::kErrorType;
  else if (types.assignable(ta, tb))
    result = tb;
  else if (types.assignable(tb, ta))
    result = ta;
  else if (!scope.template_mode)
    diagnostics_.error(e.range, fmt::format("the branches of 'if' have different types: '{}' "
                                            "after 'then', '{}' after 'else'",
                                            types.name(ta), types.name(tb)));
  ir::ExprId id = make(ir::ExprKind::Cond, result, e.range);
  program_.exprs[id].args = {test, then, otherwise};
  return id;
}

// A list or map literal: its element type is the widest of its elements'; map keys are strings.
ir::ExprId StatementLowering::lower_collection(const ast::Expr& e, Scope& scope) {
  auto& types = program_.types;
  bool is_map = e.kind == ast::ExprKind::Map;
  std::vector<ir::ExprId> args;
  ir::TypeId elem = ir::kErrorType;
  bool have_elem = false;
  for (std::size_t i = 0; i < e.args.size(); ++i) {
    ir::ExprId a = lower_expr(*e.args[i], scope);
    args.push_back(a);
    ir::TypeId t = program_.exprs[a].type;
    if (is_map && i % 2 == 0) {
      if (t != ir::kStringType && t != ir::kErrorType)
        diagnostics_.error(e.args[i]->range,
                           fmt::format("map keys are strings, not '{}'", types.name(t)));
      continue;
    }
    if (t == ir::kErrorType) continue;
    if (!have_elem) {
      elem = t;
      have_elem = true;
    } else if (types.assignable(t, elem)) {
    } else if (types.assignable(elem, t)) {
      elem = t;
    } else {
      diagnostics_.error(e.args[i]->range,
                         fmt::format("{} elements have different types: '{}' and '{}'",
                                     is_map ? "map" : "list", types.name(elem), types.name(t)));
    }
  }
  ir::TypeId type = !have_elem ? (e.args.empty() ? (is_map ? ir::kEmptyMapType : ir::kEmptyListType)
                                                 : ir::kErrorType)
                    : is_map   ? types.map_of(elem)
                               : types.list_of(elem);
  ir::ExprId id = make(is_map ? ir::ExprKind::Map : ir::ExprKind::List, type, e.range);
  program_.exprs[id].args = std::move(args);
  return id;
}

// `not A` on a bool, `-A` on a number or a point.
ir::ExprId StatementLowering::lower_unary(const ast::Expr& e, Scope& scope) {
  auto& types = program_.types;
  ir::ExprId a = lower_expr(*e.args[0], scope);
  ir::TypeId t = program_.exprs[a].type;
  auto op = static_cast<ir::UnaryOp>(e.op);
  ir::TypeId result = t;
  if (t != ir::kErrorType) {
    bool ok =
        op == ir::UnaryOp::Not ? t == ir::kBoolType : (types.is_numeric(t) || t == ir::kPointType);
    if (!ok) {
      diagnostics_.error(e.range, fmt::format("'{}' cannot be applied to a value of type '{}'",
                                              op == ir::UnaryOp::Not ? "not" : "-", types.name(t)));
      result = ir::kErrorType;
    }
  }
  ir::ExprId id = make(ir::ExprKind::Unary, result, e.range);
  program_.exprs[id].op = e.op;
  program_.exprs[id].args = {a};
  return id;
}

}  // namespace mpg::frontend
