// SPDX-License-Identifier: Apache-2.0
// Presenting a run (runtime/): sequence, Fig. 9-like tree, explanation, trajectory CSV and the
// JSON object of `mpgc run --json` (docs/runtime.md describes both formats).
#include "runtime/output.hpp"

#include <fmt/format.h>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "runtime/builtins.hpp"

namespace mpg::runtime {

namespace {

std::string point_text(const Eigen::VectorXd& p, int digits = 3) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < p.size(); ++i)
    s += fmt::format("{}{:.{}f}", i ? ", " : "", p[i], digits);
  return s + ")";
}

std::string keywords_text(const SymbolInfo& info, const TreeNode& n) {
  if (info.keywords_slot < 0 || n.attributes.empty()) return {};
  const Value& kw = n.attributes[static_cast<std::size_t>(info.keywords_slot)];
  std::string s;
  for (const Value& k : kw.list) s += (s.empty() ? "" : ", ") + k.text;
  return s;
}

/// Tree lines deeper than this print a depth marker instead of one guide per level, so a line
/// costs O(kIndentCap + label) and the whole tree O(output), however deep it is.
constexpr std::size_t kIndentCap = 32;

/// A terminal as the tree shows it: its name, its keywords, and each target it was conditioned on.
std::vector<std::string> terminal_lines(const Executable& exe, const TreeNode& n) {
  const SymbolInfo& info = exe.symbols[n.symbol];
  std::vector<std::string> lines{info.name};
  std::string kw = keywords_text(info, n);
  if (!kw.empty()) lines.push_back(fmt::format("keywords: {}", kw));
  for (const Conditioning& cd : n.terminal.conditionings)
    if (cd.is_traversed())  // the tree shows targets
      lines.push_back(
          fmt::format("{} = {} at phase {:.2f}", cd.label, point_text(cd.point, 2), cd.phase));
  return lines;
}

std::string node_label(const Executable& exe, const TreeNode& n) {
  if (n.code >= 0) {
    const Code& c = exe.codes[static_cast<std::size_t>(n.code)];
    return fmt::format("{}  ({:.2f})", c.label, c.probability);
  }
  return fmt::format("{}", fmt::join(terminal_lines(exe, n), "  "));
}

/// The guides of one tree line: "│   " or "    " per ancestor level (from `last`, whether each
/// level's node is its parent's last child), then the branch; a marker beyond kIndentCap.
std::string tree_prefix(const std::vector<bool>& last, std::size_t depth) {
  if (depth == 0) return {};
  std::string p;
  if (depth > kIndentCap) {
    p = fmt::format("[depth {}] ", depth);
  } else {
    for (std::size_t l = 1; l < depth; ++l) p += last[l] ? "    " : "│   ";
  }
  return p + (last[depth] ? "└── " : "├── ");
}

void explain_lines(const Executable& exe, const Explanation& why, const SourceManager* sources,
                   std::string& out) {
  struct Item {
    const Failure* failure;
    std::size_t indent;
  };
  std::vector<Item> stack;
  for (auto it = why.failures.rbegin(); it != why.failures.rend(); ++it) stack.push_back({&*it, 2});
  while (!stack.empty()) {
    Item item = stack.back();
    stack.pop_back();
    const Failure& f = *item.failure;
    const Code& c = exe.codes[f.code];
    std::string where = sources && f.range.valid() ? format_position(*sources, f.range) + ": " : "";
    std::size_t indent = std::min(item.indent, 2 * kIndentCap);
    std::string marker = item.indent > indent ? fmt::format("[depth {}] ", item.indent / 2) : "";
    out += fmt::format("{:{}}{}{}: {}{}\n", "", indent, marker, c.label, where, f.message);
    if (f.child)
      for (auto it = f.child->failures.rbegin(); it != f.child->failures.rend(); ++it)
        stack.push_back({&*it, item.indent + 2});
  }
}

