// SPDX-License-Identifier: Apache-2.0
// The outside pass over the Earley hypergraph and EM re-estimation (Baker 1979; Stolcke 1995,
// Sec. 5.2) of the PCFG engine (grammar/). The chart's edges are replayed in reverse creation
// order, which is a reverse topological order because there are no ε-productions.
#include "grammar/inside_outside.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "grammar/chart.hpp"

namespace mpg::grammar {
namespace {

using detail::Chart;

// Leo links sorted by position (counting sort into link_order, link_at[i] .. link_at[i+1]).
void sort_links(Chart& c) {
  c.link_at.assign(std::size_t{c.n} + 2, 0);
  for (const detail::LeoLink& l : c.links) ++c.link_at[l.position + 1];
  for (std::uint32_t i = 1; i < c.link_at.size(); ++i) c.link_at[i] += c.link_at[i - 1];
  c.link_order.resize(c.links.size());
  c.touched.assign(c.link_at.begin(), c.link_at.end() - 1);  // next free slot per position
  for (std::uint32_t l = 0; l < c.links.size(); ++l)
    c.link_order[c.touched[c.links[l].position]++] = l;
  c.link_mass.assign(c.links.size(), 0.0);
}

// Unit productions on the chains a ⇒* b of a link that carried posterior mass `mass`: a unit
// production U → V is used R_U[a][U] · ρ · R_U[V][b] / R_U[a][b] times per use of the link.
void leo_unit_counts(const CompiledGrammar& g, Chart& c, std::uint32_t a, std::uint32_t b,
                     double mass, std::span<double> counts) {
  const std::span<const ClosureEntry> row = g.unit_row(a);
  if (row.size() == 1 && a == b && row[0].value == 1.0) return;  // no unit production below a
  ++c.stamp;
  for (const ClosureEntry& e : g.unit_column(b)) {
    c.nt_stamp[e.other] = c.stamp;
    c.leo_value[e.other] = e.value;
  }
  const double per = mass / c.leo_value[a];
  for (const ClosureEntry& e : row)
    for (std::uint32_t p : g.productions_of(e.other)) {
      if (!g.is_unit(p)) continue;
      const std::uint32_t v = g.rhs(p)[0];
      if (c.nt_stamp[v] == c.stamp) counts[p] += per * e.value * g.prob(p) * c.leo_value[v];
    }
}

// The links at position j, after every step beyond j: each passes the posterior mass that went
// through it to its waiting item w (as outside ω(w) = mass / γ̃(w)), to the unit productions of
// its chain, to the production of w (below the top, whose item T counts itself) and to its
// parent.
void leo_links_at(const CompiledGrammar& g, Chart& c, std::uint32_t j, double weight,
                  std::span<double> counts) {
  for (std::uint32_t k = c.link_at[j]; k < c.link_at[j + 1]; ++k) {
    const std::uint32_t l = c.link_order[k];
    const double mass = c.link_mass[l];
    if (mass == 0.0) continue;
    const detail::LeoLink& link = c.links[l];
    const double w_inside = c.items[link.wait].inside;
    if (w_inside > 0.0) c.outside_item[link.wait] += mass / w_inside;
    leo_unit_counts(g, c, link.via, link.lhs, weight * mass, counts);
    if (link.parent != kNone) {
      counts[g.state_production(c.items[link.wait].state)] += weight * mass;
      c.link_mass[link.parent] += mass;
    }
  }
}

// Outside probabilities, normalized so that outside × inside is a posterior: the root starts at
// 1/β̃(START, 0, n). Adds weight · posterior of every production use to counts.
void outside_pass(const CompiledGrammar& g, Chart& c, double weight, std::span<double> counts) {
  const std::uint32_t nnt = g.nonterminal_count();
  c.outside_item.assign(c.items.size(), 0.0);
  c.outside_cons.assign(c.cons.size(), 0.0);
  if (c.outside_prime.size() < nnt) {
    c.outside_prime.assign(nnt, 0.0);
    c.nt_cons.assign(nnt, kNone);
    c.nt_stamp.assign(nnt, 0);
    c.prime_stamp.assign(nnt, 0);
    c.leo_value.assign(nnt, 0.0);
    c.leo_stamp.assign(nnt, 0);
    c.leo_link_of.assign(nnt, kNone);
  }
  sort_links(c);
  c.outside_cons[c.root] = 1.0 / c.cons[c.root].inside;
  for (std::uint32_t j = c.n; j >= 1; --j) {
    leo_links_at(g, c, j, weight, counts);
    for (std::uint32_t gi = c.step_group_begin[j + 1]; gi-- > c.step_group_begin[j];) {
      const detail::Group& grp = c.groups[gi];
      // Edges fed by this group's constituents: target = left · child.
      for (std::uint32_t e = grp.edge_end; e-- > grp.edge_begin;) {
        const detail::Edge& edge = c.edges[e];
        const double w = c.outside_item[edge.target];
        if (w == 0.0) continue;
        if (edge.left != kNone) {
          c.outside_item[edge.left] += w * c.cons[edge.child].inside;
          c.outside_cons[edge.child] += w * c.items[edge.left].inside;
        } else {
          c.outside_cons[edge.child] += w * g.prob(g.state_production(c.items[edge.target].state));
        }
      }
      // β = R_U β'  ⇒  ω' = R_Uᵀ ω.
      ++c.stamp;
      for (std::uint32_t ci = grp.cons_begin; ci < grp.cons_end; ++ci) {
        c.nt_cons[c.cons[ci].nt] = ci;
        c.nt_stamp[c.cons[ci].nt] = c.stamp;
      }
      c.touched.clear();
      for (std::uint32_t ci = grp.cons_begin; ci < grp.cons_end; ++ci) {
        const double w = c.outside_cons[ci];
        if (w == 0.0) continue;
        for (const ClosureEntry& e : g.unit_row(c.cons[ci].nt)) {
          if (c.prime_stamp[e.other] != c.stamp) {
            c.prime_stamp[e.other] = c.stamp;
            c.outside_prime[e.other] = 0.0;
            c.touched.push_back(e.other);
          }
          c.outside_prime[e.other] += w * e.value;
        }
      }
      // Unit productions A → C inside the closure: E[c] = ω'(A) ρ β(C).
      for (std::uint32_t a : c.touched)
        for (std::uint32_t p : g.productions_of(a)) {
          if (!g.is_unit(p)) continue;
          const std::uint32_t child = g.rhs(p)[0];
          if (c.nt_stamp[child] != c.stamp) continue;
          counts[p] += weight * c.outside_prime[a] * g.prob(p) * c.cons[c.nt_cons[child]].inside;
        }
      // Leo completions: the items of B get the outside of the top, times the link's product.
      for (std::uint32_t e = grp.leo_begin; e < grp.leo_end; ++e) {
        const detail::LeoCompletion& lc = c.completions[e];
        const std::uint32_t b = c.links[lc.link].lhs;
        c.leo_stamp[b] = c.stamp;
        c.leo_link_of[b] = lc.link;
        c.leo_value[b] = c.outside_item[lc.target] * c.links[lc.link].inside;
      }
      // Complete non-unit items: outside = ω'(lhs), E[c] = outside · γ.
      for (std::uint32_t idx = grp.complete_head; idx != kNone; idx = c.items[idx].next) {
        const std::uint32_t p = g.state_production(c.items[idx].state);
        const std::uint32_t a = g.lhs(p);
        const bool leo = grp.leo_begin < grp.leo_end && c.leo_stamp[a] == c.stamp;
        double w = 0.0;
        if (leo)
          w = c.leo_value[a];
        else if (c.prime_stamp[a] == c.stamp)
          w = c.outside_prime[a];
        c.outside_item[idx] = w;
        const double posterior = w * c.items[idx].inside;
        counts[p] += weight * posterior;
        if (leo) c.link_mass[c.leo_link_of[a]] += posterior;
      }
    }
    // Scan edges of step j: the terminal's scaled inside is 1/c_j.
    for (std::uint32_t e = c.scan_edge_end[j]; e-- > c.scan_edge_begin[j];) {
      const detail::Edge& edge = c.edges[e];
      if (edge.left != kNone)
        c.outside_item[edge.left] += c.outside_item[edge.target] * c.inv_scale[j];
    }
  }
}

}  // namespace

namespace {

// The outside pass of a filled chart within the memory budget; false (the chart freed) when it
// would go over.
bool outside_within_budget(const CompiledGrammar& g, Chart& chart, double weight,
                           std::span<double> counts) {
  // The outside pass needs one double per item, constituent and link.
  const std::size_t outside_bytes =
      sizeof(double) * (chart.items.size() + chart.cons.size() + 2 * chart.links.size());
  return chart.guarded([&] {
    chart.check_budget(outside_bytes);
    outside_pass(g, chart, weight, counts);
  });
}

ParseResult over_budget() {
  ParseResult over;
  over.over_budget = true;
  return over;
}

}  // namespace

ParseResult expected_counts(const CompiledGrammar& grammar, std::span<const ir::SymbolId> sequence,
                            ParseWorkspace& workspace, double weight, std::span<double> counts) {
  Chart& chart = workspace.chart();
  ParseResult result = chart.parse(grammar, sequence, true);
  if (!result.ok) return result;
  if (!outside_within_budget(grammar, chart, weight, counts)) return over_budget();
  return result;
}

namespace {

/// Forests of finished fits, kept per thread with their arrays' capacity: the next fit's forests
/// reuse that memory instead of allocating it again (allocated afresh, they cost 19 s of system
/// time on 1,000 demonstrations with 2 threads, memory given back and faulted in again).
struct ForestPool {
  std::vector<std::unique_ptr<detail::Forest>> free;
  std::size_t bytes = 0;
};
/// At most this many bytes of forests wait in a thread's pool; more are freed.
constexpr std::size_t kForestPoolBytes = std::size_t{64} << 20;

ForestPool& forest_pool() {
  thread_local ForestPool pool;
  return pool;
}

std::unique_ptr<detail::Forest> take_forest() {
  ForestPool& pool = forest_pool();
  if (pool.free.empty()) return std::make_unique<detail::Forest>();
  std::unique_ptr<detail::Forest> f = std::move(pool.free.back());
  pool.free.pop_back();
  pool.bytes -= f->memory_bytes();
  return f;
}

void give_back(std::unique_ptr<detail::Forest> f) {
  ForestPool& pool = forest_pool();
  const std::size_t bytes = f->memory_bytes();
  if (pool.bytes + bytes > kForestPoolBytes) return;  // freed here
  pool.bytes += bytes;
  pool.free.push_back(std::move(f));
}

}  // namespace

ParseForest::ParseForest() = default;
ParseForest::~ParseForest() {
  clear();
}
ParseForest::ParseForest(ParseForest&&) noexcept = default;
ParseForest& ParseForest::operator=(ParseForest&& other) noexcept {
  if (this != &other) {
    clear();
    forest_ = std::move(other.forest_);
  }
  return *this;
}

bool ParseForest::empty() const {
  return !forest_;
}

void ParseForest::clear() {
  if (forest_) give_back(std::move(forest_));
}

std::size_t ParseForest::memory_bytes() const {
  return forest_ ? sizeof(detail::Forest) + forest_->memory_bytes() : 0;
}

ParseResult ParseForest::build(const CompiledGrammar& grammar,
                               std::span<const ir::SymbolId> sequence, ParseWorkspace& workspace,
                               double weight, std::span<double> counts) {
  clear();
  ParseResult result = expected_counts(grammar, sequence, workspace, weight, counts);
  if (!result.ok) return result;
  std::unique_ptr<detail::Forest> forest = take_forest();
  workspace.chart().save(grammar, *forest);
  forest_ = std::move(forest);
  return result;
}

ParseResult ParseForest::recount(const CompiledGrammar& grammar, ParseWorkspace& workspace,
                                 double weight, std::span<double> counts) {
  ParseResult result;
  if (!forest_) return result;
  Chart& chart = workspace.chart();
  chart.swap(*forest_);
  chart.replay(grammar, forest_->link_entry);
  if (!chart.ok) {
    result.fail_position = chart.fail_position;
    chart.swap(*forest_);
    return result;
  }
  result.ok = true;
  result.log_prob = std::log(chart.cons[chart.root].inside) + chart.log_scale;
  result.viterbi_log_prob = std::numeric_limits<double>::quiet_NaN();
  result.parse_count = forest_->parse_count;
  const bool within = outside_within_budget(grammar, chart, weight, counts);
  chart.swap(*forest_);
  if (!within) {  // the chart was freed with the forest's arrays in it
    clear();
    return over_budget();
  }
  return result;
}

std::vector<double> maximize(const CompiledGrammar& grammar, std::span<const double> counts,
                             std::span<const double> previous, const EmOptions& options) {
  const std::uint32_t np = grammar.production_count();
  std::vector<double> out(previous.begin(), previous.end());
  // Flat order is rule-major, so each rule is a contiguous run [b, e).
  for (std::uint32_t b = 0; b < np;) {
    std::uint32_t e = b + 1;
    while (e < np && grammar.ref(e).rule == grammar.ref(b).rule) ++e;
    double total = 0.0;
    for (std::uint32_t p = b; p < e; ++p) total += counts[p];
    if (total > 0.0) {
      bool floored = false;
      std::vector<double> rho(e - b);
      for (std::uint32_t p = b; p < e; ++p) {
        rho[p - b] = counts[p] / total;
        if (rho[p - b] < options.floor) {
          rho[p - b] = options.floor;
          floored = true;
        }
      }
      double sum = 1.0;
      if (floored) {
        sum = 0.0;
        for (double r : rho) sum += r;
      }
      for (std::uint32_t p = b; p < e; ++p)
        out[p] = rho[p - b] > 0.0 ? std::log(rho[p - b] / sum)
                                  : -std::numeric_limits<double>::infinity();
    }
    b = e;
  }
  return out;
}

namespace {

// Whether an M-step changed no ln ρ by more than 1e-12 (nats): rounding, not progress.
bool at_fixed_point(std::span<const double> next, std::span<const double> current) {
  for (std::size_t p = 0; p < next.size(); ++p)
    if (next[p] != current[p] && !(std::abs(next[p] - current[p]) <= 1e-12)) return false;
  return true;
}

// Why sequence i of `corpus` has no counts: over the memory budget, or not in the language.
std::string parse_failure(const ParseResult& r, std::size_t i, const Corpus& corpus) {
  if (r.over_budget)
    return "demonstration " + std::to_string(i + 1) + " (" +
           std::to_string(corpus.sequences[i].size()) +
           " terminals) needs more chart memory than the budget of " +
           std::to_string(memory_budget() >> 20) + " MiB";
  return "demonstration " + std::to_string(i + 1) +
         " is not in the language (parsing fails at terminal " +
         std::to_string(r.fail_position + 1) + ")";
}

// Which productions have ρ > 0: the support that a parse forest is valid for.
std::vector<std::uint8_t> positive_productions(const CompiledGrammar& g) {
  std::vector<std::uint8_t> out(g.production_count());
  for (std::uint32_t p = 0; p < g.production_count(); ++p) out[p] = g.prob(p) > 0.0 ? 1 : 0;
  return out;
}

/// What one E-step gives: ln p(D|G) (nats), whether every sequence had one parse tree, and
/// whether it stopped at an ambiguous one (EmOptions::stop_if_ambiguous).
struct EStepSums {
  double log_likelihood = 0.0;
  bool unambiguous = true;
  bool stopped = false;
};

/// The E-step of reestimate(): expected counts per distinct sequence, summed into `total` in
/// corpus order whatever the threads did (one row per sequence when parallel; serially one row
/// serves, with the same arithmetic).
class EStep {
 public:
  EStep(const CompiledGrammar& g, const Corpus& corpus, const EmOptions& options)
      : g_(g),
        corpus_(corpus),
        options_(options),
        np_(g.production_count()),
        parallel_(options.parallel && corpus.distinct() > 1),
        rows_(parallel_ ? corpus.distinct() * np_ : np_),
        results_(corpus.distinct()),
        forests_(options.forest_bytes > 0 ? corpus.distinct() : 0) {}

