// Compiles an ir::Grammar into the PCFG engine's flat tables and computes the unit and
// left-corner closures (Stolcke 1995, Sec. 4.5, 4.7) with a guarded Eigen inversion (grammar/).
#include "grammar/compiled_grammar.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mpg::grammar {
namespace {

constexpr std::uint64_t kInfinite = UINT64_MAX;

std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? kInfinite : r;
}
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
  if (a == 0 || b == 0) return 0;
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? kInfinite : r;
}

/// A closure R = (I − P)⁻¹ = Σₖ Pᵏ over the non-terminals, with its Viterbi (max-product) and
/// chain-count counterparts, for one relation (unit or left corner). `edges` are
/// (from, to, production, ρ).
struct Edge {
  std::uint32_t from, to, production;
  double prob;
};

struct Closure {
  // Only pairs (a, b) with a ⇒* b structurally; dense over `members` (local indices).
  std::vector<std::uint32_t> members;  // non-terminal codes in the relation
  Eigen::MatrixXd value;
  Eigen::MatrixXd viterbi_log;
  std::vector<std::uint64_t> chains;  // row-major
  std::vector<std::uint32_t> first_production;
  std::vector<std::uint8_t> reach;  // reflexive-transitive, row-major
};

std::string join_names(const ir::SymbolTable& symbols, const std::vector<ir::SymbolId>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < 6; ++i) {
    if (i) out += ", ";
    out += symbols.name(ids[i]);
  }
  if (ids.size() > 6) out += ", …";
  return out;
}