/// Per leaf: the D-vector of a primitive's mean (plus carry) and sigma at phase z.
void state_at(const Executable& exe, const TreeNode& leaf, double z, Eigen::VectorXd& mean,
              Eigen::VectorXd& sigma) {
  const SymbolInfo& info = exe.symbols[leaf.symbol];
  promp::Gaussian g = promp::position_distribution(current_promp(info, leaf.terminal), z);
  mean = g.mean;
  hold_undriven(info, leaf.terminal, mean);
  sigma = g.cov.diagonal().cwiseMax(0.0).cwiseSqrt();
}

nlohmann::json point_json(const Eigen::VectorXd& p) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < p.size(); ++i) j.push_back(p[i]);
  return j;
}

/// Appends the parse tree as JSON while walking it (no document in memory, no recursion):
/// {"alternative","children","probability","production","symbol"} per non-terminal and
/// {"keywords","symbol","terminal"} per terminal, keys sorted as nlohmann::json sorts them.
void append_tree_json(const Executable& exe, const TreeNode& root, std::string& out) {
  struct Open {
    const TreeNode* node;
    std::size_t next;
  };
  auto open = [&](const TreeNode& n) {
    const SymbolInfo& info = exe.symbols[n.symbol];
    if (n.code >= 0) {
      out += fmt::format("{{\"alternative\":{},\"children\":[",
                         exe.codes[static_cast<std::size_t>(n.code)].alternative);
      return true;
    }
    nlohmann::json kw = nlohmann::json::array();
    if (info.keywords_slot >= 0 && !n.attributes.empty())
      for (const Value& k : n.attributes[static_cast<std::size_t>(info.keywords_slot)].list)
        kw.push_back(k.text);
    out += "{\"keywords\":" + kw.dump() + ",\"symbol\":" + nlohmann::json(info.name).dump() +
           ",\"terminal\":true}";
    return false;
  };
  std::vector<Open> stack;
  if (open(root)) stack.push_back({&root, 0});
  while (!stack.empty()) {
    Open& top = stack.back();
    const auto& kids = top.node->children;
    while (top.next < kids.size() && !kids[top.next]) ++top.next;
    if (top.next < kids.size()) {
      const TreeNode& child = *kids[top.next];
      if (out.back() != '[') out += ',';
      ++top.next;
      if (open(child)) stack.push_back({&child, 0});
      continue;
    }
    const Code& c = exe.codes[static_cast<std::size_t>(top.node->code)];
    out += "],\"probability\":" + nlohmann::json(c.probability).dump() +
           ",\"production\":" + nlohmann::json(c.label).dump() +
           ",\"symbol\":" + nlohmann::json(exe.symbols[top.node->symbol].name).dump() + "}";
    stack.pop_back();
  }
}

}  // namespace

std::string format_sequence(const Executable& exe, const TreeNode& tree) {
  std::string s;
  for (const TreeNode* l : leaves(tree)) s += (s.empty() ? "" : " ") + exe.symbols[l->symbol].name;
  return s;
}

std::string format_tree(const Executable& exe, const TreeNode& tree) {
  std::string out;
  struct Item {
    const TreeNode* node;
    std::size_t depth;
    bool last;
  };
  std::vector<bool> last{true};  // per level of the current path: the node is a last child
  std::vector<Item> stack{{&tree, 0, true}};
  while (!stack.empty()) {
    Item item = stack.back();
    stack.pop_back();
    last.resize(item.depth + 1);
    last[item.depth] = item.last;
    out += tree_prefix(last, item.depth) + node_label(exe, *item.node) + "\n";
    const auto& kids = item.node->children;
    std::size_t final_kid = kids.size();
    for (std::size_t i = kids.size(); i-- > 0;)
      if (kids[i]) {
        stack.push_back({kids[i].get(), item.depth + 1, final_kid == kids.size()});
        if (final_kid == kids.size()) final_kid = i;
      }
  }
  return out;
}

