// SPDX-License-Identifier: Apache-2.0
// The JSON form of ir::Program (ir/), documented in docs/ir-json.md: symbols, rules with
// probabilities, attributes with their frame layout, builtins, and typed statements.
#include <cmath>
#include <nlohmann/json.hpp>

#include "ir/printer.hpp"
#include "ir/printer_expr.hpp"

namespace mpg::ir {

namespace {

using json = nlohmann::ordered_json;

constexpr const char* kExprKinds[] = {"number", "int",   "bool",   "string", "list",
                                      "map",    "attr",  "var",    "param",  "symbol",
                                      "call",   "unary", "binary", "index",  "cond"};
constexpr const char* kBinary[] = {"+",  "-", "*",  "/",   "%",  "==", "!=",    "<",
                                   "<=", ">", ">=", "and", "or", "in", "not in"};
constexpr const char* kStmtKinds[] = {"assign", "let", "assert", "for", "eval", "expr"};

class JsonWriter {
 public:
  JsonWriter(const Program& p, const PrintOptions& o) : p_(p), o_(o) {}

  json expr(ExprId id) const {
    const Expr& e = p_.exprs[id];
    json j = {{"kind", kExprKinds[static_cast<int>(e.kind)]}, {"type", p_.types.name(e.type)}};
    switch (e.kind) {
      case ExprKind::Number:
        j["value"] = e.number;
        break;
      case ExprKind::Int:
        j["value"] = e.integer;
        break;
      case ExprKind::Bool:
        j["value"] = e.integer != 0;
        break;
      case ExprKind::String:
        j["value"] = e.text;
        break;
      case ExprKind::Attr:
        j["occurrence"] = e.index;
        j["attribute"] = e.text;
        j["slot"] = e.slot;
        break;
      case ExprKind::Var:
        j["local"] = e.index;
        j["name"] = e.text;
        break;
      case ExprKind::Param:
        j["param"] = e.index;
        j["name"] = e.text;
        break;
      case ExprKind::Symbol:
        j["occurrence"] = e.index;
        break;
      case ExprKind::Call:
        j["function"] = e.text;
        break;
      case ExprKind::Unary:
        j["op"] = static_cast<UnaryOp>(e.op) == UnaryOp::Not ? "not" : "-";
        break;
      case ExprKind::Binary:
        j["op"] = kBinary[e.op];
        break;
      default:
        break;
    }
    if (!e.args.empty()) {
      j["args"] = json::array();
      for (ExprId a : e.args) j["args"].push_back(expr(a));
    }
    return j;
  }

  json stmt(StmtId id) const {
    const Stmt& s = p_.stmts[id];
    json j = {{"kind", kStmtKinds[static_cast<int>(s.kind)]}};
    if (s.target != kNoExpr) j["target"] = expr(s.target);
    if (s.value != kNoExpr) j["value"] = expr(s.value);
    if (s.kind == StmtKind::Eval) j["occurrence"] = s.index;
    if (s.kind == StmtKind::For || s.kind == StmtKind::Let) {
      j["name"] = s.name;
      j["local"] = s.index;
    }
    if (!s.body.empty()) {
      j["body"] = json::array();
      for (StmtId b : s.body) j["body"].push_back(stmt(b));
    }
    return j;
  }

  json block(BlockId b) const {
    if (b == kNoBlock) return nullptr;
    const Block& blk = p_.blocks[b];
    json occ = json::array();
    for (std::size_t i = 0; i < blk.layout.occurrences.size(); ++i) {
      SymbolId s = blk.layout.occurrences[i];
      occ.push_back({{"symbol", s == kNoSymbol ? json(nullptr) : json(p_.symbols.name(s))},
                     {"first_slot", blk.layout.attr_offset[i]}});
    }
    json stmts = json::array();
    for (StmtId s : o_.expand ? blk.executed : blk.written) stmts.push_back(stmt(s));
    return {{"occurrences", occ},
            {"slots", blk.layout.slot_count},
            {"locals", blk.layout.local_count},
            {"statements", stmts}};
  }

