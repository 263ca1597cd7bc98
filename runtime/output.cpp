// Presenting a run (runtime/): sequence, Fig. 9-like tree, explanation, trajectory CSV and the
// JSON object of `mpgc run --json` (docs/runtime.md describes both formats).
#include "runtime/output.hpp"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "runtime/builtins.hpp"

namespace mpg::runtime {

namespace {

std::string point_text(const Eigen::VectorXd& p, int digits = 3) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < p.size(); ++i) s += fmt::format("{}{:.{}f}", i ? ", " : "", p[i], digits);
  return s + ")";
}

std::string keywords_text(const SymbolInfo& info, const TreeNode& n) {
  if (info.keywords_slot < 0 || n.attributes.empty()) return {};
  const Value& kw = n.attributes[static_cast<std::size_t>(info.keywords_slot)];
  std::string s;
  for (const Value& k : kw.list) s += (s.empty() ? "" : ", ") + k.text;
  return s;
}

void tree_lines(const Executable& exe, const TreeNode& n, const std::string& prefix, bool last,
                bool root, std::string& out) {
  const SymbolInfo& info = exe.symbols[n.symbol];
  std::string line = root ? "" : prefix + (last ? "└── " : "├── ");
  if (n.code >= 0) {
    const Code& c = exe.codes[static_cast<std::size_t>(n.code)];
    line += fmt::format("{}  ({:.2f})", c.label, c.probability);
  } else {
    line += info.name;
    std::string kw = keywords_text(info, n);
    if (!kw.empty()) line += fmt::format("  keywords: {}", kw);
    for (const Conditioning& cd : n.terminal.conditionings)
      if (cd.label != "transition" && cd.label != "goal")  // the tree shows targets
        line += fmt::format("  {} = {} at phase {:.2f}", cd.label, point_text(cd.point, 2), cd.phase);
  }
  out += line + "\n";
  std::string next = root ? "" : prefix + (last ? "    " : "│   ");
  for (std::size_t i = 0; i < n.children.size(); ++i)
    if (n.children[i]) tree_lines(exe, *n.children[i], next, i + 1 == n.children.size(), false, out);
}

void explain_lines(const Executable& exe, const Explanation& why, const SourceManager* sources,
                   int indent, std::string& out) {
  for (const Failure& f : why.failures) {
    const Code& c = exe.codes[f.code];
    std::string where = sources && f.range.valid() ? format_position(*sources, f.range) + ": " : "";
    out += fmt::format("{:{}}{}: {}{}\n", "", indent, c.label, where, f.message);
    if (f.child) explain_lines(exe, *f.child, sources, indent + 2, out);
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

nlohmann::json tree_json(const Executable& exe, const TreeNode& n) {
  const SymbolInfo& info = exe.symbols[n.symbol];
  nlohmann::json j{{"symbol", info.name}};
  if (n.code >= 0) {
    const Code& c = exe.codes[static_cast<std::size_t>(n.code)];
    j["production"] = c.label;
    j["alternative"] = c.alternative;
    j["probability"] = c.probability;
    nlohmann::json kids = nlohmann::json::array();
    for (const TreePtr& k : n.children)
      if (k) kids.push_back(tree_json(exe, *k));
    j["children"] = kids;
  } else {
    j["terminal"] = true;
    nlohmann::json kw = nlohmann::json::array();
    if (info.keywords_slot >= 0 && !n.attributes.empty())
      for (const Value& k : n.attributes[static_cast<std::size_t>(info.keywords_slot)].list)
        kw.push_back(k.text);
    j["keywords"] = kw;
  }
  return j;
}

}  // namespace

std::string format_sequence(const Executable& exe, const TreeNode& tree) {
  std::string s;
  for (const TreeNode* l : leaves(tree)) s += (s.empty() ? "" : " ") + exe.symbols[l->symbol].name;
  return s;
}

std::string format_tree(const Executable& exe, const TreeNode& tree) {
  std::string out;
  tree_lines(exe, tree, "", true, true, out);
  return out;
}

std::string format_explanation(const Executable& exe, const Explanation& why,
                               const SourceManager* sources) {
  std::string out;
  explain_lines(exe, why, sources, 2, out);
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

Trajectory build_trajectory(const Executable& exe, const TreeNode& tree, double dt) {
  Trajectory tr;
  auto seq = leaves(tree);
  int D = exe.n_dofs;
  std::vector<Eigen::VectorXd> means, sigmas;
  Eigen::VectorXd m, s;
  double t0 = 0.0;
  for (std::size_t k = 0; k < seq.size(); ++k) {
    const SymbolInfo& info = exe.symbols[seq[k]->symbol];
    if (!info.primitive) continue;
    double T = current_promp(info, seq[k]->terminal).duration;
    tr.segment_start.push_back(t0);
    bool last = k + 1 == seq.size();
    for (int i = 0;; ++i) {
      double t = i * dt;
      if (t >= T - 1e-12) {
        if (!last) break;
        t = T;
      }
      state_at(exe, *seq[k], t / T, m, s);
      tr.t.push_back(t0 + t);
      tr.segment.push_back(static_cast<int>(k));
      means.push_back(m);
      sigmas.push_back(s);
      if (t == T) break;
    }
    t0 += T;
  }
  tr.duration = t0;
  tr.mean.resize(static_cast<Eigen::Index>(means.size()), D);
  tr.sigma.resize(static_cast<Eigen::Index>(means.size()), D);
  for (std::size_t i = 0; i < means.size(); ++i) {
    tr.mean.row(static_cast<Eigen::Index>(i)) = means[i].transpose();
    tr.sigma.row(static_cast<Eigen::Index>(i)) = sigmas[i].transpose();
  }
  tr.jumps = transition_jumps(exe, tree);
  return tr;
}

std::string trajectory_csv(const Executable& exe, const TreeNode& tree, const Trajectory& tr) {
  auto seq = leaves(tree);
  std::string out = "t,segment,primitive";
  for (const std::string& d : exe.dof_names) out += "," + d;
  for (const std::string& d : exe.dof_names) out += "," + d + "_lo";
  for (const std::string& d : exe.dof_names) out += "," + d + "_hi";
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
        list.push_back({{"label", cd.label}, {"phase", cd.phase}, {"point", point_json(cd.point)},
                        {"sigmas", cd.distance}});
      c["conditioned_on"] = list;
      if (info.primitive) {
        c["dofs"] = info.dofs;
        c["endpoint"] = point_json(terminal_endpoint(info, l->terminal));
      }
      cond.push_back(c);
    }
    j["sequence"] = names;
    j["tree"] = tree_json(exe, *result.tree);
    j["conditioning"] = cond;
    if (exe.library) {
      double duration = 0.0;
      for (const TreeNode* l : seq)
        duration += current_promp(exe.symbols[l->symbol], l->terminal).duration;
      auto jumps = transition_jumps(exe, *result.tree);
      double mj = 0.0;
      for (double x : jumps) mj = std::max(mj, x);
      Eigen::VectorXd a, b, s;
      nlohmann::json summary{{"primitives", seq.size()}, {"duration", duration}, {"max_jump", mj}};
      if (!seq.empty()) {
        state_at(exe, *seq.front(), 0.0, a, s);
        state_at(exe, *seq.back(), 1.0, b, s);
        summary["start"] = point_json(a);
        summary["end"] = point_json(b);
      }
      j["trajectory"] = summary;
    }
  }
  j["steps"] = result.steps;
  return j.dump();
}

}  // namespace mpg::runtime