ir::DotGraph tree_graph(const Executable& exe, const TreeNode& tree) {
  ir::DotGraph graph;
  graph.name = "tree";
  constexpr std::size_t kRoot = static_cast<std::size_t>(-1);
  struct Item {
    const TreeNode* node;
    std::size_t parent;
    double probability;  ///< of the parent's production
  };
  // Iterative pre-order: children are visited left to right, so each parent's edges are in
  // order and the terminals come in sequence order.
  std::vector<Item> stack{{&tree, kRoot, 1.0}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const std::size_t id = graph.nodes.size();
    const TreeNode& n = *item.node;
    const bool terminal = n.code < 0;
    graph.nodes.push_back(
        ir::dot_node(terminal ? terminal_lines(exe, n) : std::vector{exe.symbols[n.symbol].name},
                     terminal ? ir::DotShape::ellipse : ir::DotShape::box));
    if (terminal) graph.bottom_row.push_back(id);
    if (item.parent != kRoot)
      graph.edges.push_back(ir::dot_edge(item.parent, id, fmt::format("{:.2f}", item.probability)));
    const double p = terminal ? 1.0 : exe.codes[static_cast<std::size_t>(n.code)].probability;
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it)
      if (*it) stack.push_back({it->get(), id, p});
  }
  return graph;
}

std::string format_explanation(const Executable& exe, const Explanation& why,
                               const SourceManager* sources) {
  std::string out;
  for (const std::string& note : why.notes) out += "  " + note + "\n";
  explain_lines(exe, why, sources, out);
  return out;
}

std::string unsatisfiable_message(const Executable& exe, const Explanation* why,
                                  const SourceManager* sources) {
  if (why && why->before_search && !why->notes.empty()) {
    std::string out = "no sequence satisfies the targets: " + why->notes.front() + "\n";
    for (std::size_t i = 1; i < why->notes.size(); ++i) out += "  " + why->notes[i] + "\n";
    return out;
  }
  std::string out = "no sequence satisfies the targets; every alternative failed:\n";
  if (why) out += format_explanation(exe, *why, sources);
  return out;
}

std::vector<double> transition_jumps(const Executable& exe, const TreeNode& tree) {
  std::vector<double> jumps;
  auto seq = leaves(tree);
  Eigen::VectorXd end, start, s;
  for (std::size_t k = 0; k + 1 < seq.size(); ++k) {
    if (!exe.symbols[seq[k]->symbol].primitive || !exe.symbols[seq[k + 1]->symbol].primitive)
      return {};
    state_at(exe, *seq[k], 1.0, end, s);
    state_at(exe, *seq[k + 1], 0.0, start, s);
    jumps.push_back((end - start).cwiseAbs().maxCoeff());
  }
  return jumps;
}

std::string trajectory_csv(const Executable& exe, const TreeNode& tree, const Trajectory& tr) {
  auto seq = leaves(tree);
  std::string out = "t,segment,primitive";
  for (const std::string& d : exe.dof_names) out += "," + d;
  for (const std::string& d : exe.dof_names) out += "," + d + "_lo";
  for (const std::string& d : exe.dof_names) out += "," + d + "_hi";
  for (const std::string& d : exe.dof_names) out += "," + d + "_vel";
  for (const std::string& d : exe.dof_names) out += "," + d + "_acc";
  out += "\n";
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    auto r = static_cast<Eigen::Index>(i);
    out += fmt::format("{:.6f},{},{}", tr.t[i], tr.segment[i],
                       exe.symbols[seq[static_cast<std::size_t>(tr.segment[i])]->symbol].name);
    for (Eigen::Index d = 0; d < tr.mean.cols(); ++d) out += fmt::format(",{:.9g}", tr.mean(r, d));
    for (Eigen::Index d = 0; d < tr.mean.cols(); ++d)
      out += fmt::format(",{:.9g}", tr.mean(r, d) - 2.0 * tr.sigma(r, d));
    for (Eigen::Index d = 0; d < tr.mean.cols(); ++d)
      out += fmt::format(",{:.9g}", tr.mean(r, d) + 2.0 * tr.sigma(r, d));
    for (Eigen::Index d = 0; d < tr.mean.cols(); ++d)
      out += fmt::format(",{:.9g}", tr.velocity(r, d));
    for (Eigen::Index d = 0; d < tr.mean.cols(); ++d)
      out += fmt::format(",{:.9g}", tr.acceleration(r, d));
    out += "\n";
  }
  return out;
}