  json params(const std::vector<Param>& ps) const {
    json out = json::array();
    for (const Param& q : ps) {
      json j = {{"name", q.name}, {"type", p_.types.name(q.type)}};
      if (q.inout) j["inout"] = true;
      if (q.default_value != kNoExpr) j["default"] = expr(q.default_value);
      out.push_back(j);
    }
    return out;
  }

  json run() const {
    json j;
    j["format"] = "mpg-ir";
    j["version"] = 1;
    j["grammar"] = p_.name;
    j["uses"] = json::array();
    if (!o_.expand)  // expanded programs stand alone
      for (const ModuleUse& u : p_.uses) j["uses"].push_back(u.name);
    j["library"] = p_.library ? json(*p_.library) : json(nullptr);
    j["symbols"] = json::array();
    for (SymbolId s = 0; s < p_.symbols.size(); ++s) {
      json attrs = json::array();
      if (s < p_.symbol_attributes.size())
        for (AttrId a : p_.symbol_attributes[s]) attrs.push_back(p_.attributes[a].name);
      j["symbols"].push_back({{"name", p_.symbols.name(s)},
                              {"kind", p_.symbols.is_terminal(s) ? "terminal" : "nonterminal"},
                              {"attributes", attrs}});
    }
    j["attributes"] = json::array();
    for (const AttrDecl& a : p_.attributes) {
      json d = {{"name", a.name},
                {"kind", a.kind == AttrKind::Inherited     ? "inherited"
                         : a.kind == AttrKind::Synthesized ? "synthesized"
                                                           : "threaded"},
                {"type", p_.types.name(a.type)},
                {"extern", a.host}};
      if (a.default_value != kNoExpr) d["default"] = expr(a.default_value);
      j["attributes"].push_back(d);
    }
    j["terminal_values"] = json::array();
    for (const TerminalDecl& t : p_.terminal_decls)
      for (SymbolId s : t.symbols)
        for (const auto& [attr, value] : t.values)
          j["terminal_values"].push_back({{"terminal", p_.symbols.name(s)},
                                          {"attribute", p_.attributes[attr].name},
                                          {"value", expr(value)}});
    j["functions"] = json::array();
    for (const Function& f : p_.functions)
      j["functions"].push_back({{"name", f.name},
                                {"intrinsic", f.intrinsic},
                                {"params", params(f.params)},
                                {"result", p_.types.name(f.result)}});
    j["start"] = {
        {"symbol",
         p_.grammar.start == kNoSymbol ? json(nullptr) : json(p_.symbols.name(p_.grammar.start))},
        {"params", params(p_.start_params)},
        {"block", block(p_.start_block)}};
    j["rules"] = json::array();
    for (const Rule& r : p_.grammar.rules) {
      json prods = json::array();
      for (const Production& pr : r.productions) {
        json rhs = json::array();
        for (SymbolId s : pr.rhs) rhs.push_back(p_.symbols.name(s));
        prods.push_back({{"rhs", rhs},
                         {"probability", std::exp(pr.log_prob)},
                         {"log_prob", pr.log_prob},
                         {"block", block(pr.block)}});
      }
      j["rules"].push_back({{"lhs", p_.symbols.name(r.lhs)}, {"productions", prods}});
    }
    if (!o_.expand) {
      j["schemes"] = json::array();
      for (const Scheme& s : p_.schemes) {
        json body = json::array();
        for (StmtId st : s.body) body.push_back(stmt(st));
        j["schemes"].push_back({{"kind", s.kind == SchemeKind::Terminal      ? "terminal"
                                         : s.kind == SchemeKind::NonTerminal ? "nonterminal"
                                                                             : "start"},
                                {"symbol_var", s.symbol_var},
                                {"lhs_var", s.lhs_var},
                                {"body", body}});
      }
    }
    return j;
  }

 private:
  const Program& p_;
  const PrintOptions& o_;
};

}  // namespace

std::string print_json(const Program& program, const PrintOptions& options) {
  return JsonWriter(program, options).run().dump(2) + "\n";
}

}  // namespace mpg::ir
