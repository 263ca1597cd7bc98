// SPDX-License-Identifier: Apache-2.0
// The pieces the report's sections are made of (report/, internal to report/html*.cpp): HTML
// escaping, an SVG figure inlined with its ids prefixed (cairo's glyph ids would clash between
// figures), a folding section, and the grammar coloured from the editor analysis (ide/).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "ir/dot.hpp"
#include "report/plot.hpp"

namespace mpg::report::html {

/// `s` with & < > " escaped.
std::string escape(std::string_view s);

/// A folding section, open: <details id="ID"><summary>TITLE</summary>BODY</details>.
std::string section(const std::string& id, const std::string& title, const std::string& body);

/// The smallest text of a figure as the page lays it out, CSS px: a figure narrower than the
/// page is shown at its own size (1 pt = 4/3 px), a wider one is shrunk to the page's width but
/// not below this, and scrolls sideways instead.
inline constexpr double kMinTextPx = 10;

/// An SVG document as an inline <figure> with a caption: the XML prolog dropped, every id (and
/// every reference to one) prefixed with `prefix`, so that figures of one page cannot clash.
/// `smallest_font` is the size of its smallest text in the SVG's user units (0: the smallest
/// `font-size` of its <text> elements, as Graphviz writes them, else kFontSize: a
/// report::Figure's text is glyph outlines); the <svg> gets it as
/// `data-font-size` and a CSS min-width that keeps that text at kMinTextPx or more.
std::string figure(const std::string& svg, const std::string& prefix, const std::string& caption,
                   double smallest_font = 0);

/// A report::Figure drawn as SVG (report::render) and inlined by figure().
std::string plot_figure(const Figure& f, const std::string& prefix, const std::string& caption);

/// The id a tree figure gives the node of a non-terminal, before the figure's prefix.
std::string anchor_of(const std::string& nonterminal);

/// Gives the first box of every non-terminal of `tree` its anchor; records in `links` (name
/// -> the element's id in the page) those not linked yet. Figures prefixed with `prefix`.
void link_nonterminals(ir::DotGraph& tree, const std::string& prefix,
                       std::map<std::string, std::string>& links);

/// A parse tree laid out by Graphviz as an inline figure; false and `error` set when it is too
/// large or Graphviz rejects it.
bool tree_figure(const ir::DotGraph& tree, const std::string& prefix, const std::string& caption,
                 std::string& out, std::string& error);

/// The grammar source as coloured HTML (<span> per token); every non-terminal in `links`
/// links to its element.
std::string coloured_grammar(const std::string& text, const std::string& path,
                             const std::map<std::string, std::string>& links);

/// What the top of the page says before any section: one row per input given (its file and
/// counts) and per headline number (the run's sequence, ln p(D|G), the induced posterior), each
/// linking to the section it comes from. The sections' builders add their rows.
struct Summary {
  struct Row {
    std::string label;    ///< plain text
    std::string html;     ///< the value, HTML
    std::string section;  ///< the id of the section it links to
  };
  std::vector<Row> inputs, numbers;
};

/// The summary as <section id="summary">: the inputs' table and the headline numbers' table.
std::string summary_html(const Summary& summary);

/// The table of contents, <nav id="contents">: a link to every section of `body` (each
/// <details … id="ID"><summary>TITLE</summary> that section() writes), in page order.
std::string contents_html(const std::string& body);

/// A number for a table: fixed with `digits` decimals, "−∞" and "∞" for infinities.
std::string number(double x, int digits = 4);

}  // namespace mpg::report::html
