// SPDX-License-Identifier: Apache-2.0
// Compiles an ir::Grammar into the PCFG engine's flat tables and computes the unit and
// left-corner closures (Stolcke 1995, Sec. 4.5, 4.7) sparsely: strongly connected components in
// topological order, with a guarded dense Eigen inversion only inside cyclic ones (grammar/).
#include "grammar/compiled_grammar.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mpg::grammar {
// Named rather than anonymous: CompiledGrammar's closure cache holds a ClosureBuilder.
namespace closure_build {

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

/// One production A → B… of a relation (unit or left corner) over the non-terminals.
struct Edge {
  std::uint32_t from, to, production;
  double prob;
};

/// A closure R = (I − P)⁻¹ = Σₖ Pᵏ (Stolcke 1995, Sec. 4.5 and 4.7), with its
/// Viterbi (max-product) and chain-count counterparts, as sparse rows over non-terminal codes:
/// row A holds every B with A ⇒* B, the diagonal first, then the others in order of their first
/// appearance in the relation's edges. A non-terminal outside the relation has the identity row.
struct Closure {
  std::vector<std::uint32_t> begin;  // size nonterminals + 1
  std::vector<ClosureEntry> rows;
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

/// P aggregated per pair (a, b) of local indices: parallel productions A → B… add up.
struct Arc {
  std::uint32_t to = 0;
  double prob = 0.0;       ///< P[a][b] = Σ ρ
  std::uint64_t mult = 0;  ///< number of productions a → b
  double best_log = -std::numeric_limits<double>::infinity();
  std::uint32_t best_production = kNone;  ///< the most probable one (first on ties)
};

/// Strongly connected components of the arc graph (Tarjan 1972, iterative): comp[v] is the
/// component of v, and components are numbered in reverse topological order, so every arc
/// leaving component k enters a component below k.
std::uint32_t strong_components(const std::vector<std::uint32_t>& arc_begin,
                                const std::vector<Arc>& arcs, std::vector<std::uint32_t>& comp) {
  const auto n = static_cast<std::uint32_t>(arc_begin.size() - 1);
  std::vector<std::uint32_t> index(n, kNone), low(n, 0), stack, next_arc(n, 0);
  std::vector<std::uint8_t> on_stack(n, 0);
  std::vector<std::uint32_t> call;
  comp.assign(n, kNone);
  std::uint32_t counter = 0, components = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != kNone) continue;
    call.push_back(root);
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    next_arc[root] = arc_begin[root];
    while (!call.empty()) {
      const std::uint32_t v = call.back();
      if (next_arc[v] < arc_begin[v + 1]) {
        const std::uint32_t w = arcs[next_arc[v]++].to;
        if (index[w] == kNone) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          next_arc[w] = arc_begin[w];
          call.push_back(w);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      call.pop_back();
      if (!call.empty()) low[call.back()] = std::min(low[call.back()], low[v]);
      if (low[v] == index[v]) {
        std::uint32_t w = kNone;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          comp[w] = components;
        } while (w != v);
        ++components;
      }
    }
  }
  return components;
}

/// R = (I − P)⁻¹ component by component. Ordering the non-terminals by strongly connected
/// components makes P block triangular, so for a in component C
///   R[a][·] = Σ_{c∈C} Q[a][c] · T_c,  Q = (I − P_CC)⁻¹,  T_c = e_c + Σ_{c→y, y∉C} P[c][y] R[y][·],
/// with the rows R[y] of later components already known. Q is 1 for an acyclic singleton and a
/// guarded dense inverse only inside a cyclic component. For a non-negative P, R exists with
/// R ≥ 0 exactly when every diagonal block has spectral radius below 1 (Σₖ Pᵏ converges). The
/// Viterbi closure is the same recursion in the (max, +) semiring with a Floyd–Warshall W in
/// place of Q; chain counts are infinite from every node of a cyclic component.
///
/// The builder holds the steps' shared state: the non-terminals that occur in an edge (local
/// indices), their arcs, the strongly connected components, and the rows R[a][·] filled in
/// component order (successors first), with a dense scratch row reset after each use. The
/// structure (members, arcs, components) depends only on which edges there are; set_values()
/// gives the arcs new probabilities for the same edges, and run() computes the closure again.
class ClosureBuilder {
 public:
  ClosureBuilder(std::uint32_t nonterminals, const std::vector<Edge>& edges, const char* what)
      : nonterminals_(nonterminals), what_(what), local_(nonterminals, kNone) {
    for (const Edge& e : edges)
      for (std::uint32_t v : {e.from, e.to})
        if (local_[v] == kNone) {
          local_[v] = static_cast<std::uint32_t>(members_.size());
          members_.push_back(v);
        }
    un_ = static_cast<std::uint32_t>(members_.size());
    group_arcs(edges);
    order_components();
    row_.resize(un_);
    acc_value_.assign(un_, 0.0);
    acc_vit_.assign(un_, kNegInf);
    acc_chains_.assign(un_, 0);
    acc_first_.assign(un_, kNone);
    mark_.assign(un_, 0);
  }