Expected<Closure> close(std::uint32_t nonterminals, const std::vector<Edge>& edges,
                        const char* what, const CompiledGrammar& g) {
  Closure c;
  std::vector<std::uint32_t> local(nonterminals, kNone);
  for (const Edge& e : edges)
    for (std::uint32_t v : {e.from, e.to})
      if (local[v] == kNone) {
        local[v] = static_cast<std::uint32_t>(c.members.size());
        c.members.push_back(v);
      }
  const auto n = static_cast<Eigen::Index>(c.members.size());
  const auto un = static_cast<std::size_t>(n);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::uint64_t> mult(un * un, 0);
  c.viterbi_log = Eigen::MatrixXd::Constant(n, n, -std::numeric_limits<double>::infinity());
  c.first_production.assign(un * un, kNone);
  for (const Edge& e : edges) {
    const std::uint32_t a = local[e.from], b = local[e.to];
    p(a, b) += e.prob;
    mult[a * un + b] = sat_add(mult[a * un + b], 1);
    const double lv = std::log(e.prob);
    if (lv > c.viterbi_log(a, b)) {
      c.viterbi_log(a, b) = lv;
      c.first_production[a * un + b] = e.production;
    }
  }
  // Structural reachability (reflexive-transitive), so that entries the inversion leaves at
  // rounding noise are exact zeros.
  c.reach.assign(un * un, 0);
  for (std::size_t a = 0; a < un; ++a) {
    std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(a)};
    c.reach[a * un + a] = 1;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (std::size_t w = 0; w < un; ++w)
        if (mult[v * un + w] && !c.reach[a * un + w]) {
          c.reach[a * un + w] = 1;
          stack.push_back(static_cast<std::uint32_t>(w));
        }
    }
  }
  // On a cycle: some v ⇒⁺ v.
  std::vector<std::uint8_t> cyclic(un, 0);
  for (std::size_t v = 0; v < un; ++v)
    for (std::size_t w = 0; w < un && !cyclic[v]; ++w)
      if (mult[v * un + w] && c.reach[w * un + v]) cyclic[v] = 1;

  auto inconsistent = [&](const std::string& detail) -> Error {
    std::vector<ir::SymbolId> names;
    for (std::size_t v = 0; v < un; ++v)
      if (cyclic[v]) names.push_back(g.symbol_of(c.members[v]));
    std::string msg = std::string("inconsistent grammar: the ") + what + " closure (I - P)^-1 " +
                      detail;
    if (!names.empty()) msg += " (cycle through " + join_names(g.symbols(), names) + ")";
    return Error{msg};
  };

  // R = (I − P)⁻¹. For a non-negative P it exists with R ≥ 0 exactly when the spectral radius
  // of P is below 1, i.e. when Σₖ Pᵏ converges; anything else is an inconsistent grammar.
  if (n > 0) {
    const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) - p;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    lu.setThreshold(1e-12);
    if (!lu.isInvertible()) return inconsistent("is singular: a cycle carries probability 1");
    c.value = lu.inverse();
    const double residual =
        (a * c.value - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
    if (!std::isfinite(residual) || residual > 1e-8)
      return inconsistent("is numerically singular");
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        double& v = c.value(i, j);
        if (!c.reach[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(j)]) {
          v = 0.0;
          continue;
        }
        if (!std::isfinite(v) || v <= 0.0 || v > 1e12)
          return inconsistent("does not converge: a cycle carries probability >= 1");
      }
  } else {
    c.value.resize(0, 0);
  }

  // Viterbi closure: max-product over chains (Floyd–Warshall in log space). Cycles have
  // product < 1 once the inversion succeeded, so the best chains are simple paths.
  for (Eigen::Index i = 0; i < n; ++i) {
    c.viterbi_log(i, i) = 0.0;
    c.first_production[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(i)] = kNone;
  }
  for (std::size_t k = 0; k < un; ++k)
    for (std::size_t i = 0; i < un; ++i) {
      const double ik = c.viterbi_log(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
      if (ik == -std::numeric_limits<double>::infinity()) continue;
      for (std::size_t j = 0; j < un; ++j) {
        const double cand =
            ik + c.viterbi_log(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j));
        double& ij = c.viterbi_log(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        if (cand > ij && i != j) {
          ij = cand;
          c.first_production[i * un + j] = c.first_production[i * un + k];
        }
      }
    }

  // Chain counts: chains[a] = e_a + Σ_{a→c} mult(a, c) · chains[c], infinite wherever a cycle
  // lies on a chain. A successor in another strongly connected component reaches strictly fewer
  // nodes, so ascending reach-set size visits successors first: O(u² + u·E), not u⁴.
  c.chains.assign(un * un, 0);
  std::vector<std::uint32_t> order(un), reach_size(un, 0);
  for (std::size_t a = 0; a < un; ++a) {
    order[a] = static_cast<std::uint32_t>(a);
    for (std::size_t b = 0; b < un; ++b) reach_size[a] += c.reach[a * un + b];
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return reach_size[x] < reach_size[y]; });
  for (std::uint32_t a : order) {
    std::uint64_t* row = c.chains.data() + std::size_t{a} * un;
    if (cyclic[a]) {
      for (std::size_t b = 0; b < un; ++b)
        if (c.reach[a * un + b]) row[b] = kInfinite;
      continue;
    }
    row[a] = 1;
    for (std::size_t k = 0; k < un; ++k) {
      const std::uint64_t m = mult[a * un + k];
      if (!m) continue;
      const std::uint64_t* sub = c.chains.data() + k * un;
      for (std::size_t b = 0; b < un; ++b) row[b] = sat_add(row[b], sat_mul(m, sub[b]));
    }
  }
  return c;
}

}  // namespace

