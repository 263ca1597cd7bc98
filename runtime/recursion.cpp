// SPDX-License-Identifier: Apache-2.0
// Static checks of a lowered program (runtime/): the first non-terminal each production
// evaluates unconditionally, cycles of those from the start (left recursion the interpreter can
// never leave), and point literals of the wrong size.
#include "runtime/recursion.hpp"

#include <fmt/format.h>
#include <set>

namespace mpg::runtime {

namespace {

/// True when instruction `id` (or its body) holds an assert: it may stop the production.
bool may_fail(const Executable& exe, std::uint32_t id) {
  std::vector<std::uint32_t> work{id};
  while (!work.empty()) {
    const Instr& in = exe.instrs[work.back()];
    work.pop_back();
    if (in.op == InstrOp::Assert) return true;
    work.insert(work.end(), in.body.begin(), in.body.end());
  }
  return false;
}

/// The non-terminal occurrence production `c` evaluates before any statement that can fail,
/// or 0 when there is none.
std::uint32_t first_unconditional(const Executable& exe, const Code& c) {
  for (std::uint32_t id : c.top) {
    const Instr& in = exe.instrs[id];
    if (in.op == InstrOp::Eval) {
      if (!exe.symbols[c.occurrences[in.index]].terminal) return in.index;
      continue;
    }
    if (may_fail(exe, id)) return 0;
  }
  return 0;
}

}  // namespace

void report_endless_recursion(const Executable& exe, Diagnostics& diagnostics, bool as_error) {
  if (exe.start_symbol == ir::kNoSymbol) return;
  std::size_t n = exe.symbols.size();
  // Edges A -> B labelled with the production of A that evaluates B first.
  std::vector<std::vector<std::pair<ir::SymbolId, std::uint32_t>>> edges(n);
  for (std::uint32_t cid = 0; cid < exe.codes.size(); ++cid) {
    const Code& c = exe.codes[cid];
    if (c.lhs == ir::kNoSymbol) continue;
    if (std::uint32_t occ = first_unconditional(exe, c))
      edges[c.lhs].push_back({c.occurrences[occ], cid});
  }
  // Iterative DFS from the start over every production's symbols; a back edge closes a cycle.
  enum : std::uint8_t { kNew, kOnPath, kDone };
  std::vector<std::uint8_t> state(n, kNew);
  std::vector<bool> reported(n, false);
  struct Visit {
    ir::SymbolId symbol;
    std::size_t next;   // next child: edges first, then every right-hand symbol for reachability
    std::uint32_t via;  // the production that led here (for the cycle's notes)
  };
  std::vector<Visit> path{{exe.start_symbol, 0, UINT32_MAX}};
  state[exe.start_symbol] = kOnPath;
  // Children of each symbol: its first unconditional edges, then every right-hand symbol.
  std::vector<std::vector<std::pair<ir::SymbolId, std::uint32_t>>> kids = edges;
  for (ir::SymbolId s = 0; s < n; ++s)
    for (std::uint32_t cid : exe.symbols[s].productions)
      for (std::size_t i = 1; i < exe.codes[cid].occurrences.size(); ++i)
        kids[s].push_back({exe.codes[cid].occurrences[i], UINT32_MAX});
  while (!path.empty()) {
    Visit& v = path.back();
    if (v.next == kids[v.symbol].size()) {
      state[v.symbol] = kDone;
      path.pop_back();
      continue;
    }
    std::size_t n_edges = edges[v.symbol].size();
    auto [child, via] = kids[v.symbol][v.next];
    bool is_edge = v.next++ < n_edges;
    if (exe.symbols[child].terminal) continue;
    if (state[child] == kNew) {
      state[child] = kOnPath;
      path.push_back({child, 0, is_edge ? via : UINT32_MAX});
      continue;
    }
    if (state[child] != kOnPath || !is_edge || reported[child]) continue;
    // A cycle when every step from `child` down the path was an unconditional first edge.
    std::size_t from = path.size();
    while (from-- > 0 && path[from].symbol != child) {
    }
    bool unconditional = true;
    for (std::size_t k = from + 1; k < path.size(); ++k) unconditional &= path[k].via != UINT32_MAX;
    if (!unconditional) continue;
    std::string cycle;
    std::vector<std::uint32_t> productions;
    for (std::size_t k = from + 1; k < path.size(); ++k) productions.push_back(path[k].via);
    productions.push_back(via);
    for (std::size_t k = from; k < path.size(); ++k) {
      cycle += exe.symbols[path[k].symbol].name + " -> ";
      reported[path[k].symbol] = true;
    }
    cycle += exe.symbols[child].name;
    std::string message = fmt::format(
        "endless recursion: '{}' evaluates {}'{}' again before "
        "anything can fail, so `mpgc run` never terminates (the "
        "cycle {})",
        exe.symbols[child].name, productions.size() > 1 ? "other symbols and then " : "",
        exe.symbols[child].name, cycle);
    Diagnostic& d = as_error ? diagnostics.error(exe.codes[productions.front()].range, message)
                             : diagnostics.warning(Warning::LeftRecursion,
                                                   exe.codes[productions.front()].range, message);
    for (std::uint32_t cid : productions) {
      const Code& c = exe.codes[cid];
      d.notes.push_back(
          {c.range, fmt::format("'{}' evaluates '{}' first", c.label,
                                exe.symbols[c.occurrences[first_unconditional(exe, c)]].name)});
    }
    d.notes.push_back({{},
                       "write the recursion on the right ('A -> x A'), or assert something "
                       "before the recursive symbol is evaluated"});
  }
}

void check_point_literals(const ir::Program& program, const Executable& exe,
                          Diagnostics& diagnostics) {
  std::set<std::pair<FileId, std::uint32_t>> seen;
  for (const ir::Expr& e : program.exprs) {
    if (e.kind != ir::ExprKind::Call || program.functions[e.index].name != "point") continue;
    if (static_cast<int>(e.args.size()) == exe.n_dofs) continue;
    if (!seen.insert({e.range.file, e.range.begin}).second) continue;
    diagnostics.error(e.range, fmt::format("this point has {} coordinate{}, but the library's "
                                           "primitives have {} DOFs ({})",
                                           e.args.size(), e.args.size() == 1 ? "" : "s", exe.n_dofs,
                                           fmt::join(exe.dof_names, ", ")));
  }
}

}  // namespace mpg::runtime