  /// E-step `iteration` (0-based) of the EM run. Each distinct sequence's forest is kept
  /// (within options.forest_bytes) from the second E-step on, or in the first, serially, from
  /// the first sequence with two trees on (EM will run again); the later E-steps recount on
  /// the forests. An unambiguous grammar (one E-step) never pays for a forest.
  Expected<EStepSums> run(std::vector<double>& total, int iteration) {
    keep_ = iteration >= 1 && !forests_.empty();
    const bool keep_after_ambiguous = iteration == 0 && !forests_.empty() && !parallel_ &&
                                      !options_.stop_if_ambiguous && options_.max_iterations > 1;
    const std::size_t d = corpus_.distinct();
    std::fill(total.begin(), total.end(), 0.0);
    if (parallel_)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, d, 8),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i) count_one(i, row(i));
                        });
    EStepSums sums;
    for (std::size_t i = 0; i < d; ++i) {
      if (!parallel_) count_one(i, rows_);
      const ParseResult& r = results_[i];
      if (!r.ok) return Error{parse_failure(r, i, corpus_)};
      if (r.parse_count != 1 && options_.stop_if_ambiguous) {
        sums.unambiguous = false;
        sums.stopped = true;
        return sums;
      }
      sums.log_likelihood += static_cast<double>(corpus_.counts[i]) * r.log_prob;
      sums.unambiguous = sums.unambiguous && r.parse_count == 1;
      if (keep_after_ambiguous && r.parse_count != 1) keep_ = true;
      const auto w = static_cast<double>(corpus_.counts[i]);
      const std::span<const double> counts = row(i);
      for (std::size_t p = 0; p < np_; ++p) total[p] += w * counts[p];
    }
    return sums;
  }

  /// The support changed: the forests no longer describe the charts.
  void drop_forests() {
    for (ParseForest& f : forests_) f.clear();
    forest_bytes_.store(0, std::memory_order_relaxed);
  }

 private:
  std::span<double> row(std::size_t i) {
    return parallel_ ? std::span<double>(rows_.data() + i * np_, np_) : std::span<double>(rows_);
  }
  void count_one(std::size_t i, std::span<double> row) {
    std::fill(row.begin(), row.end(), 0.0);
    ParseWorkspace& ws = thread_workspace();
    if (!keep_) {
      results_[i] = expected_counts(g_, corpus_.sequences[i], ws, 1.0, row);
      return;
    }
    ParseForest& forest = forests_[i];
    if (!forest.empty()) {
      results_[i] = forest.recount(g_, ws, 1.0, row);
      return;
    }
    if (forest_bytes_.load(std::memory_order_relaxed) >= options_.forest_bytes) {
      results_[i] = expected_counts(g_, corpus_.sequences[i], ws, 1.0, row);
      return;
    }
    results_[i] = forest.build(g_, corpus_.sequences[i], ws, 1.0, row);
    const std::size_t bytes = forest.memory_bytes();
    if (forest_bytes_.fetch_add(bytes, std::memory_order_relaxed) + bytes > options_.forest_bytes) {
      forest.clear();  // over the cap: this sequence is parsed every time
      forest_bytes_.fetch_sub(bytes, std::memory_order_relaxed);
    }
  }

  const CompiledGrammar& g_;
  const Corpus& corpus_;
  const EmOptions& options_;
  std::size_t np_;
  bool parallel_;
  std::vector<double> rows_;
  std::vector<ParseResult> results_;
  std::vector<ParseForest> forests_;  ///< per distinct sequence; empty when forest_bytes = 0
  std::atomic<std::size_t> forest_bytes_{0};
  bool keep_ = false;
};

}  // namespace

