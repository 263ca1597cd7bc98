// SPDX-License-Identifier: Apache-2.0
// Lowering (runtime/): ir::Program -> Executable. Resolves every expression into enum-tagged nodes
// with slots, folds constants, binds builtins by FunctionId and terminals to library primitives.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <cmath>

#include "runtime/builtins.hpp"
#include "runtime/executable.hpp"
#include "runtime/promp/categories.hpp"
#include "runtime/recursion.hpp"
#include "runtime/targets.hpp"

namespace mpg::runtime {

int Executable::param_index(std::string_view name) const {
  for (std::size_t i = 0; i < param_names.size(); ++i)
    if (param_names[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

class Lowerer {
 public:
  Lowerer(const ir::Program& p, Executable& exe, Diagnostics& d) : p_(p), exe_(exe), d_(d) {}

  /// A constant expression (defaults, terminal values) as a Value; reports when not constant.
  std::optional<Value> constant(ir::ExprId id) {
    const ir::Expr& e = p_.exprs[id];
    switch (e.kind) {
      case ir::ExprKind::Number:
        return Value::make_number(e.number);
      case ir::ExprKind::Int:
        return Value::make_int(e.integer);
      case ir::ExprKind::Bool:
        return Value::make_bool(e.integer != 0);
      case ir::ExprKind::String:
        return Value::make_string(e.text);
      case ir::ExprKind::List: {
        Value v = Value::make_list();
        for (ir::ExprId a : e.args) {
          auto x = constant(a);
          if (!x) return std::nullopt;
          v.list.push_back(std::move(*x));
        }
        return v;
      }
      case ir::ExprKind::Map: {
        Value v = Value::make_map();
        for (std::size_t i = 0; i + 1 < e.args.size(); i += 2) {
          auto k = constant(e.args[i]);
          auto x = constant(e.args[i + 1]);
          if (!k || !x) return std::nullopt;
          v.at_key(k->text) = std::move(*x);
        }
        return v;
      }
      case ir::ExprKind::Unary:
        if (static_cast<ir::UnaryOp>(e.op) == ir::UnaryOp::Neg) {
          auto x = constant(e.args[0]);
          if (!x) return std::nullopt;
          if (x->kind == Value::Kind::Int)
            x->integer = -x->integer;
          else if (x->kind == Value::Kind::Point)
            x->point = -x->point;
          else
            x->number = -x->number;
          return x;
        }
        break;
      case ir::ExprKind::Call:
        if (p_.functions[e.index].name == "point") {
          Eigen::VectorXd q(static_cast<Eigen::Index>(e.args.size()));
          for (std::size_t i = 0; i < e.args.size(); ++i) {
            auto x = constant(e.args[i]);
            if (!x) return std::nullopt;
            q[static_cast<Eigen::Index>(i)] = x->as_double();
          }
          return Value::make_point(std::move(q));
        }
        break;
      default:
        break;
    }
    d_.error(e.range, "the runtime needs a constant here (a literal, list, map or point(…))");
    return std::nullopt;
  }

  /// The zero of a type: 0, 0.0, false, "", the empty point, list or map.
  Value zero(ir::TypeId t) const {
    switch (p_.types.kind(t)) {
      case ir::TypeKind::Number:
        return Value::make_number(0.0);
      case ir::TypeKind::Int:
        return Value::make_int(0);
      case ir::TypeKind::Bool:
        return Value::make_bool(false);
      case ir::TypeKind::String:
        return Value::make_string("");
      case ir::TypeKind::Point:
        return Value::make_point(Eigen::VectorXd());
      case ir::TypeKind::List:
      case ir::TypeKind::EmptyList:
        return Value::make_list();
      case ir::TypeKind::Map:
      case ir::TypeKind::EmptyMap:
        return Value::make_map();
      default:
        return Value{};
    }
  }

  std::uint32_t expr(ir::ExprId id) {
    const ir::Expr& e = p_.exprs[id];
    Node n;
    n.range = e.range;
    switch (e.kind) {
      case ir::ExprKind::Number:
      case ir::ExprKind::Int:
      case ir::ExprKind::Bool:
      case ir::ExprKind::String:
        n.op = Op::Const;
        n.constant = *constant(id);
        break;
      case ir::ExprKind::List:
        n.op = Op::List;
        break;
      case ir::ExprKind::Map:
        n.op = Op::Map;
        break;
      case ir::ExprKind::Attr:
        n.op = Op::Attr;
        n.a = e.slot;
        break;
      case ir::ExprKind::Var:
        n.op = Op::Var;
        n.a = e.index;
        break;
      case ir::ExprKind::Param:
        n.op = Op::Param;
        n.a = e.index;
        break;
      case ir::ExprKind::Symbol:
        n.op = Op::Symbol;
        n.a = e.index;
        break;
      case ir::ExprKind::Call:
        n.op = Op::Call;
        n.a = e.index;
        break;
      case ir::ExprKind::Index:
        n.op = Op::Index;
        break;
      case ir::ExprKind::Unary:
        n.op = static_cast<ir::UnaryOp>(e.op) == ir::UnaryOp::Neg ? Op::Neg : Op::Not;
        break;
      case ir::ExprKind::Cond:
        n.op = Op::Cond;
        break;
      case ir::ExprKind::Binary: {
        static constexpr Op kOps[] = {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Mod,
                                      Op::Eq,  Op::Ne,  Op::Lt,  Op::Le,  Op::Gt,
                                      Op::Ge,  Op::And, Op::Or,  Op::In,  Op::NotIn};
        n.op = kOps[e.op];
        break;
      }
    }
    if (n.op != Op::Const)
      for (ir::ExprId a : e.args) n.args.push_back(expr(a));
    exe_.nodes.push_back(std::move(n));
    return static_cast<std::uint32_t>(exe_.nodes.size() - 1);
  }

  std::uint32_t stmt(ir::StmtId id, bool top) {
    const ir::Stmt& s = p_.stmts[id];
    Instr in;
    in.range = s.range;
    in.index = s.index;
    switch (s.kind) {
      case ir::StmtKind::Assign:
        in.op = InstrOp::Assign;
        break;
      case ir::StmtKind::Let:
        in.op = InstrOp::Let;
        break;
      case ir::StmtKind::Assert:
        in.op = InstrOp::Assert;
        break;
      case ir::StmtKind::For:
        in.op = InstrOp::For;
        break;
      case ir::StmtKind::Eval:
        in.op = InstrOp::Eval;
        if (!top) d_.error(s.range, "the runtime cannot evaluate a symbol inside a loop");
        break;
      case ir::StmtKind::Expr:
        in.op = InstrOp::Expr;
        break;
    }
    if (s.target != ir::kNoExpr) in.target = expr(s.target);
    if (s.value != ir::kNoExpr) in.value = expr(s.value);
    for (ir::StmtId b : s.body) in.body.push_back(stmt(b, false));
    exe_.instrs.push_back(std::move(in));
    return static_cast<std::uint32_t>(exe_.instrs.size() - 1);
  }

  Code code(ir::BlockId block, std::vector<ir::SymbolId> occurrences) {
    Code c;
    if (block == ir::kNoBlock) {
      // No statements: evaluate the right-hand symbols left to right.
      c.occurrences = std::move(occurrences);
      std::uint32_t slot = 0;
      for (ir::SymbolId s : c.occurrences) {
        c.offset.push_back(slot);
        if (s != ir::kNoSymbol) slot += static_cast<std::uint32_t>(p_.symbol_attributes[s].size());
      }
      c.slot_count = slot;
      for (std::uint32_t i = 1; i < c.occurrences.size(); ++i) {
        Instr in;
        in.op = InstrOp::Eval;
        in.index = i;
        exe_.instrs.push_back(in);
        c.top.push_back(static_cast<std::uint32_t>(exe_.instrs.size() - 1));
      }
      return c;
    }
    const ir::Block& b = p_.blocks[block];
    c.occurrences = b.layout.occurrences;
    c.offset = b.layout.attr_offset;
    c.slot_count = b.layout.slot_count;
    c.local_count = b.layout.local_count;
    for (ir::StmtId s : b.executed) c.top.push_back(stmt(s, true));
    return c;
  }

  void run(const promp::Library* library) {
    exe_.program = &p_;
    exe_.library = library;
    exe_.start_symbol = p_.grammar.start;
    if (library) {
      exe_.n_dofs = static_cast<int>(library->dof_names.size());
      exe_.dof_names = library->dof_names;
    }
    lower_builtins();
    lower_symbols();
    apply_terminal_values();
    if (library) bind_primitives(*library);
    lower_productions();
  }

  /// The program's `extern` functions, bound to the runtime's builtins by name.
  void lower_builtins() {
    for (const ir::Function& f : p_.functions) {
      Builtin b;
      b.name = f.name;
      b.fn = find_builtin(f.name);
      if (!b.fn)
        d_.error(f.range, fmt::format("unknown extern builtin '{}': the runtime implements "
                                      "producible, empty, len, point, min, max, range, append, "
                                      "remove, reachable, traverse",
                                      f.name));
      for (const ir::Param& prm : f.params) {
        b.inout.push_back(prm.inout);
        auto k = p_.types.kind(prm.type);
        b.symbolic.push_back(k == ir::TypeKind::Terminal || k == ir::TypeKind::NonTerminal);
      }
      exe_.builtins.push_back(std::move(b));
    }
  }

  /// Per symbol: its attributes' kinds and initial values, and the slots the runtime reads.
  void lower_symbols() {
    exe_.symbols.resize(p_.symbols.size());
    for (ir::SymbolId s = 0; s < p_.symbols.size(); ++s) {
      SymbolInfo& info = exe_.symbols[s];
      info.name = p_.symbols.name(s);
      info.terminal = p_.symbols.is_terminal(s);
      const auto& attrs = p_.symbol_attributes[s];
      for (std::size_t k = 0; k < attrs.size(); ++k) {
        const ir::AttrDecl& a = p_.attributes[attrs[k]];
        info.kinds.push_back(a.kind);
        std::optional<Value> v = a.default_value != ir::kNoExpr
                                     ? constant(a.default_value)
                                     : std::optional<Value>(zero(a.type));
        info.initial.push_back(v ? std::move(*v) : Value{});
        if (a.name == "keywords") info.keywords_slot = static_cast<int>(k);
        if (a.name == "targets" && a.kind == ir::AttrKind::Threaded && !info.terminal)
          info.targets_slot = static_cast<int>(k);
        if (a.name == "transition" && a.kind == ir::AttrKind::Threaded && !info.terminal)
          info.transition_slot = static_cast<int>(k);
        if (a.host) {
          if (a.name == "endpoint")
            info.endpoint_slot = static_cast<int>(k);
          else
            d_.error(a.range, fmt::format("unknown extern attribute '{}': the runtime computes "
                                          "only 'endpoint'",
                                          a.name));
        }
      }
    }
  }

  /// The values of `terminal … { attr = value }` declarations, over the attributes' defaults.
  void apply_terminal_values() {
    for (const ir::TerminalDecl& td : p_.terminal_decls)
      for (const auto& [attr, value] : td.values) {
        auto v = constant(value);
        if (!v) continue;
        for (ir::SymbolId s : td.symbols) {
          int k = p_.attribute_index(s, attr);
          if (k >= 0) exe_.symbols[s].initial[static_cast<std::size_t>(k)] = *v;
        }
      }
  }

  /// Terminals to the library's primitives, with their categories and driven DOFs.
  void bind_primitives(const promp::Library& library) {
    for (ir::SymbolId s = 0; s < p_.symbols.size(); ++s) {
      SymbolInfo& info = exe_.symbols[s];
      if (!info.terminal) continue;
      info.primitive = library.find(info.name);
      if (!info.primitive) {
        d_.error(p_.symbols[s].range,
                 fmt::format("terminal '{}' has no primitive in the library (it has: {})",
                             info.name, fmt::join(library.names(), ", ")));
        continue;
      }
      std::vector<bool> driven(static_cast<std::size_t>(exe_.n_dofs), false);
      if (!library.categories.empty()) {
        auto cats = promp::assign_categories(promp::psi_vel(*info.primitive), library.categories);
        for (int c : cats) {
          info.categories.push_back(library.categories[static_cast<std::size_t>(c)].name);
          for (int d : library.categories[static_cast<std::size_t>(c)].dofs)
            driven[static_cast<std::size_t>(d)] = true;
        }
      }
      for (int d = 0; d < exe_.n_dofs; ++d)
        if (driven[static_cast<std::size_t>(d)]) info.dofs.push_back(d);
      if (info.dofs.empty())
        for (int d = 0; d < exe_.n_dofs; ++d) info.dofs.push_back(d);
    }
  }

  /// Productions, in rule order, then the start block and the start parameters.
  void lower_productions() {
    for (const ir::Rule& r : p_.grammar.rules) {
      int alt = 0;
      for (const ir::Production& prod : r.productions) {
        std::vector<ir::SymbolId> occ{r.lhs};
        occ.insert(occ.end(), prod.rhs.begin(), prod.rhs.end());
        Code c = code(prod.block, occ);
        c.lhs = r.lhs;
        c.alternative = alt++;
        c.log_prob = prod.log_prob;
        c.probability = std::exp(prod.log_prob);
        c.range = prod.range;
        c.label = p_.symbols.name(r.lhs) + " ->";
        for (ir::SymbolId s : prod.rhs) c.label += " " + p_.symbols.name(s);
        exe_.symbols[r.lhs].productions.push_back(static_cast<std::uint32_t>(exe_.codes.size()));
        exe_.codes.push_back(std::move(c));
      }
    }
    Code start = code(p_.start_block, {ir::kNoSymbol, p_.grammar.start});
    start.range = p_.start_range;
    start.label = "start " + (p_.grammar.start != ir::kNoSymbol ? p_.symbols.name(p_.grammar.start)
                                                                : std::string("?"));
    exe_.start_code = static_cast<std::uint32_t>(exe_.codes.size());
    exe_.codes.push_back(std::move(start));
    for (const ir::Param& prm : p_.start_params) {
      exe_.param_names.push_back(prm.name);
      exe_.param_types.push_back(prm.type);
      exe_.param_defaults.push_back(prm.default_value != ir::kNoExpr ? constant(prm.default_value)
                                                                     : std::nullopt);
    }
  }

 private:
  const ir::Program& p_;
  Executable& exe_;
  Diagnostics& d_;
};

}  // namespace

std::optional<Executable> lower(const ir::Program& program, const promp::Library* library,
                                Diagnostics& diagnostics, bool endless_is_error) {
  Executable exe;
  std::size_t before = diagnostics.error_count();
  Lowerer(program, exe, diagnostics).run(library);
  // A module checked on its own (mpgc check) has its builtins and attributes lowered; with no
  // grammar there is nothing to search or bound.
  if (program.is_module)
    return diagnostics.error_count() > before ? std::nullopt : std::optional(std::move(exe));
  if (library) check_point_literals(program, exe, diagnostics);
  compute_search_bounds(exe);
  compute_target_bounds(exe);
  report_endless_recursion(exe, diagnostics, endless_is_error);
  if (diagnostics.error_count() > before) return std::nullopt;
  return exe;
}

}  // namespace mpg::runtime
