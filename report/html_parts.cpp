// SPDX-License-Identifier: Apache-2.0
// The pieces of the HTML report (report/): escaping, inline figures with prefixed ids, folding
// sections, and the grammar coloured from the editor analysis's semantic tokens (ide/, the
// colouring `mpgc lsp` gives) plus keywords, comments, strings and numbers.
#include "report/html_parts.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <sstream>

#include "ide/ide.hpp"
#include "report/graph.hpp"

namespace mpg::report::html {

std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string section(const std::string& id, const std::string& title, const std::string& body) {
  return fmt::format("<details open id=\"{}\"><summary>{}</summary>\n{}</details>\n", id,
                     escape(title), body);
}

namespace {

/// The number that starts attribute `name`'s value in `tag` (`name="12.5pt"` → 12.5), or 0.
double number_attribute(std::string_view tag, std::string_view name, std::size_t skip = 0) {
  const std::string key = fmt::format(" {}=\"", name);
  const auto at = tag.find(key);
  if (at == std::string_view::npos) return 0;
  std::istringstream in(std::string(tag.substr(at + key.size(), 64)));
  double x = 0;
  for (std::size_t i = 0; i <= skip; ++i)
    if (!(in >> x)) return 0;
  return x;
}

/// The smallest `font-size="…"` of the SVG's elements, user units; 0 when it has none.
double smallest_font_size(std::string_view svg) {
  double smallest = 0;
  for (auto at = svg.find(" font-size=\""); at != std::string_view::npos;
       at = svg.find(" font-size=\"", at + 1)) {
    const double size = number_attribute(svg.substr(at, 40), "font-size");
    if (size > 0 && (smallest == 0 || size < smallest)) smallest = size;
  }
  return smallest;
}

}  // namespace

std::string figure(const std::string& svg, const std::string& prefix, const std::string& caption,
                   double smallest_font) {
  std::string s = svg.substr(std::min(svg.find("<svg"), svg.size()));
  for (auto [from, to] : {std::pair<std::string, std::string>{"id=\"", "id=\"" + prefix},
                          {"href=\"#", "href=\"#" + prefix},
                          {"url(#", "url(#" + prefix}}) {
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  }
  // No font-size at all: a report::Figure, whose text cairo draws as glyph outlines.
  if (smallest_font <= 0) smallest_font = smallest_font_size(s);
  if (smallest_font <= 0) smallest_font = kFontSize;
  const std::size_t root_end = std::min(s.find('>'), s.size());
  const std::string_view root = std::string_view(s).substr(0, root_end);
  const double view_width = number_attribute(root, "viewBox", 2);      // user units
  const double natural = number_attribute(root, "width") * 4.0 / 3.0;  // "Wpt" in CSS px
  if (smallest_font > 0 && view_width > 0 && natural > 0 && root_end < s.size()) {
    // Shrunk to the page's width, the text stays kMinTextPx high at this width or more.
    const double keep = std::min(natural, std::ceil(kMinTextPx * view_width / smallest_font));
    s.insert(root_end, fmt::format(" data-font-size=\"{:g}\" style=\"min-width: {:g}px\"",
                                   smallest_font, keep));
  }
  return fmt::format("<figure class=\"mpg-figure\">{}<figcaption>{}</figcaption></figure>\n", s,
                     escape(caption));
}

std::string plot_figure(const Figure& f, const std::string& prefix, const std::string& caption) {
  return figure(render(f, ImageFormat::svg), prefix, caption, kFontSize);
}

std::string anchor_of(const std::string& nonterminal) {
  return "nt_" + nonterminal;
}

void link_nonterminals(ir::DotGraph& tree, const std::string& prefix,
                       std::map<std::string, std::string>& links) {
  std::map<std::string, bool> seen;
  for (ir::DotNode& n : tree.nodes) {
    if (n.shape != ir::DotShape::box || n.lines.empty() || seen[n.lines[0]]) continue;
    seen[n.lines[0]] = true;
    n.anchor = anchor_of(n.lines[0]);
    links.emplace(n.lines[0], prefix + n.anchor);
  }
}

bool tree_figure(const ir::DotGraph& tree, const std::string& prefix, const std::string& caption,
                 std::string& out, std::string& error) {
  if (tree.nodes.size() > kMaxGraphNodes) {
    error = fmt::format("the parse tree has {} nodes, more than the {} a figure is drawn for",
                        tree.nodes.size(), kMaxGraphNodes);
    return false;
  }
  auto svg = render_dot(ir::print_dot(tree), ImageFormat::svg, error);
  if (!svg) return false;
  out = figure(*svg, prefix, caption);
  return true;
}

std::string coloured_grammar(const std::string& text, const std::string& path,
                             const std::map<std::string, std::string>& links) {
  ide::Analysis analysis(text, {.path = path, .load_library = false});
  std::map<std::uint32_t, ide::SemanticToken> tokens;
  for (const ide::SemanticToken& t : analysis.semantic_tokens()) tokens.emplace(t.range.begin, t);
  static const char* const kClass[] = {"t", "nt", "attr", "builtin", "mod", "param", "var", "var"};
  std::string out;
  std::size_t i = 0;
  auto span = [&](const char* cls, std::size_t end) {
    out += fmt::format("<span class=\"{}\">{}</span>", cls,
                       escape(std::string_view(text).substr(i, end - i)));
    i = end;
  };
  auto word_end = [&](std::size_t k) {
    while (k < text.size() && (std::isalnum(static_cast<unsigned char>(text[k])) || text[k] == '_'))
      ++k;
    return k;
  };
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (auto t = tokens.find(static_cast<std::uint32_t>(i));
        t != tokens.end() && t->second.range.end > i) {
      const std::size_t end = t->second.range.end;
      const std::string name = text.substr(i, end - i);
      const auto link = links.find(name);
      if (t->second.type == ide::TokenType::NonTerminal && link != links.end()) {
        out +=
            fmt::format("<a class=\"nt\" href=\"#{}\">{}</a>", escape(link->second), escape(name));
        i = end;
      } else {
        span(kClass[static_cast<int>(t->second.type)], end);
      }
    } else if (text.compare(i, 2, "//") == 0) {
      span("com", std::min(text.find('\n', i), text.size()));
    } else if (c == '"') {
      const std::size_t close = text.find('"', i + 1);
      span("str", close == std::string::npos ? text.size() : close + 1);
    } else if (std::isdigit(c)) {
      std::size_t k = i;
      while (k < text.size() &&
             (std::isdigit(static_cast<unsigned char>(text[k])) || text[k] == '.'))
        ++k;
      span("num", k);
    } else if (std::isalpha(c) || c == '_') {
      const std::size_t end = word_end(i);
      if (ide::is_keyword(std::string_view(text).substr(i, end - i))) {
        span("kw", end);
      } else {
        out += escape(std::string_view(text).substr(i, end - i));
        i = end;
      }
    } else {
      out += escape(std::string_view(text).substr(i, 1));
      ++i;
    }
  }
  return out;
}