Expected<EmResult> reestimate(CompiledGrammar& grammar, const Corpus& corpus,
                              const EmOptions& options) {
  const std::size_t np = grammar.production_count();
  EmResult out;
  out.log_probs = grammar.log_probs();
  double previous = -std::numeric_limits<double>::infinity();
  std::vector<double> total(np);
  EStep e_step(grammar, corpus, options);
  std::vector<std::uint8_t> support = positive_productions(grammar);
  for (int it = 0; it < options.max_iterations; ++it) {
    auto sums = e_step.run(total, it);
    if (!sums) return Error{sums.error()};
    if (sums->stopped) {
      out.iterations = 1;
      return out;
    }
    const double ll = sums->log_likelihood;
    const bool unambiguous = sums->unambiguous;
    if (it == 0) out.initial_log_likelihood = ll;
    out.log_likelihood = ll;
    out.iterations = it + 1;
    // One tree per sequence: each count is an integer whatever ρ, and rounding removes the
    // outside pass's rounding error.
    if (unambiguous)
      for (double& c : total) c = std::nearbyint(c);
    // M-step (Baker 1979): ρ_p = E[c_p] / Σ_{q ∈ R_A} E[c_q].
    std::vector<double> next = maximize(grammar, total, out.log_probs, options);
    if (!unambiguous && at_fixed_point(next, out.log_probs)) {
      // The M-step gives back the probabilities of this E-step: EM is at a fixed point, and
      // this E-step's likelihood and counts are those of the result.
      out.converged = true;
      out.counts = std::move(total);
      break;
    }
    if (auto ok = grammar.set_log_probs(next); !ok) return Error{ok.error()};
    if (std::vector<std::uint8_t> now = positive_productions(grammar); now != support) {
      e_step.drop_forests();
      support = std::move(now);
    }
    out.log_probs = std::move(next);
    if (unambiguous) {  // the maximum-likelihood estimate: ln p(D|G) = Σ_p c_p ln ρ_p (Eq. 10)
      out.log_likelihood = 0.0;
      for (std::size_t p = 0; p < np; ++p)
        if (total[p] > 0.0) out.log_likelihood += total[p] * out.log_probs[p];
      out.unambiguous = out.converged = true;
      out.counts = std::move(total);
      break;
    }
    const double improvement = ll - previous;
    if (improvement <= options.tolerance * std::max(1.0, std::abs(ll))) {
      out.converged = true;
      break;
    }
    previous = ll;
  }
  return out;
}

}  // namespace mpg::grammar
