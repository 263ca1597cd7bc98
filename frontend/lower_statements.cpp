// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): types attribute statements and expressions and lowers
// them into ir::Program's arenas, resolving every attribute reference to a frame slot.
#include <fmt/format.h>
#include <algorithm>

#include "frontend/checker.hpp"
#include "ir/names.hpp"

namespace mpg::frontend {

using ir::TypeKind;

using ir::did_you_mean;

ir::ExprId StatementLowering::make(ir::ExprKind kind, ir::TypeId type, SourceRange r) {
  ir::Expr e;
  e.kind = kind;
  e.type = type;
  e.range = r;
  return program_.add(std::move(e));
}

ir::ExprId StatementLowering::error_expr(SourceRange r) {
  return make(ir::ExprKind::Int, ir::kErrorType, r);
}

ir::TypeId StatementLowering::resolve_type(const ast::Type& t, bool symbols_ok) {
  auto& types = program_.types;
  const std::string& n = t.name;
  bool generic = n == "list" || n == "map";
  if (generic != (t.elem != nullptr)) {
    diagnostics_.error(t.range, generic ? fmt::format("'{}' needs an element type: {}<T>", n, n)
                                        : fmt::format("type '{}' takes no arguments", n));
    return ir::kErrorType;
  }
  if (n == "number") return ir::kNumberType;
  if (n == "int") return ir::kIntType;
  if (n == "bool") return ir::kBoolType;
  if (n == "string") return ir::kStringType;
  if (n == "point") return ir::kPointType;
  if (n == "list") return types.list_of(resolve_type(*t.elem, false));
  if (n == "map") return types.map_of(resolve_type(*t.elem, false));
  if (n == "terminal" || n == "nonterminal") {
    if (symbols_ok) return n == "terminal" ? ir::kTerminalType : ir::kNonTerminalType;
    diagnostics_.error(t.range, fmt::format("'{}' is only allowed as a builtin parameter type", n));
    return ir::kErrorType;
  }
  diagnostics_.error(
      t.range,
      fmt::format("unknown type '{}'{}", n,
                  did_you_mean(n, {"number", "int", "bool", "string", "point", "list", "map"})));
  return ir::kErrorType;
}

std::string StatementLowering::occurrence_name(std::uint32_t occurrence, const Scope& scope) const {
  if (scope.scheme) {
    if (occurrence == scope.scheme_target) return scope.scheme->symbol_var.text;
    if (occurrence == 0) return scope.scheme->lhs_var.text;
  }
  ir::SymbolId sym = scope.occurrences[occurrence];
  const std::string& name = program_.symbols.name(sym);
  int count = 0, index = 0;
  for (std::uint32_t i = 0; i < scope.occurrences.size(); ++i) {
    if (scope.occurrences[i] != sym) continue;
    ++count;
    if (i == occurrence) index = count;
  }
  return count > 1 ? fmt::format("{}[{}]", name, index) : name;
}

std::optional<std::uint32_t> StatementLowering::occurrence_of(const ast::Expr& e, Scope& scope,
                                                              bool report) {
  const ast::Expr* name = &e;
  std::optional<std::int64_t> index;
  if (e.kind == ast::ExprKind::Index && e.args[0]->kind == ast::ExprKind::Name &&
      e.args[1]->kind == ast::ExprKind::Int) {
    name = e.args[0];
    index = e.args[1]->integer;
  } else if (e.kind != ast::ExprKind::Name) {
    return std::nullopt;
  }
  std::string_view n = name->text;
  for (const auto& l : scope.locals)
    if (l.name == n) return std::nullopt;
  if (scope.params)
    for (const auto& p : *scope.params)
      if (p.name == n) return std::nullopt;
  if (scope.scheme) {
    if (n == scope.scheme->symbol_var.text) return scope.scheme_target;
    if (!scope.start_block && n == scope.scheme->lhs_var.text) return 0u;
    return std::nullopt;
  }
  std::vector<std::uint32_t> found;
  for (std::uint32_t i = 0; i < scope.occurrences.size(); ++i)
    if (scope.occurrences[i] != ir::kNoSymbol && program_.symbols.name(scope.occurrences[i]) == n)
      found.push_back(i);
  if (found.empty()) return std::nullopt;
  if (index) {
    if (*index >= 1 && static_cast<std::size_t>(*index) <= found.size())
      return found[static_cast<std::size_t>(*index - 1)];
    if (report)
      diagnostics_.error(
          e.range, fmt::format("'{}[{}]' does not exist: '{}' occurs {} time{} here", n, *index, n,
                               found.size(), found.size() == 1 ? "" : "s"));
    return found[0];
  }
  if (found.size() > 1 && report) {
    auto& d = diagnostics_.error(
        e.range, fmt::format("'{}' occurs {} times in this production; write {}[1] … {}[{}]", n,
                             found.size(), n, n, found.size()));
    d.notes.push_back(
        {{},
         fmt::format("{}[1] is the {}", n, found[0] == 0 ? "left-hand side" : "first occurrence")});
  }
  return found[0];
}

ir::ExprId StatementLowering::lower_attr(const ast::Expr& e, std::uint32_t occurrence,
                                         Scope& scope) {
  if (scope.template_mode) {
    ir::ExprId id = make(ir::ExprKind::Attr, ir::kErrorType, e.range);
    program_.exprs[id].index = occurrence;
    program_.exprs[id].text = e.text;
    return id;
  }
  ir::SymbolId sym = scope.occurrences[occurrence];
  const auto& attrs = program_.symbol_attributes[sym];
  for (std::uint32_t i = 0; i < attrs.size(); ++i) {
    const ir::AttrDecl& decl = program_.attributes[attrs[i]];
    if (decl.name != e.text) continue;
    ir::ExprId id = make(ir::ExprKind::Attr, decl.type, e.range);
    ir::Expr& x = program_.exprs[id];
    x.index = occurrence;
    x.attr = attrs[i];
    x.slot = scope.attr_offset[occurrence] + i;
    x.text = decl.name;
    bool result = decl.kind != ir::AttrKind::Inherited;
    if (occurrence >= 1 && result && !writing_target_)
      scope.accesses.push_back(
          {Access::ReadResult, occurrence, scope.statement, e.range, attrs[i]});
    return id;
  }
  std::vector<std::string> names;
  for (ir::AttrId a : attrs) names.push_back(program_.attributes[a].name);
  diagnostics_.error(e.text_range.valid() ? e.text_range : e.range,
                     fmt::format("'{}' has no attribute '{}'{}", occurrence_name(occurrence, scope),
                                 e.text, did_you_mean(e.text, names)));
  return error_expr(e.range);
}

bool StatementLowering::is_lvalue(ir::ExprId e) const {
  const ir::Expr& x = program_.exprs[e];
  if (x.type == ir::kErrorType) return true;
  // Params count as l-values here so that assigning one reports "read-only", not a shape error.
  if (x.kind == ir::ExprKind::Attr || x.kind == ir::ExprKind::Var || x.kind == ir::ExprKind::Param)
    return true;
  if (x.kind == ir::ExprKind::Index) return is_lvalue(x.args[0]);
  return false;
}

void StatementLowering::note_write(ir::ExprId target, Scope& scope) {
  const ir::Expr* x = &program_.exprs[target];
  while (x->kind == ir::ExprKind::Index) x = &program_.exprs[x->args[0]];
  if (x->type == ir::kErrorType && x->kind != ir::ExprKind::Attr) return;
  if (x->kind == ir::ExprKind::Param) {
    diagnostics_.error(x->range, fmt::format("start parameter '{}' is read-only", x->text));
    return;
  }
  if (x->kind != ir::ExprKind::Attr || scope.template_mode) return;
  const ir::AttrDecl& decl = program_.attributes[x->attr];
  if (x->index >= 1 && decl.kind != ir::AttrKind::Synthesized && !decl.host) {
    scope.accesses.push_back({Access::WriteInput, x->index, scope.statement, x->range, x->attr});
    return;
  }
  if (decl.kind == ir::AttrKind::Threaded && !decl.host) return;
  if (x->index == 0 && decl.kind == ir::AttrKind::Synthesized && !decl.host) return;
  std::string who = occurrence_name(x->index, scope);
  if (decl.host) {
    diagnostics_.error(x->range, fmt::format("'{}.{}' is computed by the runtime (extern) and "
                                             "cannot be assigned",
                                             who, decl.name));
  } else if (x->index == 0 && decl.kind == ir::AttrKind::Inherited) {
    auto& d = diagnostics_.error(
        x->range, fmt::format("cannot assign inherited attribute '{}.{}' of the left-hand side: "
                              "its value comes from the parent",
                              who, decl.name));
    d.notes.push_back({decl.range, fmt::format("'{}' is declared inherited here", decl.name)});
  } else if (x->index >= 1 && decl.kind == ir::AttrKind::Synthesized) {
    auto& d = diagnostics_.error(
        x->range, fmt::format("cannot assign synthesized attribute '{}.{}' of a right-hand "
                              "symbol: '{}' computes it itself",
                              who, decl.name, who));
    d.notes.push_back({decl.range, fmt::format("'{}' is declared synthesized here", decl.name)});
  }
}

ir::ExprId StatementLowering::lower_target(const ast::Expr& e, Scope& scope) {
  if (e.kind == ast::ExprKind::Index && !occurrence_of(e, scope, false)) {
    ir::ExprId object = lower_target(*e.args[0], scope);
    ir::ExprId index = lower_expr(*e.args[1], scope);
    return index_of(e, object, index);
  }
  writing_target_ = true;
  ir::ExprId id = lower_expr(e, scope);
  writing_target_ = false;
  return id;
}

ir::ExprId StatementLowering::index_of(const ast::Expr& e, ir::ExprId object, ir::ExprId index) {
  auto& types = program_.types;
  ir::TypeId ot = program_.exprs[object].type, it = program_.exprs[index].type;
  ir::TypeId result = ir::kErrorType;
  if (ot == ir::kErrorType || it == ir::kErrorType) {
  } else if (types.kind(ot) == TypeKind::List || types.kind(ot) == TypeKind::Point) {
    if (types.kind(it) != TypeKind::Int)
      diagnostics_.error(e.args[1]->range, fmt::format("a {} index must be an int, not '{}'",
                                                       types.name(ot), types.name(it)));
    else
      result = types.kind(ot) == TypeKind::Point ? ir::kNumberType : types.elem(ot);
  } else if (types.kind(ot) == TypeKind::Map) {
    if (it != ir::kStringType)
      diagnostics_.error(e.args[1]->range,
                         fmt::format("map keys are strings, not '{}'", types.name(it)));
    else
      result = types.elem(ot);
  } else {
    diagnostics_.error(e.range,
                       fmt::format("a value of type '{}' cannot be indexed", types.name(ot)));
  }
  ir::ExprId id = make(ir::ExprKind::Index, result, e.range);
  program_.exprs[id].args = {object, index};
  return id;
}

bool StatementLowering::report_start_param(const ast::Expr& e, const Scope& scope) {
  if (scope.start_block) return false;
  for (const ir::Param& p : program_.start_params) {
    if (p.name != e.text) continue;
    auto& d = diagnostics_.error(
        e.range,
        fmt::format("start parameter '{}' is visible only in the start block; pass it "
                    "down in an attribute (e.g. '{}.{} = {}' there)",
                    e.text, program_.symbols.name(program_.grammar.start), e.text, e.text));
    d.notes.push_back({p.range, fmt::format("'{}' is declared here", e.text)});
    return true;
  }
  return false;
}

ir::ExprId StatementLowering::lower_expr(const ast::Expr& e, Scope& scope, bool as_argument) {
  switch (e.kind) {
    case ast::ExprKind::Number: {
      ir::ExprId id = make(ir::ExprKind::Number, ir::kNumberType, e.range);
      program_.exprs[id].number = e.number;
      return id;
    }
    case ast::ExprKind::Int:
    case ast::ExprKind::Bool: {
      bool is_bool = e.kind == ast::ExprKind::Bool;
      ir::ExprId id = make(is_bool ? ir::ExprKind::Bool : ir::ExprKind::Int,
                           is_bool ? ir::kBoolType : ir::kIntType, e.range);
      program_.exprs[id].integer = e.integer;
      return id;
    }
    case ast::ExprKind::String: {
      ir::ExprId id = make(ir::ExprKind::String, ir::kStringType, e.range);
      program_.exprs[id].text = e.text;
      return id;
    }
    case ast::ExprKind::List:
    case ast::ExprKind::Map:
      return lower_collection(e, scope);
    case ast::ExprKind::Name:
    case ast::ExprKind::Index:
      return lower_name(e, scope, as_argument);
    case ast::ExprKind::Member:
      return lower_member(e, scope);
    case ast::ExprKind::Call:
      return lower_call(e, scope);
    case ast::ExprKind::Unary:
      return lower_unary(e, scope);
    case ast::ExprKind::Binary:
      return lower_binary(e, scope);
    case ast::ExprKind::Cond:
      return lower_cond(e, scope);
  }
  return error_expr(e.range);
}

// A name (a local, a start parameter or a symbol occurrence) or an index A[i]; an unknown name
// is reported with the names in scope.
ir::ExprId StatementLowering::lower_name(const ast::Expr& e, Scope& scope, bool as_argument) {
  for (auto it = scope.locals.rbegin(); it != scope.locals.rend(); ++it) {
    if (it->name != e.text) continue;
    ir::ExprId id = make(ir::ExprKind::Var, it->type, e.range);
    program_.exprs[id].index = it->slot;
    program_.exprs[id].text = e.text;
    return id;
  }
  if (scope.params)
    for (std::uint32_t i = 0; i < scope.params->size(); ++i) {
      if ((*scope.params)[i].name != e.text) continue;
      ir::ExprId id = make(ir::ExprKind::Param, (*scope.params)[i].type, e.range);
      program_.exprs[id].index = i;
      program_.exprs[id].text = e.text;
      return id;
    }
  if (auto occ = occurrence_of(e, scope, true)) {
    ir::SymbolId sym = scope.occurrences[*occ];
    bool terminal = sym != ir::kNoSymbol && program_.symbols.is_terminal(sym);
    if (scope.template_mode)
      terminal = scope.scheme->kind == ir::SchemeKind::Terminal && *occ == scope.scheme_target;
    ir::ExprId id =
        make(ir::ExprKind::Symbol, terminal ? ir::kTerminalType : ir::kNonTerminalType, e.range);
    program_.exprs[id].index = *occ;
    if (!as_argument && !scope.template_mode) {
      program_.exprs[id].text = occurrence_name(*occ, scope);
      diagnostics_.error(e.range, fmt::format("'{}' is a symbol, not a value; use one of its "
                                              "attributes, such as '{}.NAME'",
                                              program_.exprs[id].text, program_.exprs[id].text));
      program_.exprs[id].type = ir::kErrorType;
    }
    return id;
  }
  if (e.kind == ast::ExprKind::Index)
    return index_of(e, lower_expr(*e.args[0], scope), lower_expr(*e.args[1], scope));
  std::vector<std::string> names;
  for (const auto& l : scope.locals) names.push_back(l.name);
  if (scope.params)
    for (const auto& p : *scope.params) names.push_back(p.name);
  for (ir::SymbolId s : scope.occurrences)
    if (s != ir::kNoSymbol) names.push_back(program_.symbols.name(s));
  if (scope.template_mode) return error_expr(e.range);
  for (const auto& [statement, name, at] : scope.lets) {
    if (statement < scope.statement || name != e.text) continue;
    auto& d = diagnostics_.error(e.range, fmt::format("local '{}' is read before it is "
                                                      "assigned",
                                                      e.text));
    d.notes.push_back({at, fmt::format("'{}' is assigned here, later", e.text)});
    return error_expr(e.range);
  }
  if (report_start_param(e, scope)) return error_expr(e.range);
  diagnostics_.error(e.range,
                     fmt::format("unknown name '{}'{}", e.text, did_you_mean(e.text, names)));
  return error_expr(e.range);
}

// `X.attr` on a symbol occurrence; on a value, says why it is not one.
ir::ExprId StatementLowering::lower_member(const ast::Expr& e, Scope& scope) {
  auto& types = program_.types;
  auto occ = occurrence_of(*e.args[0], scope, true);
  if (!occ) {
    ir::ExprId object = lower_expr(*e.args[0], scope);
    if (program_.exprs[object].type != ir::kErrorType && program_.find_function(e.text))
      diagnostics_.error(e.range, fmt::format("'.{0}' is not a method: call the builtin "
                                              "{0}(…) with the value as its first argument",
                                              e.text));
    else if (program_.exprs[object].type != ir::kErrorType)
      diagnostics_.error(e.range, fmt::format("only symbols have attributes; '.{}' is applied "
                                              "to a value of type '{}'",
                                              e.text, types.name(program_.exprs[object].type)));
    return error_expr(e.range);
  }
  return lower_attr(e, *occ, scope);
}

ir::ExprId StatementLowering::lower_binary(const ast::Expr& e, Scope& scope) {
  auto& types = program_.types;
  ir::ExprId a = lower_expr(*e.args[0], scope);
  ir::ExprId b = lower_expr(*e.args[1], scope);
  ir::TypeId ta = program_.exprs[a].type, tb = program_.exprs[b].type;
  auto op = static_cast<ir::BinaryOp>(e.op);
  using B = ir::BinaryOp;
  ir::TypeId result = ir::kErrorType;
  auto numeric = [&] { return types.is_numeric(ta) && types.is_numeric(tb); };
  auto widened = [&] {
    return ta == ir::kIntType && tb == ir::kIntType ? ir::kIntType : ir::kNumberType;
  };
  if (ta != ir::kErrorType && tb != ir::kErrorType) {
    switch (op) {
      case B::And:
      case B::Or:
        if (ta == ir::kBoolType && tb == ir::kBoolType) result = ir::kBoolType;
        break;
      case B::In:
      case B::NotIn:
        if ((types.kind(tb) == TypeKind::List && types.assignable(ta, types.elem(tb))) ||
            (types.kind(tb) == TypeKind::Map && ta == ir::kStringType) ||
            tb == ir::kEmptyListType || tb == ir::kEmptyMapType)
          result = ir::kBoolType;
        break;
      case B::Eq:
      case B::Ne:
        if (types.assignable(ta, tb) || types.assignable(tb, ta)) result = ir::kBoolType;
        break;
      case B::Lt:
      case B::Le:
      case B::Gt:
      case B::Ge:
        if (numeric() || (ta == ir::kStringType && tb == ir::kStringType)) result = ir::kBoolType;
        break;
      case B::Add:
        if (numeric())
          result = widened();
        else if (ta == tb && (ta == ir::kPointType || ta == ir::kStringType ||
                              types.kind(ta) == TypeKind::List))
          result = ta;
        break;
      case B::Sub:
        if (numeric())
          result = widened();
        else if (ta == ir::kPointType && tb == ir::kPointType)
          result = ir::kPointType;
        break;
      case B::Mul:
        if (numeric())
          result = widened();
        else if ((ta == ir::kPointType && types.is_numeric(tb)) ||
                 (types.is_numeric(ta) && tb == ir::kPointType))
          result = ir::kPointType;
        break;
      case B::Div:
        if (numeric())
          result = ir::kNumberType;
        else if (ta == ir::kPointType && types.is_numeric(tb))
          result = ir::kPointType;
        break;
      case B::Mod:
        if (numeric()) result = widened();
        break;
    }
    if (result == ir::kErrorType) {
      static constexpr const char* kNames[] = {"+",  "-", "*",  "/",   "%",  "==", "!=",    "<",
                                               "<=", ">", ">=", "and", "or", "in", "not in"};
      diagnostics_.error(e.range, fmt::format("'{}' cannot be applied to '{}' and '{}'",
                                              kNames[e.op], types.name(ta), types.name(tb)));
    }
  }
  ir::ExprId id = make(ir::ExprKind::Binary, result, e.range);
  program_.exprs[id].op = e.op;
  program_.exprs[id].args = {a, b};
  return id;
}

ir::ExprId StatementLowering::lower_call(const ast::Expr& e, Scope& scope) {
  auto& types = program_.types;
  auto fid = program_.find_function(e.text);
  if (!fid) {
    std::vector<std::string> names;
    for (const auto& f : program_.functions) names.push_back(f.name);
    for (const auto& a : e.args) lower_expr(*a, scope, true);
    if (!scope.template_mode)
      diagnostics_.error(
          e.text_range, fmt::format("unknown builtin '{}'{}", e.text, did_you_mean(e.text, names)));
    return error_expr(e.range);
  }
  const ir::Function& f = program_.functions[*fid];
  std::vector<ir::ExprId> args;
  for (const auto& a : e.args) {
    bool inout = false;
    std::size_t i = args.size();
    if (!f.intrinsic && i < f.params.size()) inout = f.params[i].inout;
    args.push_back(inout ? lower_target(*a, scope) : lower_expr(*a, scope, true));
  }
  ir::TypeId result = f.result;
  auto type_of = [&](std::size_t i) { return program_.exprs[args[i]].type; };
  auto fail = [&](SourceRange r, std::string msg) {
    if (!scope.template_mode) diagnostics_.error(r, std::move(msg));
    result = ir::kErrorType;
  };
  if (f.intrinsic && f.name == "point") {
    if (args.empty()) fail(e.range, "point() needs at least one coordinate");
    for (std::size_t i = 0; i < args.size(); ++i)
      if (!types.is_numeric(type_of(i)) && type_of(i) != ir::kErrorType)
        fail(e.args[i]->range,
             fmt::format("point coordinates are numbers, not '{}'", types.name(type_of(i))));
  } else if (f.intrinsic && is_pure_builtin(f.name)) {
    result = pure_builtin_type(e, args, scope);
  } else if (f.intrinsic) {
    if (args.size() != 1) {
      fail(e.range, fmt::format("{}() takes 1 argument, not {}", f.name, args.size()));
    } else if (f.name == "producible") {
      const ir::Expr& a = program_.exprs[args[0]];
      if (a.kind != ir::ExprKind::Symbol || a.type != ir::kNonTerminalType) {
        if (a.type != ir::kErrorType)
          fail(e.args[0]->range, "producible() takes a non-terminal of the production");
      } else if (a.index == 0 && !scope.template_mode) {
        fail(e.args[0]->range,
             "producible() of the left-hand side: a production cannot ask "
             "whether its own symbol is producible");
      } else {
        scope.accesses.push_back({Access::Producible, a.index, scope.statement, e.range, 0});
      }
    } else {
      ir::TypeId t = type_of(0);
      TypeKind k = types.kind(t);
      bool ok = k == TypeKind::List || k == TypeKind::Map || k == TypeKind::String ||
                k == TypeKind::EmptyList || k == TypeKind::EmptyMap || k == TypeKind::Error ||
                (f.name == "len" && k == TypeKind::Point);
      if (!ok)
        fail(e.args[0]->range,
             fmt::format("{}() takes a list, map or string, not '{}'", f.name, types.name(t)));
    }
  } else {
    if (args.size() != f.params.size())
      fail(e.range, fmt::format("'{}' takes {} argument{}, not {}", f.name, f.params.size(),
                                f.params.size() == 1 ? "" : "s", args.size()));
    for (std::size_t i = 0; i < std::min(args.size(), f.params.size()); ++i) {
      const ir::Param& p = f.params[i];
      const ir::Expr& a = program_.exprs[args[i]];
      if (a.type == ir::kErrorType) continue;
      if (p.type == ir::kTerminalType || p.type == ir::kNonTerminalType) {
        if (a.kind != ir::ExprKind::Symbol || a.type != p.type)
          fail(e.args[i]->range, fmt::format("argument '{}' of '{}' must be a {} of the "
                                             "production",
                                             p.name, f.name, types.name(p.type)));
        continue;
      }
      if (a.kind == ir::ExprKind::Symbol) {
        fail(e.args[i]->range,
             fmt::format("'{}' is a symbol, not a value", occurrence_name(a.index, scope)));
        continue;
      }
      if (!types.assignable(a.type, p.type))
        fail(e.args[i]->range, fmt::format("argument '{}' of '{}' has type '{}', not '{}'", p.name,
                                           f.name, types.name(a.type), types.name(p.type)));
      if (p.inout) {
        if (!is_lvalue(args[i]))
          fail(e.args[i]->range, fmt::format("argument '{}' of '{}' is inout: it must be an "
                                             "attribute or variable that '{}' can change",
                                             p.name, f.name, f.name));
        else
          note_write(args[i], scope);
      }
    }
  }
  ir::ExprId id = make(ir::ExprKind::Call, result, e.range);
  program_.exprs[id].index = *fid;
  program_.exprs[id].text = f.name;
  program_.exprs[id].args = std::move(args);
  return id;
}

ir::StmtId StatementLowering::lower_stmt(const ast::Stmt& s, Scope& scope, int depth) {
  auto& types = program_.types;
  ir::Stmt out;
  out.range = s.range;
  switch (s.kind) {
    case ast::StmtKind::Assign: {
      out.kind = ir::StmtKind::Assign;
      out.value = lower_expr(*s.value, scope);
      out.target = lower_target(*s.target, scope);
      if (!is_lvalue(out.target)) {
        diagnostics_.error(s.target->range,
                           "cannot assign to this expression; the left of '=' "
                           "must be an attribute or a variable");
      } else {
        note_write(out.target, scope);
        ir::TypeId from = program_.exprs[out.value].type, to = program_.exprs[out.target].type;
        if (!scope.template_mode && !types.assignable(from, to))
          diagnostics_.error(s.value->range, fmt::format("cannot assign a value of type '{}' to "
                                                         "a target of type '{}'",
                                                         types.name(from), types.name(to)));
      }
      break;
    }
    case ast::StmtKind::Let: {
      out.kind = ir::StmtKind::Let;
      out.value = lower_expr(*s.value, scope);
      out.name = s.name.text;
      out.index = scope.local_count++;
      scope.locals.push_back({s.name.text, program_.exprs[out.value].type, out.index});
      break;
    }
    case ast::StmtKind::Assert: {
      out.kind = ir::StmtKind::Assert;
      out.value = lower_expr(*s.value, scope);
      ir::TypeId t = program_.exprs[out.value].type;
      if (t != ir::kBoolType && t != ir::kErrorType)
        diagnostics_.error(s.value->range,
                           fmt::format("assert needs a bool condition, not '{}'", types.name(t)));
      break;
    }
    case ast::StmtKind::For: {
      out.kind = ir::StmtKind::For;
      out.value = lower_expr(*s.value, scope);
      ir::TypeId t = program_.exprs[out.value].type;
      ir::TypeId var_type = ir::kErrorType;
      if (types.kind(t) == TypeKind::List)
        var_type = types.elem(t);
      else if (types.kind(t) == TypeKind::Map)
        var_type = ir::kStringType;
      else if (t != ir::kErrorType && t != ir::kEmptyListType && t != ir::kEmptyMapType)
        diagnostics_.error(s.value->range,
                           fmt::format("for needs a list or a map, not '{}'", types.name(t)));
      out.name = s.name.text;
      out.index = scope.local_count++;
      std::size_t mark = scope.locals.size();
      scope.locals.push_back({s.name.text, var_type, out.index});
      for (const ast::Stmt& b : s.body) out.body.push_back(lower_stmt(b, scope, depth + 1));
      scope.locals.resize(mark);
      break;
    }
    case ast::StmtKind::Expr: {
      out.kind = ir::StmtKind::Expr;
      out.value = lower_expr(*s.value, scope);
      // An expression already reported (such as `S.l.append`) needs no second error.
      if (s.value->kind != ast::ExprKind::Call && program_.exprs[out.value].type != ir::kErrorType)
        diagnostics_.error(s.range,
                           "this statement has no effect; only builtin calls can stand "
                           "alone (did you mean 'assert'?)");
      break;
    }
  }
  return program_.add(std::move(out));
}

std::vector<ir::StmtId> StatementLowering::lower_block(const std::vector<ast::Stmt>& stmts,
                                                       Scope& scope) {
  std::vector<ir::StmtId> out;
  std::size_t mark = scope.locals.size();
  auto saved_lets = std::move(scope.lets);
  scope.lets.clear();
  for (std::size_t k = 0; k < stmts.size(); ++k)
    if (stmts[k].kind == ast::StmtKind::Let)
      scope.lets.push_back({static_cast<std::uint32_t>(k), stmts[k].name.text, stmts[k].range});
  for (std::size_t i = 0; i < stmts.size(); ++i) {
    scope.statement = static_cast<std::uint32_t>(i);
    out.push_back(lower_stmt(stmts[i], scope, 0));
  }
  scope.lets = std::move(saved_lets);
  scope.locals.resize(mark);
  return out;
}

ir::ExprId StatementLowering::lower_constant(const ast::Expr& e, ir::TypeId expected) {
  Scope empty;
  std::size_t before = program_.exprs.size();
  ir::ExprId id = lower_expr(e, empty);
  for (std::size_t i = before; i < program_.exprs.size(); ++i) {
    ir::ExprKind k = program_.exprs[i].kind;
    if (k == ir::ExprKind::Attr || k == ir::ExprKind::Call || k == ir::ExprKind::Var) {
      diagnostics_.error(e.range, "a default value must be a constant");
      return error_expr(e.range);
    }
  }
  ir::TypeId t = program_.exprs[id].type;
  if (!program_.types.assignable(t, expected))
    diagnostics_.error(e.range, fmt::format("a value of type '{}' where '{}' is expected",
                                            program_.types.name(t), program_.types.name(expected)));
  return id;
}

}  // namespace mpg::frontend
