// SPDX-License-Identifier: Apache-2.0
// The library, demonstrations and induction sections of the HTML report (report/): figures
// from report/figures.hpp inlined, and the numbers behind them as tables.
#include "report/sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string_view>

#include "grammar/corpus.hpp"
#include "grammar/earley.hpp"
#include "report/figures.hpp"
#include "report/html_parts.hpp"
#include "runtime/promp/categories.hpp"
#include "runtime/promp/connectivity.hpp"

namespace mpg::report::html {

namespace {

/// Rows of a table printed in full; the rest are counted.
constexpr std::size_t kMaxRows = 200;

std::string words(const ir::SymbolTable& symbols, const ir::Sequence& s) {
  std::string out;
  for (ir::SymbolId t : s) out += (out.empty() ? "" : " ") + symbols.name(t);
  return out;
}

/// `s` for a data: URL: every byte but the unreserved ones of RFC 3986 as %XX.
std::string percent_encoded(std::string_view s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~')
      out += c;
    else
      out += fmt::format("%{:02X}", static_cast<unsigned>(u));
  }
  return out;
}

/// Why demonstration `seq` is not in the language, as `parse` says it.
std::string failure_text(const grammar::ParseResult& r, const ir::Sequence& seq,
                         const ir::SymbolTable& symbols) {
  if (r.over_budget) return "its chart needs more memory than the budget (--max-memory)";
  if (r.fail_position < seq.size())
    return fmt::format("no derivation continues with '{}' (terminal {})",
                       symbols.name(seq[r.fail_position]), r.fail_position + 1);
  return fmt::format(
      "it ends after {} terminals, before a derivation of the start symbol is "
      "complete",
      seq.size());
}

/// The categories' table and, per primitive, ψ^vel (Eq. 7) and its categories (Eq. 8).
std::string library_numbers(const promp::Library& lib) {
  std::string cats;
  for (const promp::Category& c : lib.categories) {
    std::string dofs;
    for (int d : c.dofs)
      dofs += (dofs.empty() ? "" : ", ") + lib.dof_names[static_cast<std::size_t>(d)];
    cats += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"n\">{:.4g}</td></tr>\n",
                        escape(c.name), escape(dofs), c.threshold);
  }
  std::string rows;
  for (const promp::ProMP& p : lib.primitives) {
    const Eigen::VectorXd psi = promp::psi_vel(p);
    std::string in;
    for (int c : promp::assign_categories(psi, lib.categories))
      in += (in.empty() ? "" : ", ") + lib.categories[static_cast<std::size_t>(c)].name;
    rows += fmt::format(
        "<tr><td>{}</td><td class=\"n\">{:.3f}</td><td>{}</td><td class=\"n\">"
        "{:.4g}</td></tr>\n",
        escape(p.name), p.duration, escape(in.empty() ? "—" : in), psi.maxCoeff());
  }
  return fmt::format(
      "<p>{} primitives over {} DOFs ({}).</p>\n<table><tr><th>category</th><th>DOFs</th>"
      "<th>threshold ε (units/s, Eq. 8)</th></tr>\n{}</table>\n<table><tr><th>primitive</th>"
      "<th>duration (s)</th><th>categories (Eq. 8)</th><th>max ψ^vel (units/s, Eq. 7)</th></tr>\n"
      "{}</table>\n",
      lib.primitives.size(), lib.dof_names.size(),
      escape(fmt::format("{}", fmt::join(lib.dof_names, ", "))), cats, rows);
}

/// ε_overlap, the pair that defines it, and the heat map of Fig. 6.
bool connectivity_html(const LibraryPart& part, std::string& out, std::string& error) {
  auto rel = promp::compute_connectivity(*part.library, *part.demos);
  if (!rel) {
    error = part.path + ": " + rel.error();
    return false;
  }
  std::string pair = "no demonstrated pair shares a category";
  if (rel->min_pair_from >= 0)
    pair = fmt::format("the least overlapping demonstrated pair is {} → {}",
                       rel->primitives[static_cast<std::size_t>(rel->min_pair_from)],
                       rel->primitives[static_cast<std::size_t>(rel->min_pair_to)]);
  out = fmt::format(
            "<p>ε_overlap = {:.4g} (α = {} times the smallest demonstrated overlap; {}).</p>\n",
            rel->epsilon, rel->alpha, escape(pair)) +
        plot_figure(overlap_figure(*rel, *part.demos, "connectivity"), "ovl-",
                    "The overlap of every pair per category (Fig. 6), ε marked, demonstrated pairs "
                    "outlined");
  return true;
}

/// Lines listed in a row of the demonstrations table; the rest are counted.
constexpr std::size_t kMaxLines = 8;

