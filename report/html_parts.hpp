// SPDX-License-Identifier: Apache-2.0
// The pieces the report's sections are made of (report/, internal to report/html*.cpp): HTML
// escaping, an SVG figure inlined with its ids prefixed (cairo's glyph ids would clash between
// figures), a folding section, and the grammar coloured from the editor analysis (ide/).
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "ir/dot.hpp"

namespace mpg::report::html {

/// `s` with & < > " escaped.
std::string escape(std::string_view s);

/// A folding section, open: <details id="ID"><summary>TITLE</summary>BODY</details>.
std::string section(const std::string& id, const std::string& title, const std::string& body);

/// An SVG document as an inline <figure> with a caption: the XML prolog dropped, every id (and
/// every reference to one) prefixed with `prefix`, so that figures of one page cannot clash.
std::string figure(const std::string& svg, const std::string& prefix, const std::string& caption);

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

/// A number for a table: fixed with `digits` decimals, "−∞" and "∞" for infinities.
std::string number(double x, int digits = 4);

}  // namespace mpg::report::html
