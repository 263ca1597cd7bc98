// SPDX-License-Identifier: Apache-2.0
// The Viterbi parse tree of the probabilistic Earley parser (grammar/): built from the chart's
// back-pointers with an explicit stack (chains of 100,000 terminals are far deeper than the
// call stack). A Leo completion stands for a whole deterministic reduction path whose items
// were never made; the walk rebuilds that path's nodes from its links. Also tree_graph (the
// tree for the dot writer); format_tree is in parse_output.cpp.
#include <algorithm>
#include <cstdio>

#include "grammar/chart.hpp"

namespace mpg::grammar {
namespace detail {
namespace {

class TreeBuilder {
 public:
  TreeBuilder(const CompiledGrammar& g, const Chart& c) : g_(g), c_(c) {}

  ParseTree build() {
    const std::uint32_t root = node_for(c_.cons[c_.root].nt, 0, c_.n);
    stack_.push_back({Kind::Constituent, root, c_.root, 0, c_.n});
    while (!stack_.empty()) {
      const Work w = stack_.back();
      stack_.pop_back();
      if (w.kind == Kind::Constituent)
        expand_constituent(w);
      else
        expand_leo(w);
    }
    return std::move(tree_);
  }

 private:
  enum class Kind : std::uint8_t { Constituent, Leo };
  /// A node still to expand: the constituent `ref` (Constituent), or the symbol `via` of the
  /// link path_[ref] of the Leo path that starts at path_[bottom] (Leo), ending at `end`.
  struct Work {
    Kind kind;
    std::uint32_t node, ref, bottom, end;
  };

  std::uint32_t node_for(std::uint32_t code, std::uint32_t begin, std::uint32_t end) {
    tree_.nodes.push_back({g_.symbol_of(code), kNone, begin, end, 0, 0});
    return static_cast<std::uint32_t>(tree_.nodes.size() - 1);
  }

  // The best unit chain a ⇒* b over [begin, end) below `node` (the node of a); returns b's node.
  std::uint32_t unit_chain(std::uint32_t node, std::uint32_t a, std::uint32_t b,
                           std::uint32_t begin, std::uint32_t end) {
    while (a != b) {
      std::uint32_t prod = kNone;
      for (const ClosureEntry& e : g_.unit_column(b))
        if (e.other == a) prod = e.first_production;
      const std::uint32_t next = g_.rhs(prod)[0];
      tree_.nodes[node].production = prod;
      const std::uint32_t child = node_for(next, begin, end);
      set_children(node, std::span<const std::uint32_t>(&child, 1));
      node = child;
      a = next;
    }
    return node;
  }

  // The constituent of `nt` among those of the group that holds `ci` (a group's constituents
  // are contiguous).
  [[nodiscard]] std::uint32_t sibling(std::uint32_t ci, std::uint32_t nt, std::uint32_t end) const {
    const std::uint32_t lo = c_.step_cons_begin[end], hi = c_.step_cons_begin[end + 1];
    const std::uint32_t origin = c_.cons[ci].origin;
    for (std::uint32_t s = ci; s >= lo && s != kNone && c_.cons[s].origin == origin; --s)
      if (c_.cons[s].nt == nt) return s;
    for (std::uint32_t s = ci + 1; s < hi && c_.cons[s].origin == origin; ++s)
      if (c_.cons[s].nt == nt) return s;
    return kNone;
  }

  void expand_constituent(const Work& w) {
    const Constituent& c = c_.cons[w.ref];
    const std::uint32_t node = unit_chain(w.node, c.nt, c.source, c.origin, w.end);
    const std::uint32_t best = c_.cons[sibling(w.ref, c.source, w.end)].best_item;
    kids_.clear();
    walk(node, g_.state_production(c_.items[best].state), best, w.end);
  }

  // Link path_[ref] of a Leo path: its symbol A over [i, end) derives B by units, and B is
  // derived by the path's bottom completion or by the link below advanced over its last symbol.
  void expand_leo(const Work& w) {
    const LeoLink& l = c_.links[path_[w.ref]];
    const std::uint32_t node = unit_chain(w.node, l.via, l.lhs, l.position, w.end);
    kids_.clear();
    if (w.ref == w.bottom) {
      const std::uint32_t best = completion_best_[w.bottom];
      walk(node, g_.state_production(c_.items[best].state), best, w.end);
      return;
    }
    const LeoLink& below = c_.links[path_[w.ref - 1]];
    const std::uint32_t kid = node_for(below.via, below.position, w.end);
    kids_.push_back(kid);
    stack_.push_back({Kind::Leo, kid, w.ref - 1, w.bottom, w.end});
    const std::uint32_t prod = g_.state_production(c_.items[below.wait].state);
    walk(node, prod, below.wait, below.position);
  }

