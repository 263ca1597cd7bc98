// SPDX-License-Identifier: Apache-2.0
// The HTML report (report/): the page, its grammar and run sections, and the self-check
// script; the library, demonstrations and induction sections are report/sections.cpp's.
#include "report/html.hpp"

#include <fmt/format.h>

#include "ide/ide.hpp"
#include "ir/program.hpp"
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

/// The run: its numbers, its parse tree (non-terminals added to `links`) and its trajectory;
/// its sequence and ln p(tree) in the summary.
bool run_section(const RunPart& run, std::map<std::string, std::string>& links,
                 html::Summary& summary, std::string& out, std::string& error) {
  const runtime::Executable& exe = *run.exe;
  summary.numbers.push_back({"the run's sequence",
                             fmt::format("<b>{}</b>, ln p(tree) = {} nats",
                                         escape(runtime::format_sequence(exe, *run.tree)),
                                         html::number(tree_log_prob(exe, *run.tree), 6)),
                             "run"});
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
    body += html::plot_figure(run_figure(exe, *run.tree, traj, "trajectory"), "traj-",
                              "Every DOF over time, mean ± 2σ per primitive, targets as markers");
  }
  out = html::section("run", "Run", body);
  return true;
}

/// The summary's rows of the inputs: each file given with its counts.
html::Summary summary_of_inputs(const ReportInput& in) {
  html::Summary s;
  if (in.grammar) {
    std::string counts;
    const ide::Analysis analysis(in.grammar->text,
                                 {.path = in.grammar->path, .load_library = false});
    if (const ir::Program* p = analysis.program()) {
      std::size_t terminals = 0;
      for (ir::SymbolId k = 0; k < p->symbols.size(); ++k) terminals += p->symbols.is_terminal(k);
      counts = fmt::format(": {} rules, {} productions, {} terminals", p->grammar.rules.size(),
                           p->grammar.production_count(), terminals);
    }
    s.inputs.push_back(
        {"grammar", fmt::format("<code>{}</code>{}", escape(in.grammar->path), counts), "grammar"});
  }
  if (in.library) {
    const promp::Library& lib = *in.library->library;
    s.inputs.push_back({"ProMP library",
                        fmt::format("<code>{}</code>: {} primitives over {} DOFs, {} categories",
                                    escape(in.library->path), lib.primitives.size(),
                                    lib.dof_names.size(), lib.categories.size()),
                        "library"});
  }
  return s;
}

/// The summary's rows of the induction: how it searched, and the induced grammar's size and
/// ln posterior under the searched prior.
void induction_summary(const InductionPart& part, html::Summary& summary) {
  const induce::InduceResult& r = *part.result;
  const induce::Score& s = r.best_score;
  const std::size_t chains = r.chains.size();
  summary.inputs.push_back(
      {"induction",
       fmt::format("from <code>{}</code>, prior {}, {} chains of {} iterations",
                   escape(part.demos_path), induce::prior_name(part.prior), chains,
                   chains == 0 ? 0 : static_cast<std::size_t>(r.iterations) / chains),
       "induction"});
  summary.numbers.push_back(
      {"the induced grammar",
       fmt::format("<code>{}</code>: {} rules, {} productions; ln p(D|G) + ln p(G) = {} nats "
                   "({} prior), ln p(D|G) = {} nats",
                   escape(part.name), r.best_dedup.grammar.rules.size(),
                   r.best_dedup.grammar.production_count(),
                   html::number(s.log_posterior(part.prior), 6), induce::prior_name(part.prior),
                   html::number(s.log_likelihood, 6)),
       "induction"});
}

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, sans-serif; margin: 1.5em; color: #222; }
summary { font-size: 1.25em; font-weight: bold; cursor: pointer; margin: 0.6em 0; }
figure { margin: 0.5em 0; overflow-x: auto; } figure svg { max-width: 100%; height: auto; }
h1 { font-size: 1.5em; margin: 0.2em 0; } p.command { margin: 0.2em 0 0.6em; }
p.command code { white-space: pre-wrap; word-break: break-all; font-size: 0.85em; color: #555; }
table.summary { margin: 0.3em 0; } table.summary caption { text-align: left; font-weight: bold; }
table.summary th { text-align: left; font-weight: normal; white-space: nowrap; }
nav#contents ol { display: inline; padding: 0; } nav#contents li { display: inline; }
nav#contents li + li::before { content: " · "; color: #777; }
a.download { font-weight: bold; }
table { border-collapse: collapse; margin: 0.4em 0; }
td, th { border: 1px solid #bbb; padding: 0.2em 0.5em; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
pre.grammar { background: #f7f7f7; padding: 0.8em; overflow-x: auto; }
.kw { color: #0072b2; font-weight: bold; } .nt { color: #d55e00; } .t { color: #009e73; }
.com { color: #777; font-style: italic; } .str { color: #cc79a7; } .num { color: #56b4e9; }
.attr { color: #e69f00; } .builtin, .mod { color: #0072b2; }
.fail { color: #b00020; }
)css";

/// Counts the figures and those with an empty bounding box; records errors raised on load. Only
/// as attributes of a hidden element, for tests: nothing of it shows on the page.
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
    if (errors.length) out.setAttribute('data-error-messages', errors.join('; '));
  });
})();
)js";

}  // namespace

bool report_html(const ReportInput& in, std::string& page, std::string& error) {
  std::map<std::string, std::string> links;  // non-terminal -> its first node in a tree
  html::Summary summary = summary_of_inputs(in);
  std::string library, demos, run;
  if (in.library && !html::library_section(*in.library, library, error)) return false;
  if (in.run && !run_section(*in.run, links, summary, run, error)) return false;
  if (in.demos && !html::demos_section(*in.demos, links, summary, demos, error)) return false;
  if (in.induction) induction_summary(*in.induction, summary);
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
      "<p class=\"command\"><code>{}</code></p>\n{}{}{}<p id=\"mpg-selfcheck\" hidden></p>\n"
      "</body>\n</html>\n",
      escape(in.title), kStyle, kSelfCheck, escape(in.title), escape(in.command),
      html::summary_html(summary), html::contents_html(body), body);
  return true;
}

}  // namespace mpg::report