/// One row per distinct demonstration, the most frequent first (ties: the first seen first):
/// how often and on which lines it occurs, its length, its words, ln p(d|G) and ln p of its
/// Viterbi tree.
std::string demo_rows(const DemosPart& part, const grammar::Corpus& corpus,
                      const std::vector<std::uint32_t>& slot, const grammar::CorpusScore* scored) {
  std::vector<std::vector<std::uint32_t>> lines(corpus.distinct());
  for (std::size_t i = 0; i < slot.size(); ++i) lines[slot[i]].push_back(part.demos->lines[i]);
  std::vector<std::uint32_t> order(corpus.distinct());
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return corpus.counts[a] > corpus.counts[b];
  });
  std::string rows;
  for (std::size_t r = 0; r < order.size() && r < kMaxRows; ++r) {
    const std::uint32_t k = order[r];
    const std::vector<std::uint32_t>& at = lines[k];
    std::string where = fmt::format(
        "{}",
        fmt::join(at.begin(),
                  at.begin() + static_cast<std::ptrdiff_t>(std::min(at.size(), kMaxLines)), ", "));
    if (at.size() > kMaxLines) where += fmt::format(" and {} more", at.size() - kMaxLines);
    std::string lp;
    if (scored)
      lp = fmt::format("<td class=\"n\">{}</td><td class=\"n\">{}</td>",
                       number(scored->results[k].log_prob),
                       number(scored->results[k].viterbi_log_prob));
    rows += fmt::format(
        "<tr><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{}"
        "</td><td>{}</td>{}</tr>\n",
        r + 1, corpus.counts[k], where, corpus.sequences[k].size(),
        escape(words(*part.symbols, corpus.sequences[k])), lp);
  }
  if (order.size() > kMaxRows)
    rows += fmt::format("<tr><td colspan=\"7\">… and {} more distinct demonstrations</td></tr>\n",
                        order.size() - kMaxRows);
  return fmt::format(
      "<table class=\"demos\"><tr><th>#</th><th>count</th><th>lines</th><th>length</th>"
      "<th>demonstration</th>{}</tr>\n{}</table>\n",
      scored ? "<th>ln p(d|G) (nats, each)</th><th>ln p(Viterbi tree)</th>" : "", rows);
}

/// The failed parses, each at its position in the demonstrations file.
std::string failures_html(const DemosPart& part, const grammar::Corpus& corpus,
                          const std::vector<std::uint32_t>& slot,
                          const grammar::CorpusScore& scored) {
  std::string items;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < slot.size(); ++i) {
    const grammar::ParseResult& r = scored.results[slot[i]];
    if (r.ok) continue;
    if (++failed > kMaxRows) continue;
    const ir::Sequence& seq = corpus.sequences[slot[i]];
    const SourceRange at =
        r.over_budget ? part.demos->ranges[i]
                      : ir::word_range(*part.sources, part.demos->ranges[i], r.fail_position);
    const LineColumn lc = part.sources->file(at.file).line_column(at.begin);
    items += fmt::format(
        "<li class=\"fail\">{}:{}:{}: demonstration {} is not in the language: "
        "{}</li>\n",
        escape(part.path), lc.line, lc.column, i + 1, escape(failure_text(r, seq, *part.symbols)));
  }
  if (failed == 0) return "<p>Every demonstration is in the language.</p>\n";
  if (failed > kMaxRows) items += fmt::format("<li>… and {} more</li>\n", failed - kMaxRows);
  return fmt::format(
      "<p class=\"fail\">{} of {} demonstrations are not in the language:</p>\n"
      "<ul>\n{}</ul>\n",
      failed, slot.size(), items);
}

/// The Viterbi tree of the chosen demonstration (the first in the language when none is).
bool viterbi_html(const DemosPart& part, const grammar::Corpus& corpus,
                  const std::vector<std::uint32_t>& slot, const grammar::CorpusScore& scored,
                  std::map<std::string, std::string>& links, std::string& out, std::string& error) {
  std::size_t i = part.chosen == 0 ? 0 : part.chosen - 1;
  if (part.chosen == 0)
    while (i < slot.size() && !scored.results[slot[i]].ok) ++i;
  if (i >= slot.size()) return true;  // no demonstration is in the language; listed above
  grammar::ParseWorkspace ws;
  const grammar::ParseResult r =
      grammar::parse(*part.grammar, corpus.sequences[slot[i]], ws, {.tree = true});
  if (!r.ok || !r.tree) {
    error = fmt::format("{}:{}: demonstration {} is not in the language, so it has no parse tree",
                        part.path, part.demos->lines[i], i + 1);
    return false;
  }
  ir::DotGraph tree = grammar::tree_graph(*part.grammar, *r.tree);
  link_nonterminals(tree, "demo-", links);
  std::string fig;
  if (!tree_figure(tree, "demo-",
                   fmt::format("The Viterbi tree of demonstration {} (line {}; Fig. 9)", i + 1,
                               part.demos->lines[i]),
                   fig, error))
    return false;
  out = fig;
  return true;
}

}  // namespace

bool library_section(const LibraryPart& part, std::string& out, std::string& error) {
  const promp::Library& lib = *part.library;
  std::string body = library_numbers(lib);
  body += plot_figure(library_figure(lib, "library"), "lib-",
                      "Every primitive's mean ± 2σ per DOF over phase, by category (Fig. 5, 10)");
  body += plot_figure(psi_vel_figure(lib, "psi_vel"), "psi-",
                      "ψ^vel per DOF against each category's threshold ε (Eq. 7-8)");
  if (part.demos) {
    std::string connectivity;
    if (!connectivity_html(part, connectivity, error)) return false;
    body += connectivity;
  }
  out = section("library", "ProMP library " + part.path, body);
  return true;
}