Expected<CompiledGrammar> CompiledGrammar::compile(const ir::SymbolTable& symbols,
                                                   const ir::Grammar& grammar) {
  CompiledGrammar g;
  g.symbols_ = &symbols;
  if (grammar.start == ir::kNoSymbol || grammar.start >= symbols.size())
    return Error{"the grammar has no start symbol"};
  g.code_of_symbol_.assign(symbols.size(), kNone);
  // Non-terminals: one code per rule, in rule order, then symbols of non-terminal kind that are
  // used but have no rule (they derive nothing).
  for (const ir::Rule& rule : grammar.rules) {
    if (rule.lhs >= symbols.size() || symbols.is_terminal(rule.lhs))
      return Error{"a rule's left-hand side is not a non-terminal"};
    if (g.code_of_symbol_[rule.lhs] != kNone)
      return Error{"two rules for non-terminal '" + symbols.name(rule.lhs) + "'"};
    g.code_of_symbol_[rule.lhs] = static_cast<std::uint32_t>(g.symbol_of_code_.size());
    g.symbol_of_code_.push_back(rule.lhs);
  }
  for (const ir::Rule& rule : grammar.rules)
    for (const ir::Production& prod : rule.productions)
      for (ir::SymbolId s : prod.rhs) {
        if (s >= symbols.size()) return Error{"a production refers to an unknown symbol"};
        if (!symbols.is_terminal(s) && g.code_of_symbol_[s] == kNone) {
          g.code_of_symbol_[s] = static_cast<std::uint32_t>(g.symbol_of_code_.size());
          g.symbol_of_code_.push_back(s);
        }
      }
  if (symbols.is_terminal(grammar.start) || g.code_of_symbol_[grammar.start] == kNone ||
      !grammar.find_rule(grammar.start))
    return Error{"start symbol '" + symbols.name(grammar.start) + "' has no rule"};
  g.nonterminal_count_ = static_cast<std::uint32_t>(g.symbol_of_code_.size());
  for (ir::SymbolId s = 0; s < symbols.size(); ++s)
    if (symbols.is_terminal(s)) {
      g.code_of_symbol_[s] = static_cast<std::uint32_t>(g.symbol_of_code_.size());
      g.symbol_of_code_.push_back(s);
    }
  g.start_ = g.code_of_symbol_[grammar.start];

  g.rhs_begin_.push_back(0);
  for (std::uint32_t r = 0; r < grammar.rules.size(); ++r) {
    const ir::Rule& rule = grammar.rules[r];
    for (std::uint32_t k = 0; k < rule.productions.size(); ++k) {
      const ir::Production& prod = rule.productions[k];
      if (prod.rhs.empty())
        return Error{"a production of '" + symbols.name(rule.lhs) + "' has an empty right-hand side"};
      g.lhs_.push_back(g.code_of_symbol_[rule.lhs]);
      for (ir::SymbolId s : prod.rhs) g.rhs_codes_.push_back(g.code_of_symbol_[s]);
      g.rhs_begin_.push_back(static_cast<std::uint32_t>(g.rhs_codes_.size()));
      g.ref_.push_back({r, k});
      g.log_prob_.push_back(prod.log_prob);
      g.prob_.push_back(0.0);
      g.unit_.push_back(prod.rhs.size() == 1 && !symbols.is_terminal(prod.rhs[0]));
    }
  }
  const std::uint32_t np = g.production_count();
  for (std::uint32_t p = 0; p < np; ++p) {
    const auto r = g.rhs(p);
    for (std::uint32_t d = 0; d < r.size(); ++d) {
      g.state_next_.push_back(r[d]);
      g.state_prod_.push_back(p);
    }
    g.state_next_.push_back(kNone);
    g.state_prod_.push_back(p);
  }
  g.words_ = std::max<std::uint32_t>(1, (g.nonterminal_count_ + 63) / 64);
  if (auto ok = g.set_log_probs(g.log_prob_); !ok) return Error{ok.error()};
  return g;
}

Expected<void> CompiledGrammar::set_log_probs(std::span<const double> log_probs) {
  if (log_probs.size() != production_count())
    return Error{"set_log_probs: expected " + std::to_string(production_count()) +
                 " probabilities, got " + std::to_string(log_probs.size())};
  for (std::uint32_t p = 0; p < production_count(); ++p) {
    const double lp = log_probs[p];
    if (std::isnan(lp) || lp > 1e-9)
      return Error{"a production of '" + symbols_->name(symbol_of(lhs_[p])) +
                   "' has an invalid probability"};
  }
  std::vector<double> old_log_prob = log_prob_, old_prob = prob_;  // restored on failure
  for (std::uint32_t p = 0; p < production_count(); ++p) {
    log_prob_[p] = std::min(0.0, log_probs[p]);
    prob_[p] = std::exp(log_prob_[p]);
  }
  if (auto ok = build_closures(); !ok) {
    log_prob_ = std::move(old_log_prob);
    prob_ = std::move(old_prob);
    (void)build_closures();
    return ok;
  }
  return {};
}

