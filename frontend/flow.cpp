// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): attribute-flow warnings of one production's executed
// statements. An assignment to an attribute that a later assignment overwrites before anything
// reads it is dead (warning dead-assignment); when the later one is a scheme's, the scheme
// silently replaces the grammar's own (or another scheme's) value (warning scheme-overwrite).
#include <fmt/format.h>
#include <map>
#include <utility>

#include "frontend/checker.hpp"

namespace mpg::frontend {

namespace {

using Key = std::pair<std::uint32_t, ir::AttrId>;  // (occurrence, attribute)

class DeadAssignments {
 public:
  DeadAssignments(const ir::Program& program, const BlockInput& input, const ir::Block& block,
                  const std::vector<StmtOrigin>& origins, Diagnostics& diagnostics,
                  std::set<std::string>& reported)
      : p_(program),
        input_(input),
        block_(block),
        origins_(origins),
        d_(diagnostics),
        reported_(reported) {}

  void run() {
    for (std::size_t j = 0; j < block_.executed.size(); ++j) top(j);
  }

 private:
  // Every attribute an expression reads is no longer pending.
  void reads(ir::ExprId id) {
    for_each_attr_read(p_, id, [&](const ir::Expr& x) { pending_.erase({x.index, x.attr}); });
  }

  // A statement nested in a loop: it may run any number of times, so its assignments neither
  // kill a pending one nor become pending; what it touches counts as read.
  void nested(ir::StmtId id) {
    const ir::Stmt& s = p_.stmts[id];
    reads(s.value);
    reads(s.target);
    for (ir::StmtId b : s.body) nested(b);
  }

  void top(std::size_t j) {
    const ir::Stmt& s = p_.stmts[block_.executed[j]];
    if (s.kind == ir::StmtKind::Eval) {
      for (auto it = pending_.begin(); it != pending_.end();)
        it = it->first.first == s.index ? pending_.erase(it) : std::next(it);
      return;
    }
    if (s.kind == ir::StmtKind::For) {
      nested(block_.executed[j]);
      return;
    }
    reads(s.value);
    if (s.kind != ir::StmtKind::Assign || s.target == ir::kNoExpr) return;
    const ir::Expr& t = p_.exprs[s.target];
    if (t.kind != ir::ExprKind::Attr) {
      reads(s.target);  // an element: the rest of the value stays
      return;
    }
    Key key{t.index, t.attr};
    if (auto it = pending_.find(key); it != pending_.end()) report(it->second, j, t);
    pending_[key] = j;
  }

  std::string what(const ir::Expr& t) const {
    if (input_.occurrences[t.index] == ir::kNoSymbol) return t.text;
    std::string name = p_.symbols.name(input_.occurrences[t.index]);
    std::uint32_t same = 0, index = 0;
    for (std::uint32_t k = 0; k < input_.occurrences.size(); ++k)
      if (input_.occurrences[k] == input_.occurrences[t.index]) {
        ++same;
        if (k == t.index) index = same;
      }
    if (same > 1) name += fmt::format("[{}]", index);
    return name + "." + t.text;
  }

  void report(std::size_t first, std::size_t second, const ir::Expr& t) {
    const StmtOrigin& a = origins_[first];
    const StmtOrigin& b = origins_[second];
    if (a.kind == StmtOrigin::Implied || b.kind == StmtOrigin::Implied) return;
    // The grammar's own statement after a scheme's overrides it on purpose.
    if (a.kind == StmtOrigin::Scheme && b.kind == StmtOrigin::Written) return;
    const SourceRange at = p_.stmts[block_.executed[first]].range;
    const SourceRange by = p_.stmts[block_.executed[second]].range;
    if (!reported_.insert(fmt::format("dead|{}|{}|{}|{}", at.file, at.begin, by.file, by.begin))
             .second)
      return;
    const bool across =
        b.kind == StmtOrigin::Scheme && (a.kind == StmtOrigin::Written || a.scheme != b.scheme);
    if (!across) {
      auto& w = d_.warning(Warning::DeadAssignment, at,
                           fmt::format("the value assigned to '{}' is overwritten before "
                                       "anything reads it",
                                       a.kind == StmtOrigin::Scheme ? t.text : what(t)));
      w.notes.push_back({by, "it is assigned again here"});
      return;
    }
    const std::string overwriter = "scheme '" + scheme_label(*b.scheme) + "'";
    SourceRange where = a.kind == StmtOrigin::Written ? at : by;
    auto& w = d_.warning(
        Warning::SchemeOverwrite, where,
        a.kind == StmtOrigin::Written
            ? fmt::format("{} overwrites this assignment to '{}' before anything reads it",
                          overwriter, what(t))
            : fmt::format("{} overwrites the value scheme '{}' assigned to '{}' before anything "
                          "reads it",
                          overwriter, scheme_label(*a.scheme), what(t)));
    if (a.kind == StmtOrigin::Written) {
      w.notes.push_back({by, fmt::format("the scheme assigns it here, applied to '{}'",
                                         p_.symbols.name(input_.occurrences[b.occurrence]))});
    } else {
      w.notes.push_back({at, "the earlier scheme assigns it here"});
    }
    w.notes.push_back({input_.occurrence_ranges[b.occurrence],
                       fmt::format("the schemes apply to '{}' here",
                                   p_.symbols.name(input_.occurrences[b.occurrence]))});
    w.notes.push_back({{},
                       "schemes run after the production's own statements that come before "
                       "the symbol's evaluation point (docs/language.md, \"Several schemes of "
                       "one kind\")"});
  }