  /// The arcs' P, best production and multiplicity from `edges`: the same edges (in the same
  /// order) as the constructor's, with any probabilities. The sums run in the constructor's
  /// order, so equal probabilities give equal bits.
  void set_values(const std::vector<Edge>& edges) {
    for (Arc& arc : arcs_) {
      arc.prob = 0.0;
      arc.mult = 0;
      arc.best_log = kNegInf;
      arc.best_production = kNone;
    }
    for (std::size_t i = 0; i < order_.size(); ++i) {
      const Edge& e = edges[order_[i]];
      Arc& arc = arcs_[arc_of_[i]];
      arc.prob += e.prob;
      arc.mult = sat_add(arc.mult, 1);
      const double lv = std::log(e.prob);
      if (lv > arc.best_log) {
        arc.best_log = lv;
        arc.best_production = e.production;
      }
    }
  }

  /// The closure of the current arc values; `g` names the symbols of an error.
  Expected<Closure> run(const CompiledGrammar& g) {
    g_ = &g;
    for (std::vector<Entry>& row : row_) row.clear();
    for (std::uint32_t k = 0; k < ncomp_; ++k) {
      const std::span<const std::uint32_t> nodes(comp_nodes_.data() + comp_begin_[k],
                                                 comp_begin_[k + 1] - comp_begin_[k]);
      auto inverse = invert_component(k, nodes);
      if (!inverse) return make_error(inverse.error());
      leaving_sums(k, nodes);
      if (auto failed = combine_rows(nodes, *inverse)) return *failed;
    }
    return sparse_rows();
  }

 private:
  static constexpr double kNegInf = -std::numeric_limits<double>::infinity();

  struct Entry {
    std::uint32_t to;
    double value, viterbi_log;
    std::uint64_t chains;
    std::uint32_t first_production;
  };
  /// Q = (I − P_CC)⁻¹ and the best chains W inside one component, with the first production of
  /// each best chain (row-major, size² entries); Q = 1 and W = 0 for an acyclic singleton.
  struct ComponentInverse {
    bool cyclic = false;
    Eigen::MatrixXd q = Eigen::MatrixXd::Ones(1, 1), w = Eigen::MatrixXd::Zero(1, 1);
    std::vector<std::uint32_t> first;
  };

  // Arcs grouped by source and sorted by target; stable, so parallel productions stay in
  // production order (the first of equally probable ones is the Viterbi choice).
  void group_arcs(const std::vector<Edge>& edges) {
    arc_begin_.assign(un_ + 1, 0);
    order_.resize(edges.size());
    std::iota(order_.begin(), order_.end(), 0U);
    std::stable_sort(order_.begin(), order_.end(), [&](std::uint32_t x, std::uint32_t y) {
      const std::uint32_t ax = local_[edges[x].from], ay = local_[edges[y].from];
      return ax != ay ? ax < ay : local_[edges[x].to] < local_[edges[y].to];
    });
    arc_of_.resize(order_.size());
    std::uint32_t last_from = kNone;
    for (std::size_t i = 0; i < order_.size(); ++i) {
      const Edge& e = edges[order_[i]];
      const std::uint32_t a = local_[e.from], b = local_[e.to];
      if (a != last_from || arcs_.back().to != b) {
        arcs_.push_back({b, 0.0, 0, kNegInf, kNone});
        ++arc_begin_[a + 1];
        last_from = a;
      }
      arc_of_[i] = static_cast<std::uint32_t>(arcs_.size() - 1);
    }
    std::partial_sum(arc_begin_.begin(), arc_begin_.end(), arc_begin_.begin());
    set_values(edges);
  }

  // The components and, per component, its nodes in ascending local index.
  void order_components() {
    ncomp_ = strong_components(arc_begin_, arcs_, comp_);
    comp_begin_.assign(ncomp_ + 1, 0);
    comp_nodes_.resize(un_);
    for (std::uint32_t v = 0; v < un_; ++v) ++comp_begin_[comp_[v] + 1];
    std::partial_sum(comp_begin_.begin(), comp_begin_.end(), comp_begin_.begin());
    std::vector<std::uint32_t> fill(comp_begin_.begin(), comp_begin_.end() - 1);
    for (std::uint32_t v = 0; v < un_; ++v) comp_nodes_[fill[comp_[v]]++] = v;
  }

