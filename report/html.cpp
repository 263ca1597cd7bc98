// SPDX-License-Identifier: Apache-2.0
// The HTML report (report/): the page, its grammar and run sections, and the self-check
// script; the library, demonstrations and induction sections are report/sections.cpp's.
#include "report/html.hpp"

#include <fmt/format.h>

#include "report/figures.hpp"
#include "report/html_parts.hpp"
#include "report/recordings.hpp"
#include "report/sections.hpp"

namespace mpg::report {

namespace {

using html::escape;

std::string point_text(const Eigen::VectorXd& p) {
  std::string s;
  for (Eigen::Index k = 0; k < p.size(); ++k) s += fmt::format("{}{:.3f}", k ? ", " : "", p[k]);
  return "(" + s + ")";
}

/// ln p of the tree: the sum of ln rho over its productions (nats).
double tree_log_prob(const runtime::Executable& exe, const runtime::TreeNode& root) {
  double lp = 0;
  std::vector<const runtime::TreeNode*> stack{&root};
  while (!stack.empty()) {
    const runtime::TreeNode* n = stack.back();
    stack.pop_back();
    if (n->code >= 0) lp += exe.codes[static_cast<std::size_t>(n->code)].log_prob;
    for (const auto& c : n->children)
      if (c) stack.push_back(c.get());
  }
  return lp;
}

/// The sequence table: per primitive, the targets it traversed and the jump to the next one.
std::string run_numbers(const RunPart& run) {
  const runtime::Executable& exe = *run.exe;
  const auto seq = runtime::leaves(*run.tree);
  const std::vector<double> jumps = runtime::transition_jumps(exe, *run.tree);
  std::string rows;
  for (std::size_t k = 0; k < seq.size(); ++k) {
    std::string traversed;
    for (const runtime::Conditioning& c : seq[k]->terminal.conditionings)
      if (c.is_traversed())
        traversed += fmt::format("{}{} at phase {:.2f}: {} ({:.2f} σ before)",
                                 traversed.empty() ? "" : "<br>", escape(c.label), c.phase,
                                 point_text(c.point), c.distance);
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", k + 1,
                        escape(exe.symbols[seq[k]->symbol].name), traversed,
                        k < jumps.size() ? fmt::format("{:.3g}", jumps[k]) : std::string());
  }
  double max_jump = 0;
  for (double j : jumps) max_jump = std::max(max_jump, j);
  return fmt::format(
      "<p>sequence: <b>{}</b></p>\n<p>ln p(tree) = {:.6f} nats; largest jump at a transition "
      "{}</p>\n<table><tr><th>#</th><th>primitive</th><th>targets traversed</th><th>jump to the "
      "next (joint units)</th></tr>\n{}</table>\n",
      escape(runtime::format_sequence(exe, *run.tree)), tree_log_prob(exe, *run.tree),
      jumps.empty() ? std::string("— (no library)") : fmt::format("{:.3g} joint units", max_jump),
      rows);
}

/// The run: its numbers, its parse tree (non-terminals added to `links`) and its trajectory.
bool run_section(const RunPart& run, std::map<std::string, std::string>& links, std::string& out,
                 std::string& error) {
  const runtime::Executable& exe = *run.exe;
  ir::DotGraph tree = runtime::tree_graph(exe, *run.tree);
  html::link_nonterminals(tree, "tree-", links);
  std::string tree_html;
  if (!html::tree_figure(tree, "tree-",
                         "The parse tree (Fig. 9): productions with their probabilities, "
                         "terminals with keywords and targets",
                         tree_html, error))
    return false;
  std::string body = run_numbers(run) + tree_html;
  if (exe.library) {
    const runtime::Trajectory traj = runtime::build_trajectory(exe, *run.tree, run.dt);
    body +=
        html::figure(render(run_figure(exe, *run.tree, traj, "trajectory"), ImageFormat::svg),
                     "traj-", "Every DOF over time, mean ± 2σ per primitive, targets as markers");
  }
  out = html::section("run", "Run", body);
  return true;
}

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, sans-serif; margin: 1.5em; color: #222; }
summary { font-size: 1.25em; font-weight: bold; cursor: pointer; margin: 0.6em 0; }
figure { margin: 0.5em 0; } figure svg { max-width: 100%; height: auto; }
table { border-collapse: collapse; margin: 0.4em 0; }
td, th { border: 1px solid #bbb; padding: 0.2em 0.5em; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
pre.grammar { background: #f7f7f7; padding: 0.8em; overflow-x: auto; }
.kw { color: #0072b2; font-weight: bold; } .nt { color: #d55e00; } .t { color: #009e73; }
.com { color: #777; font-style: italic; } .str { color: #cc79a7; } .num { color: #56b4e9; }
.attr { color: #e69f00; } .builtin, .mod { color: #0072b2; }
.fail { color: #b00020; }
#mpg-selfcheck { color: #777; font-size: 0.8em; }
)css";

/// Counts the figures and those with an empty bounding box; records errors raised on load.
constexpr const char* kSelfCheck = R"js(
(function () {
  var errors = [];
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });
  window.addEventListener('load', function () {
    var figs = document.querySelectorAll('figure.mpg-figure svg'), empty = 0;
    figs.forEach(function (svg) {
      var r = svg.getBoundingClientRect(), b = svg.getBBox();
      if (!(r.width > 0 && r.height > 0 && b.width > 0 && b.height > 0)) empty++;
    });
    var out = document.getElementById('mpg-selfcheck');
    out.setAttribute('data-figures', figs.length);
    out.setAttribute('data-empty', empty);
    out.setAttribute('data-errors', errors.length);
    out.textContent = 'figures ' + figs.length + ', empty ' + empty + ', errors ' + errors.length +
                      (errors.length ? ': ' + errors.join('; ') : '');
  });
})();
)js";

}  // namespace

bool report_html(const ReportInput& in, std::string& page, std::string& error) {
  std::map<std::string, std::string> links;  // non-terminal -> its first node in a tree
  std::string library, demos, run;
  if (in.library && !html::library_section(*in.library, library, error)) return false;
  if (in.run && !run_section(*in.run, links, run, error)) return false;
  if (in.demos && !html::demos_section(*in.demos, links, demos, error)) return false;
  std::string body;
  if (in.grammar)
    body += html::section("grammar", "Grammar " + in.grammar->path,
                          "<pre class=\"grammar\">" +
                              html::coloured_grammar(in.grammar->text, in.grammar->path, links) +
                              "</pre>\n");
  body += library + demos + run;
  if (in.recordings) body += recordings_section(*in.recordings);
  if (in.induction) body += html::induction_section(*in.induction);
  page = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n"
      "<style>{}</style>\n<script>{}</script>\n</head>\n<body>\n<h1>{}</h1>\n"
      "<p><code>{}</code></p>\n{}<p id=\"mpg-selfcheck\"></p>\n</body>\n</html>\n",
      escape(in.title), kStyle, kSelfCheck, escape(in.title), escape(in.command), body);
  return true;
}

}  // namespace mpg::report