  // The children of `node` (production `prod`) right to left, from `item` (the item with the
  // dot after the last child not yet in kids_) ending at `pos`.
  void walk(std::uint32_t node, std::uint32_t prod, std::uint32_t item, std::uint32_t pos) {
    tree_.nodes[node].production = prod;
    const auto rhs = g_.rhs(prod);
    for (std::size_t d = rhs.size() - kids_.size(); d-- > 0;) {
      const Item& it = c_.items[item];
      std::uint32_t child_begin = 0;
      if (it.bp_child == kNone) {
        child_begin = pos - 1;
        kids_.push_back(node_for(rhs[d], child_begin, pos));
      } else if ((it.bp_child & kLeoBit) != 0) {
        const std::uint32_t top = push_leo_path(it.bp_child & ~kLeoBit);
        child_begin = c_.links[path_[top]].position;
        const std::uint32_t k = node_for(rhs[d], child_begin, pos);
        kids_.push_back(k);
        stack_.push_back({Kind::Leo, k, top, bottom_, pos});
      } else {
        child_begin = c_.cons[it.bp_child].origin;
        const std::uint32_t k = node_for(rhs[d], child_begin, pos);
        kids_.push_back(k);
        stack_.push_back({Kind::Constituent, k, it.bp_child, 0, pos});
      }
      pos = child_begin;
      item = it.bp_left;
    }
    std::reverse(kids_.begin(), kids_.end());
    set_children(node, kids_);
  }

  // Each node gets its children once, appended to the tree's one array.
  void set_children(std::uint32_t node, std::span<const std::uint32_t> kids) {
    ParseTree::Node& n = tree_.nodes[node];
    n.first_child = static_cast<std::uint32_t>(tree_.child_ids.size());
    n.child_count = static_cast<std::uint32_t>(kids.size());
    tree_.child_ids.insert(tree_.child_ids.end(), kids.begin(), kids.end());
  }

  // Appends the links of completion `e`'s path, bottom to top; returns the top's index in path_
  // and leaves the bottom's in bottom_.
  std::uint32_t push_leo_path(std::uint32_t e) {
    bottom_ = static_cast<std::uint32_t>(path_.size());
    for (std::uint32_t l = c_.completions[e].link; l != kNone; l = c_.links[l].parent) {
      path_.push_back(l);
      completion_best_.push_back(c_.completions[e].best_item);
    }
    return static_cast<std::uint32_t>(path_.size() - 1);
  }

  const CompiledGrammar& g_;
  const Chart& c_;
  ParseTree tree_;
  std::vector<Work> stack_;
  std::vector<std::uint32_t> kids_;
  std::vector<std::uint32_t> path_;             // Leo paths, each bottom to top
  std::vector<std::uint32_t> completion_best_;  // per path_ entry: its completion's best item
  std::uint32_t bottom_ = 0;
};

}  // namespace

ParseTree build_tree(const CompiledGrammar& g, const Chart& chart) {
  return TreeBuilder(g, chart).build();
}

}  // namespace detail

ir::DotGraph tree_graph(const CompiledGrammar& grammar, const ParseTree& tree) {
  ir::DotGraph graph;
  graph.name = "viterbi";
  const ir::SymbolTable& symbols = grammar.symbols();
  std::vector<std::pair<std::uint32_t, std::size_t>> leaves;  // begin, node
  for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
    const ParseTree::Node& nd = tree.nodes[i];
    const bool terminal = nd.production == kNone;
    graph.nodes.push_back(ir::dot_node({symbols.name(nd.symbol)},
                                       terminal ? ir::DotShape::ellipse : ir::DotShape::box));
    if (terminal) leaves.emplace_back(nd.begin, i);
    if (terminal) continue;
    char p[32];
    std::snprintf(p, sizeof p, "%.6g", grammar.prob(nd.production));
    for (std::uint32_t child : tree.children(static_cast<std::uint32_t>(i)))
      graph.edges.push_back(ir::dot_edge(i, child, p));
  }
  std::sort(leaves.begin(), leaves.end());
  for (const auto& leaf : leaves) graph.bottom_row.push_back(leaf.second);
  return graph;
}

}  // namespace mpg::grammar
