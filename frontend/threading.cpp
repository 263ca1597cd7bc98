// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): the implied copy rules of threaded attributes, as UUAG
// and JastAdd give chained attributes. In a production A -> X1 … Xn, a threaded attribute `t`
// runs left to right through the occurrences that carry it: A.t into the first, each one's
// result into the next, the last one's result back into A.t. An assignment `X.t = …` written in
// the production (or by a scheme) replaces the implied copy into X.t (docs/language.md,
// "Threaded attributes").
#include <set>
#include <string>
#include <utility>

#include "frontend/checker.hpp"

namespace mpg::frontend {

namespace {

using Defined = std::set<std::pair<std::uint32_t, std::string>>;  // (occurrence, attribute)

// Collects every whole-attribute assignment `X.t = …` of `stmts`, loop bodies included.
void collect_defined(const ir::Program& p, const std::vector<ir::StmtId>& stmts, Defined& out) {
  for (ir::StmtId id : stmts) {
    const ir::Stmt& s = p.stmts[id];
    if (s.kind == ir::StmtKind::For) collect_defined(p, s.body, out);
    if (s.kind != ir::StmtKind::Assign || s.target == ir::kNoExpr) continue;
    const ir::Expr& t = p.exprs[s.target];
    if (t.kind == ir::ExprKind::Attr) out.emplace(t.index, t.text);
  }
}

// The position of the threaded (not extern) attribute `name` among `symbol`'s, or -1.
int threaded_index(const ir::Program& p, ir::SymbolId symbol, const std::string& name) {
  if (symbol == ir::kNoSymbol) return -1;
  const auto& attrs = p.symbol_attributes[symbol];
  for (std::size_t i = 0; i < attrs.size(); ++i) {
    const ir::AttrDecl& d = p.attributes[attrs[i]];
    if (d.name == name && d.kind == ir::AttrKind::Threaded && !d.host) return static_cast<int>(i);
  }
  return -1;
}

class CopyMaker {
 public:
  CopyMaker(ir::Program& program, const ir::FrameLayout& layout, const BlockInput& input)
      : p_(program), layout_(layout), input_(input) {}

  // The attribute reference `occurrence.name`, resolved to its slot.
  ir::ExprId attr(std::uint32_t occurrence, int index, SourceRange range) {
    ir::AttrId a = p_.symbol_attributes[layout_.occurrences[occurrence]][index];
    ir::Expr e;
    e.kind = ir::ExprKind::Attr;
    e.type = p_.attributes[a].type;
    e.range = range;
    e.index = occurrence;
    e.attr = a;
    e.slot = layout_.attr_offset[occurrence] + static_cast<std::uint32_t>(index);
    e.text = p_.attributes[a].name;
    return p_.add(std::move(e));
  }

  // `to.t = from.t`, positioned at the occurrence it feeds (or, into the parent, at the one it
  // comes from).
  ir::StmtId copy(std::uint32_t to, int to_index, std::uint32_t from, int from_index) {
    SourceRange at = input_.occurrence_ranges[to == 0 ? from : to];
    ir::Stmt s;
    s.kind = ir::StmtKind::Assign;
    s.range = at;
    s.target = attr(to, to_index, at);
    s.value = attr(from, from_index, at);
    return p_.add(std::move(s));
  }

  ir::TypeId type(std::uint32_t occurrence, int index) const {
    return p_.attributes[p_.symbol_attributes[layout_.occurrences[occurrence]][index]].type;
  }

 private:
  ir::Program& p_;
  const ir::FrameLayout& layout_;
  const BlockInput& input_;
};

}  // namespace

ImpliedCopies implied_copies(ir::Program& program, const BlockInput& input,
                             const ir::FrameLayout& layout,
                             const std::vector<const std::vector<ir::StmtId>*>& explicit_stmts) {
  const auto n = static_cast<std::uint32_t>(layout.occurrences.size());
  ImpliedCopies out;
  out.before_eval.resize(n);
  out.after_eval.resize(n);
  if (input.start_block) return out;  // no parent to thread from
  Defined defined;
  for (const auto* stmts : explicit_stmts) collect_defined(program, *stmts, defined);
  // The threaded attributes of the production, by name, in order of first occurrence.
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (layout.occurrences[k] == ir::kNoSymbol) continue;
    for (ir::AttrId a : program.symbol_attributes[layout.occurrences[k]]) {
      const ir::AttrDecl& d = program.attributes[a];
      if (d.kind == ir::AttrKind::Threaded && !d.host && seen.insert(d.name).second)
        names.push_back(d.name);
    }
  }
  CopyMaker make(program, layout, input);
  for (const std::string& name : names) {
    int lhs = threaded_index(program, layout.occurrences[0], name);
    std::uint32_t prev = 0;
    int prev_index = lhs;  // -1: nothing to copy from yet
    for (std::uint32_t k = 1; k < n; ++k) {
      int index = threaded_index(program, layout.occurrences[k], name);
      if (index < 0) continue;
      bool fits = prev_index >= 0 &&
                  program.types.assignable(make.type(prev, prev_index), make.type(k, index));
      if (fits && !defined.count({k, name}))
        out.before_eval[k].push_back(make.copy(k, index, prev, prev_index));
      prev = k;
      prev_index = index;
    }
    if (lhs < 0 || prev == 0 || defined.count({0, name})) continue;
    if (program.types.assignable(make.type(prev, prev_index), make.type(0, lhs)))
      out.after_eval[prev].push_back(make.copy(0, lhs, prev, prev_index));
  }
  return out;
}

}  // namespace mpg::frontend