  const ir::Program& p_;
  const BlockInput& input_;
  const ir::Block& block_;
  const std::vector<StmtOrigin>& origins_;
  Diagnostics& d_;
  std::set<std::string>& reported_;
  std::map<Key, std::size_t> pending_;  // assigned, not read yet: the statement's index
};

}  // namespace

void check_dead_assignments(const ir::Program& program, const BlockInput& input,
                            const ir::Block& block, const std::vector<StmtOrigin>& origins,
                            Diagnostics& diagnostics, std::set<std::string>& reported) {
  DeadAssignments(program, input, block, origins, diagnostics, reported).run();
}

}  // namespace mpg::frontend

namespace mpg::frontend {

namespace {

using SymAttr = std::pair<ir::SymbolId, ir::AttrId>;
using FlowState = std::map<std::pair<std::uint32_t, ir::AttrId>, bool>;  // produced?

// Definite assignment along the threaded flows: which values of threaded attributes without a
// default may still be the type's zero when they are read. A child's result is produced when
// its input was and its productions keep it so, or when they produce it themselves.
class ThreadedFlow {
 public:
  ThreadedFlow(const ir::Program& program, Diagnostics& diagnostics)
      : p_(program), d_(diagnostics) {}

  void run() {
    bool any = false;
    for (ir::AttrId a = 0; a < p_.attributes.size(); ++a) any = any || tracked(a);
    if (!any) return;
    for (bool changed = true; changed;) {  // results, from optimistic to the fixpoint
      changed = false;
      for_each_production([&](ir::SymbolId lhs, const ir::Block& block) {
        for (bool in : {true, false}) {
          FlowState end = simulate(
              block, [&](ir::AttrId) { return in; }, false);
          for (ir::AttrId a : p_.symbol_attributes[lhs]) {
            if (!tracked(a) || end[{0, a}]) continue;
            auto& out = in ? out_if_produced_ : out_if_not_;
            changed = out.insert({lhs, a}).second || changed;
          }
        }
      });
    }
    record_ = true;
    std::size_t before = 0;
    do {  // inputs, from none unproduced to the fixpoint
      before = unproduced_in_.size();
      each_block(false);
    } while (unproduced_in_.size() != before);
    each_block(true);
  }

 private:
  bool tracked(ir::AttrId a) const {
    const ir::AttrDecl& d = p_.attributes[a];
    return d.kind == ir::AttrKind::Threaded && !d.host && d.default_value == ir::kNoExpr;
  }

  template <typename F>
  void for_each_production(F&& f) {
    for (const ir::Rule& rule : p_.grammar.rules)
      for (const ir::Production& prod : rule.productions)
        if (prod.block != ir::kNoBlock) f(rule.lhs, p_.blocks[prod.block]);
  }

  void each_block(bool report) {
    for_each_production([&](ir::SymbolId lhs, const ir::Block& block) {
      simulate(
          block,
          [&](ir::AttrId a) {
            return !unproduced_in_.count({lhs, a});
          },
          report);
    });
    if (p_.start_block != ir::kNoBlock)
      simulate(
          p_.blocks[p_.start_block], [](ir::AttrId) { return true; }, report);
  }