Expected<void> CompiledGrammar::build_closures() {
  const std::uint32_t nnt = nonterminal_count_, ncode = code_count(), np = production_count();
  // Productions per non-terminal and by first symbol.
  nt_prods_begin_.assign(nnt + 1, 0);
  first_begin_.assign(ncode + 1, 0);
  for (std::uint32_t p = 0; p < np; ++p) {
    if (prob_[p] <= 0.0) continue;
    ++nt_prods_begin_[lhs_[p] + 1];
    if (!unit_[p]) ++first_begin_[rhs(p)[0] + 1];
  }
  std::partial_sum(nt_prods_begin_.begin(), nt_prods_begin_.end(), nt_prods_begin_.begin());
  std::partial_sum(first_begin_.begin(), first_begin_.end(), first_begin_.begin());
  nt_prods_.assign(nt_prods_begin_.back(), 0);
  first_prods_.assign(first_begin_.back(), 0);
  {
    std::vector<std::uint32_t> fill_nt(nt_prods_begin_.begin(), nt_prods_begin_.end() - 1);
    std::vector<std::uint32_t> fill_first(first_begin_.begin(), first_begin_.end() - 1);
    for (std::uint32_t p = 0; p < np; ++p) {
      if (prob_[p] <= 0.0) continue;
      nt_prods_[fill_nt[lhs_[p]]++] = p;
      if (!unit_[p]) first_prods_[fill_first[rhs(p)[0]]++] = p;
    }
  }

  std::vector<Edge> unit_edges, lc_edges;
  for (std::uint32_t p = 0; p < np; ++p) {
    if (prob_[p] <= 0.0) continue;
    const std::uint32_t first = rhs(p)[0];
    if (!is_nonterminal(first)) continue;
    lc_edges.push_back({lhs_[p], first, p, prob_[p]});
    if (unit_[p]) unit_edges.push_back({lhs_[p], first, p, prob_[p]});
  }
  auto unit = close(nnt, unit_edges, "unit-production", *this);
  if (!unit) return Error{unit.error()};
  auto lc = close(nnt, lc_edges, "left-corner", *this);
  if (!lc) return Error{lc.error()};

  // Sparse rows and columns (identity for non-terminals outside the relation).
  auto fill = [nnt](const Closure& c, bool by_column, std::vector<std::uint32_t>& begin,
                    std::vector<ClosureEntry>& out) {
    std::vector<std::uint32_t> local(nnt, kNone);
    for (std::uint32_t i = 0; i < c.members.size(); ++i) local[c.members[i]] = i;
    const std::size_t un = c.members.size();
    begin.assign(nnt + 1, 0);
    out.clear();
    for (std::uint32_t x = 0; x < nnt; ++x) {
      begin[x] = static_cast<std::uint32_t>(out.size());
      const std::uint32_t lx = local[x];
      // The diagonal first: it is what a constituent contributes to itself.
      ClosureEntry self{x, 1.0, 0.0, 1, kNone};
      if (lx != kNone) {
        self.value = c.value(lx, lx);
        self.chains = c.chains[lx * un + lx];
      }
      out.push_back(self);
      if (lx == kNone) continue;
      for (std::uint32_t ly = 0; ly < un; ++ly) {
        if (ly == lx) continue;
        const std::uint32_t a = by_column ? ly : lx, b = by_column ? lx : ly;
        if (!c.reach[a * un + b]) continue;
        out.push_back({c.members[ly], c.value(a, b), c.viterbi_log(a, b), c.chains[a * un + b],
                       c.first_production[a * un + b]});
      }
    }
    begin[nnt] = static_cast<std::uint32_t>(out.size());
  };
  fill(*unit, true, unit_col_begin_, unit_col_);
  fill(*unit, false, unit_row_begin_, unit_row_);
  fill(*lc, false, lc_row_begin_, lc_row_);
  lc_bits_.assign(std::size_t{nnt} * words_, 0);
  for (std::uint32_t y = 0; y < nnt; ++y)
    for (const ClosureEntry& e : left_corner_row(y))
      lc_bits_[std::size_t{y} * words_ + e.other / 64] |= std::uint64_t{1} << (e.other % 64);
  return {};
}

void apply_log_probs(const CompiledGrammar& compiled, std::span<const double> log_probs,
                     ir::Grammar& grammar) {
  for (std::uint32_t p = 0; p < compiled.production_count() && p < log_probs.size(); ++p) {
    const ProductionRef r = compiled.ref(p);
    grammar.rules[r.rule].productions[r.alternative].log_prob = log_probs[p];
  }
}

}  // namespace mpg::grammar
