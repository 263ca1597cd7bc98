// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): builds each production's executed statement list. Schemes
// are instantiated per occurrence and every right-hand symbol gets an Eval point that respects the
// paper's convention (Sec. 8.1): a symbol is evaluated before its results are read, left to right.
#include <fmt/format.h>
#include <algorithm>

#include "frontend/checker.hpp"

namespace mpg::frontend {

std::string scheme_label(const ast::Scheme& s) {
  switch (s.kind) {
    case ir::SchemeKind::Terminal:
      return fmt::format("terminal {} in {}", s.symbol_var.text, s.lhs_var.text);
    case ir::SchemeKind::NonTerminal:
      return fmt::format("nonterminal {} in {}", s.symbol_var.text, s.lhs_var.text);
    case ir::SchemeKind::Start:
      return fmt::format("start {}", s.symbol_var.text);
  }
  return "";
}

namespace {
const char* scheme_title(const ast::Scheme& s) {
  switch (s.kind) {
    case ir::SchemeKind::Terminal:
      return "terminal";
    case ir::SchemeKind::NonTerminal:
      return "nonterminal";
    case ir::SchemeKind::Start:
      return "start";
  }
  return "";
}

bool triggers_eval(const Access& a, std::uint32_t occurrence) {
  return a.occurrence == occurrence && a.kind != Access::WriteInput;
}
}  // namespace

BlockBuilder::Instance BlockBuilder::instantiate(const BlockInput& input, std::uint32_t occurrence,
                                                 Scope& base) {
  Instance out;
  if (schemes_.empty()) return out;
  ir::SymbolId sym = input.occurrences[occurrence];
  bool terminal = program_.symbols.is_terminal(sym);
  for (const ast::Scheme* scheme : schemes_) {
    bool applies = input.start_block ? scheme->kind == ir::SchemeKind::Start
                                     : scheme->kind == (terminal ? ir::SchemeKind::Terminal
                                                                 : ir::SchemeKind::NonTerminal);
    if (!applies) continue;
    Scope scope;
    scope.occurrences = base.occurrences;
    scope.attr_offset = base.attr_offset;
    scope.scheme = scheme;
    scope.scheme_target = occurrence;
    scope.start_block = input.start_block;
    scope.params = input.params;
    scope.local_count = base.local_count;
    Diagnostics scratch;
    StatementLowering lowering(program_, scratch);
    std::uint32_t offset = static_cast<std::uint32_t>(out.stmts.size());
    for (ir::StmtId s : lowering.lower_block(scheme->body, scope)) out.stmts.push_back(s);
    const auto end = static_cast<std::uint32_t>(out.stmts.size());
    std::uint32_t eval = end;
    for (Access a : scope.accesses) {
      a.statement += offset;
      if (triggers_eval(a, occurrence)) eval = std::min(eval, a.statement);
      out.accesses.push_back(a);
    }
    out.begin.push_back(offset);
    out.end.push_back(end);
    out.eval.push_back(eval);
    out.scheme.push_back(scheme);
    base.local_count = scope.local_count;
    for (const Diagnostic& d : scratch.all()) {
      std::string key = fmt::format("{}|{}|{}|{}", static_cast<const void*>(scheme),
                                    program_.symbols.name(sym), d.range.begin, d.message);
      if (!reported_.insert(key).second) continue;
      auto& e =
          diagnostics_.error(d.range, fmt::format("scheme '{} {}' does not type-check for '{}': {}",
                                                  scheme_title(*scheme), scheme->symbol_var.text,
                                                  program_.symbols.name(sym), d.message));
      e.notes.push_back({input.occurrence_ranges[occurrence],
                         fmt::format("applied to '{}' here", program_.symbols.name(sym))});
    }
  }
  return out;
}

ir::Block BlockBuilder::build(const BlockInput& input) {
  ir::Block block;
  auto& layout = block.layout;
  layout.occurrences = input.occurrences;
  for (ir::SymbolId s : input.occurrences) {
    layout.attr_offset.push_back(layout.slot_count);
    if (s != ir::kNoSymbol)
      layout.slot_count += static_cast<std::uint32_t>(program_.symbol_attributes[s].size());
  }
  Scope scope;
  scope.occurrences = input.occurrences;
  scope.attr_offset = layout.attr_offset;
  scope.start_block = input.start_block;
  scope.params = input.params;
  StatementLowering lowering(program_, diagnostics_);
  static const std::vector<ast::Stmt> kNone;
  const auto& written_ast = input.written ? *input.written : kNone;
  block.written = lowering.lower_block(written_ast, scope);

  const std::uint32_t n = static_cast<std::uint32_t>(input.occurrences.size());
  const auto user_count = static_cast<std::uint32_t>(block.written.size());
  auto stmt_range = [&](std::uint32_t s) { return program_.stmts[block.written[s]].range; };

  // u_i: the first user statement that needs occurrence i evaluated; P_i = min over k ≥ i.
  std::vector<std::uint32_t> first_need(n, user_count), explicit_eval(n, user_count), point(n);
  std::vector<std::uint32_t> forced_by(n, 0);
  for (const Access& a : scope.accesses) {
    if (a.kind == Access::WriteInput) continue;
    first_need[a.occurrence] = std::min(first_need[a.occurrence], a.statement);
    if (a.kind == Access::Producible)
      explicit_eval[a.occurrence] = std::min(explicit_eval[a.occurrence], a.statement);
  }
  std::uint32_t running = user_count, running_by = 0;
  for (std::uint32_t i = n; i-- > 1;) {
    if (first_need[i] <= running) {
      running = first_need[i];
      running_by = i;
    }
    point[i] = running;
    forced_by[i] = running_by;
  }
  for (const Access& a : scope.accesses) {
    std::uint32_t i = a.occurrence;
    if (i == 0) continue;
    std::string name = lowering.occurrence_name(i, scope);
    auto what = [&] { return name + "." + program_.attributes[a.attr].name; };
    if (a.kind == Access::WriteInput && a.statement >= point[i]) {
      const bool threaded = program_.attributes[a.attr].kind == ir::AttrKind::Threaded;
      auto& d = diagnostics_.error(
          a.range, fmt::format("{} attribute '{}' is assigned after '{}' is evaluated, so '{}' "
                               "never sees it",
                               threaded ? "threaded" : "inherited", what(), name, name));
      d.notes.push_back(
          {stmt_range(point[i]),
           forced_by[i] == i
               ? fmt::format("'{}' is evaluated here", name)
               : fmt::format("'{}' is evaluated here, left to right before '{}'", name,
                             program_.symbols.name(input.occurrences[forced_by[i]]))});
    }
    if (a.kind == Access::ReadResult && explicit_eval[i] < user_count &&
        a.statement < explicit_eval[i]) {
      auto& d = diagnostics_.error(
          a.range, fmt::format("'{}' is read before '{}' is evaluated", what(), name));
      d.notes.push_back({stmt_range(explicit_eval[i]),
                         fmt::format("'{}' is evaluated by producible({}) here", name, name)});
    }
    if (a.kind == Access::Producible && a.statement == explicit_eval[i] && point[i] < a.statement &&
        forced_by[i] != i) {
      auto& d = diagnostics_.error(
          stmt_range(point[i]),
          fmt::format("'{}' needs '{}' evaluated first (symbols are evaluated left to right), but "
                      "'{}' is evaluated later by producible({})",
                      program_.symbols.name(input.occurrences[forced_by[i]]), name, name, name));
      d.notes.push_back({a.range, fmt::format("producible({}) is here", name)});
    }
  }

  assemble(input, scope, point, block);
  layout.local_count = scope.local_count;
  return block;
}

void BlockBuilder::check_instance(const BlockInput& input, std::uint32_t occurrence,
                                  const Instance& inst) {
  for (const Access& a : inst.accesses) {
    if (a.kind != Access::WriteInput || a.occurrence != occurrence) continue;
    std::size_t k = 0;
    while (k + 1 < inst.scheme.size() && a.statement >= inst.end[k]) ++k;
    if (a.statement < inst.eval[k]) continue;
    if (!reported_.insert(fmt::format("late|{}|{}", a.range.file, a.range.begin)).second) continue;
    const ir::AttrDecl& decl = program_.attributes[a.attr];
    const char* kind = decl.kind == ir::AttrKind::Threaded ? "threaded" : "inherited";
    auto& d = diagnostics_.error(
        a.range, fmt::format("scheme assigns {} attribute '{}' after the symbol is evaluated, so "
                             "the symbol never sees it",
                             kind, decl.name));
    d.notes.push_back(
        {program_.stmts[inst.stmts[inst.eval[k]]].range,
         fmt::format("the scheme evaluates '{}' here", inst.scheme[k]->symbol_var.text)});
    d.notes.push_back({input.occurrence_ranges[occurrence],
                       fmt::format("applied to '{}' here",
                                   program_.symbols.name(input.occurrences[occurrence]))});
    d.notes.push_back(
        {{},
         fmt::format("assign it before the scheme's first read of a result of '{}' "
                     "(or its producible({}))",
                     inst.scheme[k]->symbol_var.text, inst.scheme[k]->symbol_var.text)});
  }
}

void BlockBuilder::assemble(const BlockInput& input, Scope& scope,
                            const std::vector<std::uint32_t>& point, ir::Block& block) {
  const auto n = static_cast<std::uint32_t>(input.occurrences.size());
  const auto user_count = static_cast<std::uint32_t>(block.written.size());
  std::vector<Instance> instances(n);
  std::vector<const std::vector<ir::StmtId>*> explicit_stmts{&block.written};
  for (std::uint32_t i = 1; i < n; ++i) {
    instances[i] = instantiate(input, i, scope);
    explicit_stmts.push_back(&instances[i].stmts);
  }
  ImpliedCopies copies = implied_copies(program_, input, block.layout, explicit_stmts);
  // The scheme instance of each occurrence right before its point, with the occurrence's Eval
  // at the instance's own point, wrapped in the implied copies of its threaded attributes.
  // Each occurrence's scheme parts are composed around one Eval: the part of every scheme
  // before its own evaluation point (in declaration order), the implied copies into the
  // occurrence, the Eval, the copies of its result, then the part of every scheme after its
  // point, in the same order (docs/language.md, "Several schemes of one kind").
  std::vector<StmtOrigin> origins;
  auto push = [&](ir::StmtId id, StmtOrigin origin) {
    block.executed.push_back(id);
    origins.push_back(origin);
  };
  auto emit_occurrence = [&](std::uint32_t i) {
    const Instance& inst = instances[i];
    check_instance(input, i, inst);
    auto part = [&](std::size_t k, std::uint32_t from, std::uint32_t to) {
      for (std::uint32_t s = from; s < to; ++s)
        push(inst.stmts[s], {StmtOrigin::Scheme, inst.scheme[k], i});
    };
    for (std::size_t k = 0; k < inst.scheme.size(); ++k) part(k, inst.begin[k], inst.eval[k]);
    for (ir::StmtId c : copies.before_eval[i]) push(c, {StmtOrigin::Implied, nullptr, i});
    ir::Stmt eval;
    eval.kind = ir::StmtKind::Eval;
    eval.index = i;
    eval.range = input.occurrence_ranges[i];
    push(program_.add(eval), {StmtOrigin::Eval, nullptr, i});
    for (ir::StmtId c : copies.after_eval[i]) push(c, {StmtOrigin::Implied, nullptr, i});
    for (std::size_t k = 0; k < inst.scheme.size(); ++k) part(k, inst.eval[k], inst.end[k]);
  };
  for (std::uint32_t s = 0; s <= user_count; ++s) {
    for (std::uint32_t i = 1; i < n; ++i)
      if (point[i] == s) emit_occurrence(i);
    if (s < user_count) push(block.written[s], {StmtOrigin::Written, nullptr, 0});
  }
  check_dead_assignments(program_, input, block, origins, diagnostics_, reported_);
}

}  // namespace mpg::frontend