bool demos_section(const DemosPart& part, std::map<std::string, std::string>& links,
                   Summary& summary, std::string& out, std::string& error) {
  std::vector<std::uint32_t> slot;
  std::vector<ir::Sequence> sequences = part.demos->sequences;
  const grammar::Corpus corpus = grammar::Corpus::from(std::move(sequences), slot);
  std::size_t shortest = SIZE_MAX, longest = 0, total = 0;
  for (std::uint32_t s : slot) {
    const std::size_t n = corpus.sequences[s].size();
    shortest = std::min(shortest, n);
    longest = std::max(longest, n);
    total += n;
  }
  std::string body = fmt::format(
      "<p>{} demonstrations, {} distinct; lengths {} to {} terminals, {:.2f} on average.</p>\n",
      slot.size(), corpus.distinct(), slot.empty() ? 0 : shortest, longest,
      slot.empty() ? 0.0 : static_cast<double>(total) / static_cast<double>(slot.size()));
  const std::string counts = fmt::format("<code>{}</code>: {} demonstrations, {} distinct",
                                         escape(part.path), slot.size(), corpus.distinct());
  if (!part.grammar) {
    summary.inputs.push_back({"demonstrations", counts, "demos"});
    out = section("demos", "Demonstrations " + part.path,
                  body + demo_rows(part, corpus, slot, nullptr));
    return true;
  }
  const grammar::CorpusScore scored = grammar::score(*part.grammar, corpus);
  body += fmt::format("<p>ln p(D|G) = {} nats (the sum over the demonstrations, Eq. 10).</p>\n",
                      number(scored.log_likelihood, 6));
  std::size_t outside = 0;
  for (std::uint32_t k : slot) outside += scored.results[k].ok ? 0 : 1;
  summary.inputs.push_back(
      {"demonstrations",
       counts + (outside
                     ? fmt::format(", <span class=\"fail\">{} not in the language</span>", outside)
                     : std::string(", all in the language")),
       "demos"});
  summary.numbers.push_back({"ln p(D|G)",
                             fmt::format("{} nats (the demonstrations under the grammar, Eq. 10)",
                                         number(scored.log_likelihood, 6)),
                             "demos"});
  body += failures_html(part, corpus, slot, scored) + demo_rows(part, corpus, slot, &scored);
  std::string tree;
  if (!viterbi_html(part, corpus, slot, scored, links, tree, error)) return false;
  out = section("demos", "Demonstrations " + part.path, body + tree);
  return true;
}

std::string induction_section(const InductionPart& part) {
  const induce::InduceResult& r = *part.result;
  const induce::Score& s = r.best_score;
  std::string priors;
  for (std::size_t i = 0; i < induce::kPriorCount; ++i) {
    const auto kind = static_cast<induce::PriorKind>(i);
    priors += fmt::format("<tr><td>{}{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>\n",
                          induce::prior_name(kind), kind == part.prior ? " (searched)" : "",
                          number(s.log_priors[i]), number(s.log_posterior(kind)));
  }
  const induce::InductionGrammar& g = r.best_dedup.grammar;
  std::string body = fmt::format(
      "<p>Induced from {}: {} rules, {} productions; ln p(D|G) = {} nats, ln p(G) = {} ({}), "
      "ln posterior = {}; best at iteration {} of chain {}; {} of {} proposals accepted; η_R = "
      "{:.4g}.</p>\n<table><tr><th>prior</th><th>ln p(G) (nats)</th><th>ln p(D|G) + ln p(G)"
      "</th></tr>\n{}</table>\n",
      escape(part.demos_path), g.rules.size(), g.production_count(), number(s.log_likelihood, 6),
      number(s.log_priors[static_cast<std::size_t>(part.prior)], 6), induce::prior_name(part.prior),
      number(s.log_posterior(part.prior), 6), r.best_iteration, r.best_chain, r.accepted,
      r.iterations, r.eta_R, priors);
  body += plot_figure(
      posterior_figure(r, part.prior, "induction"), "ind-",
      "The posterior under every prior and the likelihood over the accepted grammars of "
      "each chain (Fig. 8, 11); the chosen grammar marked");
  const std::string file = part.name + ".mpg";
  body += fmt::format(
      "<h3>The chosen grammar <code>{}</code></h3>\n<p><a class=\"download\" download=\"{}\" "
      "href=\"data:text/plain;charset=utf-8,{}\">Download {}</a>{}</p>\n"
      "<pre class=\"grammar\" id=\"induced-grammar\">{}</pre>\n",
      escape(part.name), escape(file), percent_encoded(part.grammar_text), escape(file),
      part.grammar_text.find("\nlibrary \"") == std::string::npos
          ? ""
          : " (save it next to this page: its <code>library</code> path is relative to the "
            "page's folder)",
      coloured_grammar(part.grammar_text, file, {}));
  return section("induction", "Induced grammar " + part.name, body);
}

}  // namespace mpg::report::html