  Error inconsistent(std::span<const std::uint32_t> cycle, const std::string& detail) const {
    std::vector<ir::SymbolId> names;
    for (std::uint32_t v : cycle) names.push_back(g_->symbol_of(members_[v]));
    std::string msg =
        std::string("inconsistent grammar: the ") + what_ + " closure (I - P)^-1 " + detail;
    if (!names.empty()) msg += " (cycle through " + join_names(g_->symbols(), names) + ")";
    return Error{msg};
  }

  Expected<ComponentInverse> invert_component(std::uint32_t k,
                                              std::span<const std::uint32_t> nodes) const {
    ComponentInverse inv;
    const auto m = static_cast<Eigen::Index>(nodes.size());
    const auto um = nodes.size();
    inv.first.assign(um * um, kNone);
    inv.cyclic = um > 1;
    for (std::uint32_t a : nodes)
      for (std::uint32_t i = arc_begin_[a]; i < arc_begin_[a + 1]; ++i)
        if (arcs_[i].to == a) inv.cyclic = true;
    if (!inv.cyclic) return inv;
    auto at = [&](std::uint32_t v) {
      return static_cast<Eigen::Index>(std::lower_bound(nodes.begin(), nodes.end(), v) -
                                       nodes.begin());
    };
    Eigen::MatrixXd p = Eigen::MatrixXd::Zero(m, m);
    Eigen::MatrixXd& w = inv.w;
    w = Eigen::MatrixXd::Constant(m, m, kNegInf);
    for (Eigen::Index i = 0; i < m; ++i)
      for (std::uint32_t x = arc_begin_[nodes[static_cast<std::size_t>(i)]];
           x < arc_begin_[nodes[static_cast<std::size_t>(i)] + 1]; ++x) {
        const Arc& arc = arcs_[x];
        if (comp_[arc.to] != k) continue;
        const Eigen::Index j = at(arc.to);
        p(i, j) = arc.prob;
        w(i, j) = arc.best_log;
        inv.first[static_cast<std::size_t>(i) * um + static_cast<std::size_t>(j)] =
            arc.best_production;
      }
    const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(m, m) - p;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    lu.setThreshold(1e-12);
    if (!lu.isInvertible())
      return inconsistent(nodes, "is singular: a cycle carries probability 1");
    inv.q = lu.inverse();
    const double residual = (a * inv.q - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff();
    if (!std::isfinite(residual) || residual > 1e-8)
      return inconsistent(nodes, "is numerically singular");
    best_chains(um, inv);
    return inv;
  }

  // Floyd–Warshall in the (max, +) semiring. Cycles have product < 1 once the inversion
  // succeeded, so best chains are simple paths.
  static void best_chains(std::size_t um, ComponentInverse& inv) {
    Eigen::MatrixXd& w = inv.w;
    for (std::size_t i = 0; i < um; ++i) {
      w(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = 0.0;
      inv.first[i * um + i] = kNone;
    }
    for (std::size_t c = 0; c < um; ++c)
      for (std::size_t i = 0; i < um; ++i) {
        const double ic = w(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c));
        if (ic == kNegInf) continue;
        for (std::size_t j = 0; j < um; ++j) {
          const double cand = ic + w(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(j));
          double& ij = w(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
          if (cand > ij && i != j) {
            ij = cand;
            inv.first[i * um + j] = inv.first[i * um + c];
          }
        }
      }
  }

  void touch(std::uint32_t x) {
    if (!mark_[x]) {
      mark_[x] = 1;
      touched_.push_back(x);
    }
  }

  // T_c (value), U_c (Viterbi) and K_c (counts) for each c of component k, over the arcs that
  // leave the component (their rows are final).
  void leaving_sums(std::uint32_t k, std::span<const std::uint32_t> nodes) {
    t_.assign(nodes.size(), {});
    for (std::size_t ci = 0; ci < nodes.size(); ++ci) {
      const std::uint32_t c = nodes[ci];
      touch(c);
      acc_value_[c] = 1.0;
      acc_vit_[c] = 0.0;
      acc_chains_[c] = 1;
      for (std::uint32_t x = arc_begin_[c]; x < arc_begin_[c + 1]; ++x) {
        const Arc& arc = arcs_[x];
        if (comp_[arc.to] == k) continue;
        for (const Entry& e : row_[arc.to]) {
          touch(e.to);
          acc_value_[e.to] += arc.prob * e.value;
          acc_chains_[e.to] = sat_add(acc_chains_[e.to], sat_mul(arc.mult, e.chains));
          const double v = arc.best_log + e.viterbi_log;
          if (v > acc_vit_[e.to]) {
            acc_vit_[e.to] = v;
            acc_first_[e.to] = arc.best_production;
          }
        }
      }
      std::sort(touched_.begin(), touched_.end());
      for (std::uint32_t x : touched_) {
        t_[ci].push_back({x, acc_value_[x], acc_vit_[x], acc_chains_[x], acc_first_[x]});
        reset(x);
      }
      touched_.clear();
    }
  }

  void reset(std::uint32_t x) {
    acc_value_[x] = 0.0;
    acc_vit_[x] = kNegInf;
    acc_chains_[x] = 0;
    acc_first_[x] = kNone;
    mark_[x] = 0;
  }

  // R[a][·] = Σ_c Q[a][c] T_c and V[a][·] = max_c W[a][c] + U_c; the error when a row does not
  // converge.
  std::optional<Error> combine_rows(std::span<const std::uint32_t> nodes,
                                    const ComponentInverse& inv) {
    const std::size_t um = nodes.size();
    for (std::size_t ai = 0; ai < um; ++ai) {
      const std::uint32_t a = nodes[ai];
      if (!inv.cyclic) {
        row_[a] = std::move(t_[0]);
      } else {
        for (std::size_t ci = 0; ci < um; ++ci) {
          const double qac = inv.q(static_cast<Eigen::Index>(ai), static_cast<Eigen::Index>(ci));
          const double wac = inv.w(static_cast<Eigen::Index>(ai), static_cast<Eigen::Index>(ci));
          for (const Entry& e : t_[ci]) {
            touch(e.to);
            acc_value_[e.to] += qac * e.value;
            const double v = wac + e.viterbi_log;
            if (v > acc_vit_[e.to]) {
              acc_vit_[e.to] = v;
              acc_first_[e.to] = ci == ai ? e.first_production : inv.first[ai * um + ci];
            }
          }
        }
        std::sort(touched_.begin(), touched_.end());
        for (std::uint32_t x : touched_) {
          row_[a].push_back(
              {x, acc_value_[x], acc_vit_[x], kInfinite, x == a ? kNone : acc_first_[x]});
          reset(x);
        }
        touched_.clear();
      }
      for (const Entry& e : row_[a])
        if (!std::isfinite(e.value) || e.value <= 0.0 || e.value > 1e12)
          return inconsistent(inv.cyclic ? nodes : std::span<const std::uint32_t>{},
                              "does not converge: a cycle carries probability >= 1");
    }
    return std::nullopt;
  }

  // Sparse rows over codes: the diagonal first, then the others by local index.
  Closure sparse_rows() const {
    Closure out;
    out.begin.assign(nonterminals_ + 1, 0);
    for (std::uint32_t x = 0; x < nonterminals_; ++x) {
      out.begin[x] = static_cast<std::uint32_t>(out.rows.size());
      const std::uint32_t lx = local_[x];
      if (lx == kNone) {
        out.rows.push_back({x, 1.0, 0.0, 1, kNone});
        continue;
      }
      for (const Entry& e : row_[lx])
        if (e.to == lx) out.rows.push_back({x, e.value, 0.0, e.chains, kNone});
      for (const Entry& e : row_[lx])
        if (e.to != lx)
          out.rows.push_back(
              {members_[e.to], e.value, e.viterbi_log, e.chains, e.first_production});
    }
    out.begin[nonterminals_] = static_cast<std::uint32_t>(out.rows.size());
    return out;
  }

  std::uint32_t nonterminals_;
  const char* what_;
  const CompiledGrammar* g_ = nullptr;  ///< of the current run()
  std::vector<std::uint32_t> local_, members_;
  std::uint32_t un_ = 0;
  std::vector<std::uint32_t> arc_begin_;
  std::vector<Arc> arcs_;
  std::vector<std::uint32_t> order_;   ///< edge indices, grouped by source, then by target
  std::vector<std::uint32_t> arc_of_;  ///< the arc of each edge of order_
  std::vector<std::uint32_t> comp_, comp_begin_, comp_nodes_;
  std::uint32_t ncomp_ = 0;
  std::vector<std::vector<Entry>> row_;  ///< R, V and the counts per local index
  std::vector<std::vector<Entry>> t_;    ///< T_c, U_c and K_c per c of the current component
  std::vector<double> acc_value_, acc_vit_;
  std::vector<std::uint64_t> acc_chains_;
  std::vector<std::uint32_t> acc_first_, touched_;
  std::vector<std::uint8_t> mark_;
};

}  // namespace closure_build

/// The closure builders of the last full build_closures() and which productions had ρ > 0 then.
struct CompiledGrammar::ClosureCache::Impl {
  std::vector<std::uint8_t> positive;
  closure_build::ClosureBuilder unit, left_corner;
};

CompiledGrammar::ClosureCache::ClosureCache() = default;
CompiledGrammar::ClosureCache::~ClosureCache() = default;
CompiledGrammar::ClosureCache::ClosureCache(const ClosureCache& /*other*/) {}
CompiledGrammar::ClosureCache& CompiledGrammar::ClosureCache::operator=(const ClosureCache& other) {
  if (this != &other) impl.reset();
  return *this;
}
CompiledGrammar::ClosureCache::ClosureCache(ClosureCache&& other) noexcept = default;
CompiledGrammar::ClosureCache& CompiledGrammar::ClosureCache::operator=(
    ClosureCache&& other) noexcept = default;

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
        return Error{"a production of '" + symbols.name(rule.lhs) +
                     "' has an empty right-hand side"};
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

void CompiledGrammar::build_tables() {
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
  std::vector<std::uint32_t> fill_nt(nt_prods_begin_.begin(), nt_prods_begin_.end() - 1);
  std::vector<std::uint32_t> fill_first(first_begin_.begin(), first_begin_.end() - 1);
  for (std::uint32_t p = 0; p < np; ++p) {
    if (prob_[p] <= 0.0) continue;
    nt_prods_[fill_nt[lhs_[p]]++] = p;
    if (!unit_[p]) first_prods_[fill_first[rhs(p)[0]]++] = p;
  }
}

Expected<void> CompiledGrammar::build_closures() {
  const std::uint32_t nnt = nonterminal_count_, np = production_count();
  // The closures' structure depends on which productions have ρ > 0: the last build's, reused
  // while that set is the same (an EM fit's M-steps keep it).
  std::vector<std::uint8_t> positive(np);
  for (std::uint32_t p = 0; p < np; ++p) positive[p] = prob_[p] > 0.0 ? 1 : 0;
  const bool same = closures_.impl && closures_.impl->positive == positive;
  if (!same) build_tables();
  std::vector<closure_build::Edge> unit_edges, lc_edges;
  for (std::uint32_t p = 0; p < np; ++p) {
    if (prob_[p] <= 0.0) continue;
    const std::uint32_t first = rhs(p)[0];
    if (!is_nonterminal(first)) continue;
    lc_edges.push_back({lhs_[p], first, p, prob_[p]});
    if (unit_[p]) unit_edges.push_back({lhs_[p], first, p, prob_[p]});
  }
  if (same) {
    closures_.impl->unit.set_values(unit_edges);
    closures_.impl->left_corner.set_values(lc_edges);
  } else {
    closures_.impl.reset(new ClosureCache::Impl{
        std::move(positive), closure_build::ClosureBuilder(nnt, unit_edges, "unit-production"),
        closure_build::ClosureBuilder(nnt, lc_edges, "left-corner")});
  }
  auto unit = closures_.impl->unit.run(*this);
  if (!unit) return Error{unit.error()};
  auto lc = closures_.impl->left_corner.run(*this);
  if (!lc) return Error{lc.error()};

  unit_row_begin_ = std::move(unit->begin);
  unit_row_ = std::move(unit->rows);
  lc_row_begin_ = std::move(lc->begin);
  lc_row_ = std::move(lc->rows);
  // Columns of R_U by transposition: the diagonal first, then the rows A in row order.
  unit_col_begin_.assign(nnt + 1, 0);
  for (std::uint32_t a = 0; a < nnt; ++a)
    for (const ClosureEntry& e : unit_row(a)) ++unit_col_begin_[e.other + 1];
  std::partial_sum(unit_col_begin_.begin(), unit_col_begin_.end(), unit_col_begin_.begin());
  unit_col_.assign(unit_row_.size(), {});
  {
    std::vector<std::uint32_t> fill(unit_col_begin_.begin(), unit_col_begin_.end() - 1);
    for (std::uint32_t b = 0; b < nnt; ++b) unit_col_[fill[b]++] = unit_row(b)[0];
    for (std::uint32_t a = 0; a < nnt; ++a)
      for (const ClosureEntry& e : unit_row(a).subspan(1)) {
        ClosureEntry t = e;
        t.other = a;
        unit_col_[fill[e.other]++] = t;
      }
  }
  if (same) return {};  // the left-corner bitsets are structure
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
