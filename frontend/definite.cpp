// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): definite assignment of synthesized attributes. A
// production must assign its left-hand side's synthesized attributes on every path before it
// reads them, and a parent may read a child's only if every production of the child assigns it
// (or it has a default); otherwise the read would see the type's zero (docs/language.md).
#include <fmt/format.h>
#include <map>
#include <set>

#include "frontend/checker.hpp"

namespace mpg::frontend {

namespace {

/// A read of a right-hand symbol's synthesized attribute, checked once all blocks are known.
struct ChildRead {
  ir::SymbolId symbol;
  ir::AttrId attr;
  SourceRange range;
};

class DefiniteAssignment {
 public:
  DefiniteAssignment(const ir::Program& program, Diagnostics& diagnostics)
      : p_(program), d_(diagnostics) {}

  void run() {
    for (const ir::Rule& rule : p_.grammar.rules)
      for (const ir::Production& prod : rule.productions)
        if (prod.block != ir::kNoBlock) production(rule.lhs, prod, p_.blocks[prod.block]);
    if (p_.start_block != ir::kNoBlock) production(ir::kNoSymbol, {}, p_.blocks[p_.start_block]);
    children();
  }

 private:
  /// Needs assignment: a synthesized attribute that the runtime does not compute and that has
  /// no default.
  bool tracked(ir::AttrId a) const {
    const ir::AttrDecl& d = p_.attributes[a];
    return d.kind == ir::AttrKind::Synthesized && !d.host && d.default_value == ir::kNoExpr;
  }

  void production(ir::SymbolId lhs, const ir::Production& prod, const ir::Block& block) {
    layout_ = &block.layout;
    std::set<ir::AttrId> assigned;
    for (ir::StmtId s : block.executed) stmt(s, assigned);
    if (lhs == ir::kNoSymbol) return;
    for (ir::AttrId a : p_.symbol_attributes[lhs])
      if (tracked(a) && !assigned.count(a)) leaves_[{lhs, a}].push_back(prod.range);
  }

  void stmt(ir::StmtId id, std::set<ir::AttrId>& assigned) {
    const ir::Stmt& s = p_.stmts[id];
    switch (s.kind) {
      case ir::StmtKind::Assign: {
        expr(s.value, assigned);
        const ir::Expr& t = p_.exprs[s.target];
        if (t.kind == ir::ExprKind::Attr && t.index == 0) {
          assigned.insert(t.attr);
        } else {
          expr(s.target, assigned);  // an element of it: the whole value must exist
        }
        return;
      }
      case ir::StmtKind::For: {
        expr(s.value, assigned);
        std::set<ir::AttrId> inside = assigned;  // the body may run zero times
        for (ir::StmtId b : s.body) stmt(b, inside);
        return;
      }
      case ir::StmtKind::Eval:
        return;
      default:
        expr(s.value, assigned);
        return;
    }
  }

  void expr(ir::ExprId id, const std::set<ir::AttrId>& assigned) {
    for_each_attr_read(p_, id, [&](const ir::Expr& x) {
      if (!tracked(x.attr)) return;
      if (x.index >= 1) {
        reads_.push_back({layout_->occurrences[x.index], x.attr, x.range});
      } else if (!assigned.count(x.attr) &&
                 reported_.insert({x.range.file, x.range.begin}).second) {
        const ir::AttrDecl& decl = p_.attributes[x.attr];
        auto& diag = d_.error(x.range, fmt::format("synthesized attribute '{}' is read before "
                                                   "it is assigned on every path",
                                                   decl.name));
        diag.notes.push_back(
            {decl.range, fmt::format("'{}' is declared here, without a default", decl.name)});
      }
    });
  }

  void children() {
    for (const ChildRead& r : reads_) {
      if (!reported_.insert({r.range.file, r.range.begin}).second) continue;
      const ir::AttrDecl& decl = p_.attributes[r.attr];
      const std::string& sym = p_.symbols.name(r.symbol);
      auto it = leaves_.find({r.symbol, r.attr});
      bool terminal = p_.symbols.is_terminal(r.symbol);
      if (!terminal && it == leaves_.end()) continue;
      auto& diag = d_.error(
          r.range, terminal ? fmt::format("'{}.{}' is never assigned: a terminal has no "
                                          "production to assign a synthesized attribute",
                                          sym, decl.name)
                            : fmt::format("'{}.{}' may be read unassigned: {} production{} of "
                                          "'{}' do{} not assign it",
                                          sym, decl.name, it->second.size(),
                                          it->second.size() == 1 ? "" : "s", sym,
                                          it->second.size() == 1 ? "es" : ""));
      if (!terminal)
        diag.notes.push_back({it->second.front(), "this production leaves it unassigned"});
      diag.notes.push_back(
          {decl.range, fmt::format("'{}' is declared here, without a default", decl.name)});
    }
  }

  const ir::Program& p_;
  Diagnostics& d_;
  const ir::FrameLayout* layout_ = nullptr;
  std::vector<ChildRead> reads_;
  std::map<std::pair<ir::SymbolId, ir::AttrId>, std::vector<SourceRange>> leaves_;
  std::set<std::pair<FileId, std::uint32_t>> reported_;
};

}  // namespace

void check_definite_assignment(const ir::Program& program, Diagnostics& diagnostics) {
  DefiniteAssignment(program, diagnostics).run();
}

}  // namespace mpg::frontend