  template <typename In>
  FlowState simulate(const ir::Block& block, In&& in, bool report) {
    layout_ = &block.layout;
    report_ = report;
    FlowState state;
    for (std::uint32_t k = 0; k < layout_->occurrences.size(); ++k) {
      if (layout_->occurrences[k] == ir::kNoSymbol) continue;
      for (ir::AttrId a : p_.symbol_attributes[layout_->occurrences[k]])
        if (tracked(a)) state[{k, a}] = k == 0 && in(a);
    }
    for (ir::StmtId s : block.executed) stmt(s, state);
    return state;
  }

  // Whether the value of `id` is produced; reports (in the report pass) each unproduced read.
  bool value(ir::ExprId id, const FlowState& state) {
    bool produced = true;
    for_each_attr_read(p_, id, [&](const ir::Expr& x) {
      if (!tracked(x.attr)) return;
      auto it = state.find({x.index, x.attr});
      if (it == state.end() || it->second) return;
      produced = false;
      if (report_) report(x);
    });
    return produced;
  }

  void stmt(ir::StmtId id, FlowState& state) {
    const ir::Stmt& s = p_.stmts[id];
    switch (s.kind) {
      case ir::StmtKind::Assign: {
        // A plain copy (an implied one, or sequencing's `B.t = A.t`) passes the value on
        // without using it; the read that uses it is reported instead.
        const ir::Expr& v = p_.exprs[s.value];
        bool copy = v.kind == ir::ExprKind::Attr && tracked(v.attr);
        bool produced = copy ? state[{v.index, v.attr}] : value(s.value, state);
        const ir::Expr& t = p_.exprs[s.target];
        if (t.kind == ir::ExprKind::Attr && state.count({t.index, t.attr}))
          state[{t.index, t.attr}] = produced;
        else if (t.kind != ir::ExprKind::Attr)
          value(s.target, state);
        return;
      }
      case ir::StmtKind::For: {
        value(s.value, state);
        FlowState inside = state;  // the body may run zero times
        for (ir::StmtId b : s.body) stmt(b, inside);
        for (auto& [key, produced] : state) produced = produced && inside[key];
        return;
      }
      case ir::StmtKind::Eval:
        eval(s, state);
        return;
      default:
        value(s.value, state);
        return;
    }
  }

  void eval(const ir::Stmt& s, FlowState& state) {
    ir::SymbolId x = layout_->occurrences[s.index];
    if (p_.symbols.is_terminal(x)) return;  // a terminal hands on what it got
    for (ir::AttrId a : p_.symbol_attributes[x]) {
      if (!tracked(a)) continue;
      bool& produced = state[{s.index, a}];
      if (!produced && record_ && unproduced_in_.insert({x, a}).second) lost_[{x, a}] = s.range;
      produced = produced ? !out_if_produced_.count({x, a}) : !out_if_not_.count({x, a});
    }
  }

  void report(const ir::Expr& x) {
    if (!reported_.insert({x.range.file, x.range.begin}).second) return;
    const ir::AttrDecl& decl = p_.attributes[x.attr];
    ir::SymbolId sym = layout_->occurrences[x.index];
    auto& e = d_.error(x.range, fmt::format("threaded attribute '{}' may be read before a value "
                                            "is produced for it on some path",
                                            decl.name));
    e.notes.push_back(
        {decl.range, fmt::format("'{}' is declared here, without a default", decl.name)});
    if (auto it = lost_.find({sym, x.attr}); x.index == 0 && it != lost_.end())
      e.notes.push_back({it->second, fmt::format("'{}' is evaluated here without a value for "
                                                 "'{}'",
                                                 p_.symbols.name(sym), decl.name)});
    e.notes.push_back({{},
                       fmt::format("give '{}' a default, or assign it in the start block (its "
                                   "value then flows through the implied copies)",
                                   decl.name)});
  }

  const ir::Program& p_;
  Diagnostics& d_;
  const ir::FrameLayout* layout_ = nullptr;
  bool report_ = false;
  bool record_ = false;                             // record inputs (after the results' fixpoint)
  std::set<SymAttr> out_if_produced_, out_if_not_;  // results that may be unproduced
  std::set<SymAttr> unproduced_in_;                 // inputs that may arrive unproduced
  std::map<SymAttr, SourceRange> lost_;             // an occurrence evaluated without one
  std::set<std::pair<FileId, std::uint32_t>> reported_;
};

}  // namespace

void check_threaded_flow(const ir::Program& program, Diagnostics& diagnostics) {
  ThreadedFlow(program, diagnostics).run();
}

}  // namespace mpg::frontend
