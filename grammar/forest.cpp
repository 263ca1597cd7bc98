// SPDX-License-Identifier: Apache-2.0
// Parse forests of the PCFG engine (grammar/): the Earley chart's hypergraph kept after a parse,
// and the forward pass replayed on it under new production probabilities. The items, edges,
// constituents and Leo links of a sequence depend only on which productions have ρ > 0, so an
// EM run's later E-steps recompute the inner probabilities along the recorded edges, in the
// order earley.cpp and leo.cpp computed them (so every sum is the same floating-point sum), and
// skip prediction, scanning, completion, the item table and the Leo walks.
#include <cmath>

#include "grammar/chart.hpp"

namespace mpg::grammar::detail {
namespace {

template <class... V>
std::size_t array_bytes(const V&... v) {
  return ((v.capacity() * sizeof(typename V::value_type)) + ...);
}

// The index of `via` in unit_column(b): where R_U[via][b] is, under any ρ of the same support.
std::uint32_t column_index(const CompiledGrammar& g, std::uint32_t b, std::uint32_t via) {
  const std::span<const ClosureEntry> column = g.unit_column(b);
  for (std::uint32_t k = 0; k < column.size(); ++k)
    if (column[k].other == via) return k;
  return kNone;  // unreachable: a link's via is in its lhs's unit column by construction
}

}  // namespace

std::size_t Forest::memory_bytes() const {
  return array_bytes(items, pos_begin, cons, step_cons_begin, groups, step_group_begin, edges,
                     scan_edge_begin, scan_edge_end, links, completions, inv_scale, link_entry);
}

void Chart::save(const CompiledGrammar& g, Forest& f) const {
  f.n = n;
  f.root = root;
  f.parse_count = cons[root].count;
  f.items.assign(items.begin(), items.end());
  f.pos_begin.assign(pos_begin.begin(), pos_begin.end());
  f.cons.assign(cons.begin(), cons.end());
  f.step_cons_begin.assign(step_cons_begin.begin(), step_cons_begin.end());
  f.groups.assign(groups.begin(), groups.end());
  f.step_group_begin.assign(step_group_begin.begin(), step_group_begin.end());
  f.edges.assign(edges.begin(), edges.end());
  f.scan_edge_begin.assign(scan_edge_begin.begin(), scan_edge_begin.end());
  f.scan_edge_end.assign(scan_edge_end.begin(), scan_edge_end.end());
  f.links.assign(links.begin(), links.end());
  f.completions.assign(completions.begin(), completions.end());
  f.inv_scale.assign(inv_scale.begin(), inv_scale.end());
  f.link_entry.resize(links.size());
  for (std::size_t l = 0; l < links.size(); ++l)
    f.link_entry[l] = column_index(g, links[l].lhs, links[l].via);
}

void Chart::swap(Forest& f) noexcept {
  std::swap(n, f.n);
  std::swap(root, f.root);
  items.swap(f.items);
  pos_begin.swap(f.pos_begin);
  cons.swap(f.cons);
  step_cons_begin.swap(f.step_cons_begin);
  groups.swap(f.groups);
  step_group_begin.swap(f.step_group_begin);
  edges.swap(f.edges);
  scan_edge_begin.swap(f.scan_edge_begin);
  scan_edge_end.swap(f.scan_edge_end);
  links.swap(f.links);
  completions.swap(f.completions);
  inv_scale.swap(f.inv_scale);
}

// The scratch that replay() shares with run(): the forward masses a_j (cleared through the
// slots the last pass wrote) and the per-non-terminal sums.
void Chart::replay_prepare(const CompiledGrammar& g) {
  ncode_ = g.code_count();
  nnt_ = g.nonterminal_count();
  words_ = g.bitset_words();
  for (std::size_t slot : pmass_written_) pmass_[slot] = 0.0;
  pmass_written_.clear();
  const std::size_t positions = std::size_t{n} + 1;
  if (pmass_.size() < positions * nnt_) pmass_.resize(positions * nnt_, 0.0);
  reset_completion_workspace();
}

// Edges [begin, end) in creation order: advance's γ(target) += γ(left) · β(child) and
// predict_advance's γ(target) = ρ_q · β(child), with β = 1 for a scanned terminal (earley.cpp).
void Chart::replay_edges(const CompiledGrammar& g, std::uint32_t begin, std::uint32_t end) {
  for (std::uint32_t e = begin; e < end; ++e) {
    const Edge& edge = edges[e];
    const double child = edge.child == kNone ? 1.0 : cons[edge.child].inside;
    Item& t = items[edge.target];
    if (edge.left == kNone)
      t.inside = g.prob(g.state_production(t.state)) * child;
    else
      t.inside += items[edge.left].inside * child;
  }
}

// finalize_group's arithmetic: β̃' over the complete items in list order, the Leo completions
// (each link's product recomputed when first used, in creation order, as leo_link made it),
// β = R_U β' for the others (Stolcke 1995, Eq. 22), then the edges the group fed.
void Chart::replay_group(const CompiledGrammar& g, const Group& grp,
                         std::span<const std::uint32_t> link_entry, std::uint32_t& links_done) {
  for (std::uint32_t idx = grp.complete_head; idx != kNone; idx = items[idx].next) {
    const std::uint32_t a = g.lhs(g.state_production(items[idx].state));
    if (!flag_prime_[a]) {
      flag_prime_[a] = 1;
      touched_prime_.push_back(a);
      beta_prime_[a] = 0.0;
      leo_of_[a] = kNone;
    }
    beta_prime_[a] += items[idx].inside;
  }
  for (std::uint32_t e = grp.leo_begin; e < grp.leo_end; ++e) {
    const LeoCompletion& lc = completions[e];
    for (; links_done <= lc.link; ++links_done) {
      LeoLink& link = links[links_done];
      link.inside = items[link.wait].inside * g.unit_column(link.lhs)[link_entry[links_done]].value;
      if (link.parent != kNone) link.inside *= links[link.parent].inside;
    }
    const LeoLink& link = links[lc.link];
    leo_of_[link.lhs] = lc.link;
    items[lc.target].inside += link.inside * beta_prime_[link.lhs];
  }
  for (std::uint32_t b : touched_prime_) {
    if (leo_of_[b] != kNone) continue;
    for (const ClosureEntry& e : g.unit_column(b)) {
      const std::uint32_t a = e.other;
      if (!flag_[a]) {
        flag_[a] = 1;
        beta_[a] = 0.0;
      }
      beta_[a] += e.value * beta_prime_[b];
    }
  }
  for (std::uint32_t ci = grp.cons_begin; ci < grp.cons_end; ++ci) {
    Constituent& c = cons[ci];
    c.inside = beta_[c.nt];
    c.inside_prime = flag_prime_[c.nt] && leo_of_[c.nt] == kNone ? beta_prime_[c.nt] : 0.0;
    flag_[c.nt] = 0;
  }
  for (std::uint32_t b : touched_prime_) flag_prime_[b] = 0;
  touched_prime_.clear();
  replay_edges(g, grp.edge_begin, grp.edge_end);
}

// end_step's arithmetic at position j: the scale c_j = Σ α̃ of the waiting items, the rescaling
// of everything ending at j, and the forward masses a_j of the non-terminals predicted at j.
void Chart::replay_end_step(const CompiledGrammar& g, std::uint32_t j) {
  const std::uint32_t begin = pos_begin[j], end = pos_begin[j + 1];
  double c = 0.0;
  for (std::uint32_t idx = begin; idx < end; ++idx) {
    const Item& it = items[idx];
    const std::uint32_t next = g.state_next(it.state);
    if (next == kNone) continue;
    c += add_waiting_mass(g, it, next);
  }
  const double scale = rescale_position(j, c, begin, end, step_cons_begin[j + 1]);
  if (j < n) {
    const std::size_t row = std::size_t{j} * nnt_;
    for (std::uint32_t y : touched_) {
      const double wy = wait_mass_[y] * scale;
      for (const ClosureEntry& e : g.left_corner_row(y)) {
        double& m = pmass_[row + e.other];
        if (m == 0.0) pmass_written_.push_back(row + e.other);
        m += wy * e.value;
      }
    }
  }
  for (std::uint32_t y : touched_) flag_[y] = 0;
  touched_.clear();
}

void Chart::replay(const CompiledGrammar& g, std::span<const std::uint32_t> link_entry) {
  replay_prepare(g);
  for (Item& it : items) it.inside = 0.0;
  log_scale = 0.0;
  ok = false;
  fail_position = kNone;
  for (const ClosureEntry& e : g.left_corner_row(g.start())) {
    pmass_[e.other] = e.value;
    pmass_written_.push_back(e.other);
  }
  std::uint32_t links_done = 0;
  for (std::uint32_t j = 1; j <= n; ++j) {
    replay_edges(g, scan_edge_begin[j], scan_edge_end[j]);
    for (std::uint32_t gi = step_group_begin[j]; gi < step_group_begin[j + 1]; ++gi)
      replay_group(g, groups[gi], link_entry, links_done);
    replay_end_step(g, j);
  }
  if (root == kNone || !(cons[root].inside > 0.0)) {
    fail_position = n;
    return;
  }
  ok = true;
}

}  // namespace mpg::grammar::detail
