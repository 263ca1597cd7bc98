// SPDX-License-Identifier: Apache-2.0
// The entity index of an analysis (ide/): every declaration of the buffer and its modules
// becomes an Entity, every name written in them an Occurrence resolved the way the checker
// resolves it (production symbols, scheme variables, locals, parameters, `X.attr`).
#include <fmt/format.h>
#include <algorithm>
#include <map>

#include "ide/analysis_data.hpp"

namespace mpg::ide {

namespace ast = frontend::ast;

std::string type_text(const ast::Type& type) {
  if (!type.elem) return type.name;
  return fmt::format("{}<{}>", type.name, type_text(*type.elem));
}

std::string attr_kind_text(const Entity& attribute) {
  const char* kind = attribute.attr_kind == ir::AttrKind::Inherited     ? "inherited"
                     : attribute.attr_kind == ir::AttrKind::Synthesized ? "synthesized"
                                                                        : "threaded";
  return attribute.host ? fmt::format("extern {}", kind) : std::string(kind);
}

std::string doc_comment(const ast::File& file, const SourceFile& source, SourceRange item) {
  std::uint32_t line = source.line_column(item.begin).line;
  std::vector<std::string> lines;
  for (auto it = file.comments.rbegin(); it != file.comments.rend(); ++it) {
    if (it->range.begin >= item.begin) continue;
    std::uint32_t end_line = source.line_column(it->range.end).line;
    if (!it->own_line || end_line + 1 != line) {
      if (end_line + 1 < line) break;
      continue;
    }
    std::string_view t = it->text;
    if (t.starts_with("//")) {
      t.remove_prefix(2);
    } else if (t.starts_with("/*") && t.size() >= 4) {
      t = t.substr(2, t.size() - 4);
    }
    if (t.starts_with(' ')) t.remove_prefix(1);
    lines.emplace_back(t);
    line = source.line_column(it->range.begin).line;
  }
  std::string out;
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) out += (out.empty() ? "" : "\n") + *it;
  return out;
}

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

// Walks the syntax trees twice: declarations first, then every reference.
class Indexer {
 public:
  explicit Indexer(AnalysisData& d) : d_(d) {}

  void run() {
    add_intrinsics();
    for (FileId f = 0; f < d_.files.size(); ++f)
      if (d_.files[f]) declare(*d_.files[f], f);
    for (FileId f = 0; f < d_.files.size(); ++f)
      if (d_.files[f]) refer(*d_.files[f]);
    auto& occ = d_.occurrences;
    std::sort(occ.begin(), occ.end(), [](const Occurrence& a, const Occurrence& b) {
      return std::pair{a.range.file, a.range.begin} < std::pair{b.range.file, b.range.begin};
    });
    occ.erase(std::unique(occ.begin(), occ.end(),
                          [](const Occurrence& a, const Occurrence& b) {
                            return a.range.file == b.range.file && a.range.begin == b.range.begin;
                          }),
              occ.end());
  }

 private:
  // A name visible in statements: production symbols, scheme variables, parameters, locals.
  // It keeps the entity's index, not its name: entities_ grows while statements are walked.
  struct Binding {
    std::uint32_t entity;
  };

  static Entity entity(EntityKind kind, std::string name, SourceRange declaration) {
    Entity e;
    e.kind = kind;
    e.name = std::move(name);
    e.declaration = declaration;
    return e;
  }
  std::uint32_t add(Entity e) {
    auto id = static_cast<std::uint32_t>(d_.entities.size());
    if (e.kind != EntityKind::Attribute && e.kind != EntityKind::Parameter &&
        e.kind != EntityKind::Local && e.kind != EntityKind::SchemeVariable)
      globals_.try_emplace({e.kind, e.name}, id);
    d_.entities.push_back(std::move(e));
    return id;
  }
  void occur(SourceRange r, std::uint32_t entity, bool declaration = false) {
    if (entity != kNone && r.valid() && r.end > r.begin)
      d_.occurrences.push_back({r, entity, declaration});
  }
  // The first entity of a global kind (symbols, builtins, modules) called `name`.
  std::uint32_t first(EntityKind kind, std::string_view name) const {
    auto it = globals_.find({kind, std::string(name)});
    return it == globals_.end() ? kNone : it->second;
  }
  std::uint32_t symbol(std::string_view name) const {
    std::uint32_t t = first(EntityKind::Terminal, name);
    return t != kNone ? t : first(EntityKind::NonTerminal, name);
  }
  std::string doc(const ast::File& f, SourceRange item) const {
    return doc_comment(f, d_.sources.file(item.file), item);
  }

