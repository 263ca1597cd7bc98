// SPDX-License-Identifier: Apache-2.0
// The search bounds of a lowered program (runtime/): inside mass and Viterbi probability per
// symbol by fixed-point iteration; and its static checks: cycles from which no derivation can
// finish, and point literals of the wrong size.
#include "runtime/recursion.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace mpg::runtime {

namespace {

constexpr double kNoDerivation = -std::numeric_limits<double>::infinity();

/// The non-terminal symbols that production `c` evaluates, in its order of Eval points.
std::vector<ir::SymbolId> evaluated_nonterminals(const Executable& exe, const Code& c) {
  std::vector<ir::SymbolId> out;
  for (std::uint32_t id : c.top) {
    const Instr& in = exe.instrs[id];
    if (in.op == InstrOp::Eval && !exe.symbols[c.occurrences[in.index]].terminal)
      out.push_back(c.occurrences[in.index]);
  }
  return out;
}

/// One sweep of the fixed-point iteration of `value` (a probability per symbol, in [0, 1]):
/// value_A = combine over the productions p of A of rho_p * prod_B value_B. Returns the
/// largest change.
template <class Combine>
double sweep(const Executable& exe, const std::vector<std::vector<ir::SymbolId>>& rhs,
             std::vector<double>& value, Combine combine) {
  double change = 0.0;
  for (ir::SymbolId a = 0; a < exe.symbols.size(); ++a) {
    const SymbolInfo& info = exe.symbols[a];
    if (info.terminal || info.productions.empty()) continue;
    double total = 0.0;
    for (std::uint32_t cid : info.productions) {
      double x = exe.codes[cid].probability;
      for (ir::SymbolId b : rhs[cid]) x *= value[b];
      total = combine(total, x);
    }
    change = std::max(change, std::abs(total - value[a]));
    value[a] = total;
  }
  return change;
}

}  // namespace

void compute_search_bounds(Executable& exe) {
  const std::size_t n = exe.symbols.size();
  std::vector<std::vector<ir::SymbolId>> rhs(exe.codes.size());
  std::size_t size = 1;
  for (std::uint32_t cid = 0; cid < exe.codes.size(); ++cid) {
    rhs[cid] = evaluated_nonterminals(exe, exe.codes[cid]);
    size += rhs[cid].size() + 1;
  }
  std::vector<double> inside(n, 0.0), viterbi(n, 0.0);
  for (ir::SymbolId s = 0; s < n; ++s)
    if (exe.symbols[s].terminal) inside[s] = viterbi[s] = 1.0;
  // Kleene iteration from 0 converges to the least fixed point: geometrically for a grammar
  // whose derivations end with probability 1 at a rate below 1 (the usual case), as 1/t for a
  // critical one; the sweeps are capped at kBoundWork symbol visits in all.
  constexpr std::size_t kBoundWork = 20'000'000;
  const std::size_t max_sweeps = std::max<std::size_t>(200, kBoundWork / size);
  auto add = [](double t, double x) { return t + x; };
  auto max = [](double t, double x) { return std::max(t, x); };
  for (std::size_t t = 0; t < max_sweeps; ++t)
    if (sweep(exe, rhs, inside, add) <= 1e-15) break;
  // Max-product: no cycle raises a probability, so n + 1 sweeps reach the fixed point.
  for (std::size_t t = 0; t <= n; ++t)
    if (sweep(exe, rhs, viterbi, max) == 0.0) break;
  exe.log_inside.resize(n);
  exe.log_viterbi.resize(n);
  for (ir::SymbolId s = 0; s < n; ++s) {
    exe.log_inside[s] = inside[s] > 0.0 ? std::log(std::min(inside[s], 1.0)) : kNoDerivation;
    exe.log_viterbi[s] = viterbi[s] > 0.0 ? std::log(viterbi[s]) : kNoDerivation;
  }
  for (Code& c : exe.codes) {
    const std::size_t k = c.top.size();
    c.rest_inside.assign(k + 1, 0.0);
    c.rest_viterbi.assign(k + 1, 0.0);
    for (std::size_t i = k; i-- > 0;) {
      c.rest_inside[i] = c.rest_inside[i + 1];
      c.rest_viterbi[i] = c.rest_viterbi[i + 1];
      const Instr& in = exe.instrs[c.top[i]];
      if (in.op != InstrOp::Eval || exe.symbols[c.occurrences[in.index]].terminal) continue;
      c.rest_inside[i] += exe.log_inside[c.occurrences[in.index]];
      c.rest_viterbi[i] += exe.log_viterbi[c.occurrences[in.index]];
    }
  }
}

void report_endless_recursion(const Executable& exe, Diagnostics& diagnostics, bool as_error) {
  if (exe.start_symbol == ir::kNoSymbol) return;
  const std::size_t n = exe.symbols.size();
  // Reachable non-terminals without a finite derivation (ln Z = -inf). From each, the first
  // such symbol that its first production evaluates leads, by finiteness, into a cycle.
  std::vector<bool> reachable(n, false), reported(n, false);
  std::vector<ir::SymbolId> work{exe.start_symbol};
  reachable[exe.start_symbol] = true;
  while (!work.empty()) {
    ir::SymbolId s = work.back();
    work.pop_back();
    for (std::uint32_t cid : exe.symbols[s].productions)
      for (ir::SymbolId b : evaluated_nonterminals(exe, exe.codes[cid]))
        if (!reachable[b]) reachable[b] = true, work.push_back(b);
  }
  auto stuck_child = [&](std::uint32_t cid) {
    for (ir::SymbolId b : evaluated_nonterminals(exe, exe.codes[cid]))
      if (exe.log_inside[b] == kNoDerivation) return b;
    return ir::kNoSymbol;
  };
  for (ir::SymbolId a = 0; a < n; ++a) {
    const SymbolInfo& info = exe.symbols[a];
    if (!reachable[a] || info.terminal || info.productions.empty() || reported[a] ||
        exe.log_inside[a] != kNoDerivation)
      continue;
    std::vector<ir::SymbolId> path{a};
    std::vector<std::uint32_t> via;
    while (true) {
      std::uint32_t cid = exe.symbols[path.back()].productions.front();
      ir::SymbolId next = stuck_child(cid);
      if (next == ir::kNoSymbol) break;
      via.push_back(cid);
      auto seen = std::find(path.begin(), path.end(), next);
      if (seen != path.end()) {
        const auto first = seen - path.begin();
        path.erase(path.begin(), path.begin() + first);
        via.erase(via.begin(), via.begin() + first);
        path.push_back(next);
        break;
      }
      path.push_back(next);
    }
    if (path.size() < 2 || path.front() != path.back() || reported[path.front()]) continue;
    std::string cycle;
    for (ir::SymbolId s : path) {
      cycle += (cycle.empty() ? "" : " -> ") + exe.symbols[s].name;
      reported[s] = true;
    }
    std::string message = fmt::format(
        "endless recursion: no derivation of '{}' can ever finish, since every production in the "
        "cycle {} evaluates a symbol of the cycle again",
        exe.symbols[path.front()].name, cycle);
    const SourceRange at = exe.codes[via.front()].range;
    Diagnostic& d = as_error ? diagnostics.error(at, message)
                             : diagnostics.warning(Warning::LeftRecursion, at, message);
    for (std::uint32_t cid : via)
      d.notes.push_back({exe.codes[cid].range,
                         fmt::format("'{}' evaluates '{}', which has no finite derivation",
                                     exe.codes[cid].label, exe.symbols[stuck_child(cid)].name)});
    d.notes.push_back({{}, "give one of them a production that ends (a base case)"});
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