std::string run_json(const Executable& exe, const RunResult& result, std::uint64_t seed,
                     const SourceManager* sources) {
  nlohmann::json j{{"ok", result.ok}, {"seed", seed}};
  if (result.error) {
    j["error"] = result.error->message;
    if (sources && result.error->range.valid())
      j["at"] = format_position(*sources, result.error->range);
  } else if (!result.ok) {
    nlohmann::json lines = nlohmann::json::array();
    if (result.explanation) {
      std::string text = format_explanation(exe, *result.explanation, sources);
      std::size_t b = 0;
      while (b < text.size()) {
        std::size_t e = text.find('\n', b);
        lines.push_back(text.substr(b, e - b));
        b = e + 1;
      }
    }
    j["explanation"] = lines;
  }
  if (result.ok && result.tree) {
    auto seq = leaves(*result.tree);
    nlohmann::json names = nlohmann::json::array(), cond = nlohmann::json::array();
    for (const TreeNode* l : seq) {
      const SymbolInfo& info = exe.symbols[l->symbol];
      names.push_back(info.name);
      nlohmann::json c{{"primitive", info.name}};
      nlohmann::json list = nlohmann::json::array();
      for (const Conditioning& cd : l->terminal.conditionings)
        list.push_back({{"label", cd.label},
                        {"phase", cd.phase},
                        {"point", point_json(cd.point)},
                        {"sigmas", cd.distance}});
      c["conditioned_on"] = list;
      if (info.primitive) {
        c["dofs"] = info.dofs;
        c["endpoint"] = point_json(terminal_endpoint(info, l->terminal));
      }
      cond.push_back(c);
    }
    j["sequence"] = names;
    j["conditioning"] = cond;
    if (exe.library) {
      double duration = 0.0;
      for (const TreeNode* l : seq)
        duration += (1.0 - l->terminal.phase0) *
                    current_promp(exe.symbols[l->symbol], l->terminal).duration;
      auto jumps = transition_jumps(exe, *result.tree);
      double mj = 0.0;
      for (double x : jumps) mj = std::max(mj, x);
      Eigen::VectorXd a, b, s;
      nlohmann::json summary{{"primitives", seq.size()}, {"duration", duration}, {"max_jump", mj}};
      if (!seq.empty()) {
        state_at(exe, *seq.front(), seq.front()->terminal.phase0, a, s);
        state_at(exe, *seq.back(), 1.0, b, s);
        summary["start"] = point_json(a);
        summary["end"] = point_json(b);
      }
      j["trajectory"] = summary;
    }
  }
  j["steps"] = result.steps;
  std::string out = j.dump();
  if (result.ok && result.tree) {
    // "tree" sorts after every other key, so it is appended last, written while walking.
    out.pop_back();
    out += ",\"tree\":";
    append_tree_json(exe, *result.tree, out);
    out += '}';
  }
  return out;
}

void report_run_error(Diagnostics& diagnostics, const RunError& error, std::uint64_t seed) {
  Diagnostic& d =
      diagnostics.error(error.range, fmt::format("run failed (seed {}): {}", seed, error.message));
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  std::size_t repeats = 0;
  for (auto it = error.trace.rbegin(); it != error.trace.rend(); ++it) {
    if (!seen.insert({it->first.file, it->first.begin}).second) {
      ++repeats;
      continue;
    }
    d.notes.push_back({it->first, fmt::format("while evaluating '{}' here", it->second)});
  }
  if (repeats > 0) d.notes.push_back({{}, fmt::format("… and {} more like it", repeats)});
}

}  // namespace mpg::runtime