  void add_intrinsics() {
    struct Intrinsic {
      const char* name;
      const char* signature;
      const char* doc;
    };
    static const Intrinsic kIntrinsics[] = {
        {"producible", "producible(B: nonterminal) -> bool",
         "Evaluates `B` here; false when no production of `B` is producible."},
        {"empty", "empty(x) -> bool", "True when the list, map or string `x` has no elements."},
        {"len", "len(x) -> int",
         "Number of elements of a list, map or string; the DOFs of a point."},
        {"point", "point(x1, ...) -> point", "A point from its coordinates (numbers)."},
        {"min", "min(a, b) -> int or number", "The smaller of two numbers (an int for two ints)."},
        {"max", "max(a, b) -> int or number", "The larger of two numbers (an int for two ints)."},
        {"range", "range(n: int) -> list<int>", "The list [0, 1, ..., n - 1]; [] when n <= 0."},
        {"append", "append(l: list<T>, x: T) -> list<T>", "A new list: `l` with `x` at its end."},
        {"remove", "remove(l: list<T>, x: T) -> list<T>",
         "A new list: `l` without its first `x` (`l` itself when `x` is not in it)."},
    };
    for (const Intrinsic& i : kIntrinsics) {
      Entity e;
      e.kind = EntityKind::Builtin;
      e.name = i.name;
      e.detail = i.signature;
      e.doc = std::string(i.doc) + " (built in)";
      add(std::move(e));
    }
  }

  std::string param_text(const ast::Param& p) const {
    std::string s =
        fmt::format("{}{}: {}", p.inout ? "inout " : "", p.name.text, type_text(p.type));
    if (p.default_value) s += fmt::format(" = {}", d_.slice(p.default_value->range));
    return s;
  }
  std::string signature(const ast::Extern& x) const {
    std::string s = "extern " + x.name.text + "(";
    for (std::size_t i = 0; i < x.params.size(); ++i)
      s += (i ? ", " : "") + param_text(x.params[i]);
    s += ")";
    if (x.result) s += " -> " + type_text(*x.result);
    return s;
  }

  void declare(const ast::File& f, FileId file) {
    if (f.is_module) {
      Entity m = entity(EntityKind::Module, f.name.text, f.name.range);
      m.doc = doc(f, f.name.range);
      add(std::move(m));
    }
    for (const ast::TerminalDecl& t : f.terminals)
      for (const ast::Name& n : t.symbols) {
        std::uint32_t id = first(EntityKind::Terminal, n.text);
        if (id == kNone) {
          Entity e = entity(EntityKind::Terminal, n.text, n.range);
          e.doc = doc(f, t.range);
          id = add(std::move(e));
        }
        d_.terminal_decls.emplace_back(id, &t);
      }
    for (const ast::Rule& r : f.rules) {
      if (first(EntityKind::Terminal, r.lhs.text) != kNone) continue;
      std::uint32_t id = first(EntityKind::NonTerminal, r.lhs.text);
      if (id == kNone) {
        Entity e = entity(EntityKind::NonTerminal, r.lhs.text, r.lhs.range);
        e.doc = doc(f, r.range);
        id = add(std::move(e));
      }
      d_.rules.emplace_back(id, &r);
    }
    for (const ast::Attributes& block : f.attributes) declare_attributes(f, block);
    for (const ast::Extern& x : f.externs) {
      if (first(EntityKind::Builtin, x.name.text) != kNone) continue;
      Entity e = entity(EntityKind::Builtin, x.name.text, x.name.range);
      e.detail = signature(x);
      e.doc = doc(f, x.range);
      add(std::move(e));
    }
    (void)file;
  }