std::string summary_html(const Summary& summary) {
  auto table = [](const char* caption, const std::vector<Summary::Row>& rows) {
    std::string out;
    for (const Summary::Row& r : rows)
      out += fmt::format("<tr><th><a href=\"#{}\">{}</a></th><td>{}</td></tr>\n", escape(r.section),
                         escape(r.label), r.html);
    return rows.empty()
               ? std::string()
               : fmt::format("<table class=\"summary\"><caption>{}</caption>\n{}</table>\n",
                             caption, out);
  };
  return "<section id=\"summary\">\n" + table("Inputs", summary.inputs) +
         table("Results", summary.numbers) + "</section>\n";
}

std::string contents_html(const std::string& body) {
  static const std::string kOpen = "<details open id=\"", kTitle = "\"><summary>";
  std::string items;
  for (auto at = body.find(kOpen); at != std::string::npos; at = body.find(kOpen, at + 1)) {
    const std::size_t id = at + kOpen.size(), id_end = body.find(kTitle, id);
    const std::size_t title_end = body.find("</summary>", id_end);
    if (id_end == std::string::npos || title_end == std::string::npos) break;
    const std::size_t title = id_end + kTitle.size();
    items += fmt::format("<li><a href=\"#{}\">{}</a></li>", body.substr(id, id_end - id),
                         body.substr(title, title_end - title));
  }
  return items.empty() ? std::string()
                       : "<nav id=\"contents\"><b>Contents:</b> <ol>" + items + "</ol></nav>\n";
}

std::string number(double x, int digits) {
  if (std::isinf(x)) return x < 0 ? "−∞" : "∞";
  if (std::isnan(x)) return "—";
  return fmt::format("{:.{}f}", x, digits);
}

}  // namespace mpg::report::html