  void declare_attributes(const ast::File& f, const ast::Attributes& block) {
    std::string applies = block.scope == ir::AttrScope::AllTerminals      ? "every terminal"
                          : block.scope == ir::AttrScope::AllNonTerminals ? "every non-terminal"
                                                                          : "";
    std::vector<std::string> names;
    for (const ast::Name& n : block.symbols) {
      names.push_back(n.text);
      applies += (applies.empty() ? "" : ", ") + n.text;
    }
    for (const ast::AttrDecl& a : block.attrs) {
      Entity e = entity(EntityKind::Attribute, a.name.text, a.name.range);
      e.attr_kind = a.kind;
      e.host = a.host;
      e.type = type_text(a.type);
      e.detail = applies;
      e.doc = doc(f, a.range);
      std::uint32_t id = add(std::move(e));
      d_.attr_scopes.push_back({id, block.scope, names});
    }
  }

  // The attribute `name` of the symbol or scheme variable `object` (kNone: any symbol).
  std::uint32_t attribute(std::string_view name, std::uint32_t object) const {
    bool terminal = false, known = object != kNone;
    std::string_view symbol;
    if (known) {
      const Entity& o = d_.entities[object];
      terminal = o.kind == EntityKind::Terminal ||
                 (o.kind == EntityKind::SchemeVariable && o.type == "terminal");
      if (o.kind == EntityKind::Terminal || o.kind == EntityKind::NonTerminal) symbol = o.name;
      known = o.kind != EntityKind::Local && o.kind != EntityKind::Parameter;
    }
    std::uint32_t fallback = kNone;
    for (const AttrScopeInfo& s : d_.attr_scopes) {
      if (d_.entities[s.entity].name != name) continue;
      if (fallback == kNone) fallback = s.entity;
      if (!known) continue;
      bool applies = s.scope == ir::AttrScope::AllTerminals ? terminal
                     : s.scope == ir::AttrScope::AllNonTerminals
                         ? !terminal
                         : std::find(s.symbols.begin(), s.symbols.end(), symbol) != s.symbols.end();
      if (applies) return s.entity;
    }
    return fallback;
  }

  void refer(const ast::File& f) {
    for (const ast::Use& u : f.uses)
      occur(u.module.range, first(EntityKind::Module, u.module.text));
    if (f.is_module) occur(f.name.range, first(EntityKind::Module, f.name.text), true);
    for (const ast::TerminalDecl& t : f.terminals) {
      for (const ast::Name& n : t.symbols) occur(n.range, symbol(n.text), true);
      std::uint32_t object = t.symbols.empty() ? kNone : symbol(t.symbols.front().text);
      std::vector<Binding> none;
      for (const auto& [name, value] : t.values) {
        occur(name.range, attribute(name.text, object));
        expr(value, none);
      }
    }
    for (const ast::Attributes& block : f.attributes) {
      for (const ast::Name& n : block.symbols) occur(n.range, symbol(n.text));
      std::vector<Binding> none;
      for (const ast::AttrDecl& a : block.attrs) {
        const auto& scopes = d_.attr_scopes;
        auto it = std::find_if(scopes.begin(), scopes.end(), [&](const AttrScopeInfo& s) {
          return d_.entities[s.entity].declaration == a.name.range;
        });
        if (it != scopes.end()) occur(a.name.range, it->entity, true);
        if (a.default_value) expr(a.default_value, none);
      }
    }
    for (const ast::Extern& x : f.externs) {
      std::uint32_t fn = first(EntityKind::Builtin, x.name.text);
      occur(x.name.range, fn, true);
      std::vector<Binding> none;
      for (const ast::Param& p : x.params) param(p, none);
    }
    for (const ast::Start& s : f.starts) start(s);
    for (const ast::Rule& r : f.rules) rule(r);
    for (const ast::Scheme& s : f.schemes) scheme(s);
  }

  // Declares a parameter entity and binds it.
  void param(const ast::Param& p, std::vector<Binding>& scope) {
    if (p.default_value) expr(p.default_value, scope);
    Entity e = entity(EntityKind::Parameter, p.name.text, p.name.range);
    e.type = type_text(p.type);
    e.detail = param_text(p);
    std::uint32_t id = add(std::move(e));
    occur(p.name.range, id, true);
    scope.push_back({id});
  }

  void start(const ast::Start& s) {
    std::vector<Binding> scope;
    std::uint32_t sym = symbol(s.symbol.text);
    occur(s.symbol.range, sym);
    if (sym != kNone) scope.push_back({sym});
    for (const ast::Param& p : s.params) param(p, scope);
    block(s.block, scope);
  }

  void rule(const ast::Rule& r) {
    std::uint32_t lhs = symbol(r.lhs.text);
    occur(r.lhs.range, lhs, true);
    for (const ast::Alternative& alt : r.alternatives) {
      std::vector<Binding> scope;
      if (lhs != kNone) scope.push_back({lhs});
      for (const ast::Name& n : alt.symbols) {
        std::uint32_t s = symbol(n.text);
        occur(n.range, s);
        if (s != kNone) scope.push_back({s});
      }
      block(alt.block, scope);
    }
  }

  void scheme(const ast::Scheme& s) {
    std::vector<Binding> scope;
    auto variable = [&](const ast::Name& n, const char* kind) {
      if (n.text.empty()) return;
      Entity e = entity(EntityKind::SchemeVariable, n.text, n.range);
      e.type = kind;
      std::uint32_t id = add(std::move(e));
      occur(n.range, id, true);
      scope.push_back({id});
    };
    variable(s.symbol_var, s.kind == ir::SchemeKind::Terminal ? "terminal" : "nonterminal");
    variable(s.lhs_var, "nonterminal");
    for (const ast::Param& p : s.params) param(p, scope);
    block(s.body, scope);
  }

  void block(const std::vector<ast::Stmt>& stmts, std::vector<Binding>& scope) {
    std::size_t mark = scope.size();
    for (const ast::Stmt& s : stmts) stmt(s, scope);
    scope.resize(mark);
  }

  void local(const ast::Name& n, std::vector<Binding>& scope) {
    Entity e = entity(EntityKind::Local, n.text, n.range);
    std::uint32_t id = add(std::move(e));
    occur(n.range, id, true);
    scope.push_back({id});
  }

  void stmt(const ast::Stmt& s, std::vector<Binding>& scope) {
    expr(s.target, scope);
    expr(s.value, scope);
    if (s.kind == ast::StmtKind::Let) local(s.name, scope);
    if (s.kind == ast::StmtKind::For) {
      std::size_t mark = scope.size();
      local(s.name, scope);
      block(s.body, scope);
      scope.resize(mark);
    }
  }

  std::uint32_t lookup(std::string_view name, const std::vector<Binding>& scope) const {
    for (auto it = scope.rbegin(); it != scope.rend(); ++it)
      if (d_.entities[it->entity].name == name) return it->entity;
    return symbol(name);
  }

  // Walks an expression; returns the entity a Name or Index-of-Name stands for.
  std::uint32_t expr(const ast::Expr* e, std::vector<Binding>& scope) {
    if (!e) return kNone;
    switch (e->kind) {
      case ast::ExprKind::Name: {
        std::uint32_t id = lookup(e->text, scope);
        occur(e->text_range, id);
        return id;
      }
      case ast::ExprKind::Call: {
        occur(e->text_range, first(EntityKind::Builtin, e->text));
        for (const ast::Expr* a : e->args) expr(a, scope);
        return kNone;
      }
      case ast::ExprKind::Member: {
        std::uint32_t object = e->args.empty() ? kNone : expr(e->args[0], scope);
        occur(e->text_range, attribute(e->text, object));
        return kNone;
      }
      case ast::ExprKind::Index: {
        std::uint32_t object = e->args.empty() ? kNone : expr(e->args[0], scope);
        for (std::size_t i = 1; i < e->args.size(); ++i) expr(e->args[i], scope);
        return object;
      }
      default:
        for (const ast::Expr* a : e->args) expr(a, scope);
        return kNone;
    }
  }

  AnalysisData& d_;
  std::map<std::pair<EntityKind, std::string>, std::uint32_t> globals_;
};

}  // namespace

void build_index(AnalysisData& data) {
  Indexer(data).run();
}

}  // namespace mpg::ide
