// SPDX-License-Identifier: Apache-2.0
// Unit tests of report/graph.hpp and the one dot writer (ir/dot.hpp): parse trees of the PCFG
// engine and of runs, laid out by libgvc and read back from the SVG. Expected node and edge
// counts and the left-to-right order of the leaves come from the input sequence and the
// grammar's shape (closed forms), not from the program's output.
#include <algorithm>
#include <catch2/catch.hpp>
#include <regex>

#include "../runtime/helpers.hpp"
#include "grammar/compiled_grammar.hpp"
#include "grammar/earley.hpp"
#include "report/graph.hpp"
#include "tictactoe_run.hpp"

using namespace mpg;

namespace {

/// One node of Graphviz's SVG: its title (dot id), whether it is an ellipse, its text lines
/// and the x of its first text (pt).
struct SvgNode {
  std::string id;
  bool ellipse = false;
  std::vector<std::string> lines;
  double x = 0;
};

struct SvgGraph {
  std::vector<SvgNode> nodes;
  int edges = 0;  ///< edges drawn with a path (invisible ones are not)
};

std::string unescape(std::string s) {
  for (auto [from, to] :
       {std::pair{"&#45;", "-"}, {"&gt;", ">"}, {"&lt;", "<"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + 1))
      s.replace(at, std::string(from).size(), to);
  }
  return s;
}

SvgGraph read_svg(const std::string& svg) {
  SvgGraph g;
  const std::regex group(R"re(<g id="(node|edge)[0-9]+" class="(?:node|edge)">([\s\S]*?)</g>)re");
  const std::regex title(R"re(<title>([^<]*)</title>)re");
  const std::regex text(R"re(<text[^>]* x="([-0-9.]+)"[^>]*>([^<]*)</text>)re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), group); it != std::sregex_iterator();
       ++it) {
    const std::string body = (*it)[2];
    if ((*it)[1] == "edge") {
      g.edges += body.find("<path") != std::string::npos;
      continue;
    }
    SvgNode n;
    std::smatch m;
    if (std::regex_search(body, m, title)) n.id = unescape(m[1]);
    n.ellipse = body.find("<ellipse") != std::string::npos;
    for (auto t = std::sregex_iterator(body.begin(), body.end(), text); t != std::sregex_iterator();
         ++t) {
      if (n.lines.empty()) n.x = std::stod((*t)[1]);
      n.lines.push_back(unescape((*t)[2]));
    }
    g.nodes.push_back(std::move(n));
  }
  return g;
}

/// The first text line of every ellipse (terminal), left to right.
std::vector<std::string> leaves_left_to_right(const SvgGraph& g) {
  std::vector<const SvgNode*> leaves;
  for (const SvgNode& n : g.nodes)
    if (n.ellipse) leaves.push_back(&n);
  std::sort(leaves.begin(), leaves.end(), [](auto* a, auto* b) { return a->x < b->x; });
  std::vector<std::string> out;
  out.reserve(leaves.size());
  for (const SvgNode* n : leaves) out.push_back(n->lines.at(0));
  return out;
}

std::string render_svg(const ir::DotGraph& graph) {
  std::string error;
  auto svg = report::render_dot(ir::print_dot(graph), report::ImageFormat::svg, error);
  INFO(error);
  REQUIRE(svg);
  return *svg;
}

std::vector<std::string> words(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

TEST_CASE("graph: the Viterbi tree of a^n b^n, leaves in sequence order", "[report][graph]") {
  auto c = test::compile(test::read_example("examples/anbn/anbn.mpg"));
  REQUIRE(c->program);
  auto g = grammar::CompiledGrammar::compile(c->program->symbols, c->program->grammar);
  REQUIRE(g);
  const ir::SymbolId a = *c->program->symbols.find("a"), b = *c->program->symbols.find("b");
  for (std::size_t n : {1u, 4u, 9u}) {
    std::vector<ir::SymbolId> seq(n, a);
    seq.insert(seq.end(), n, b);
    grammar::ParseWorkspace ws;
    const grammar::ParseResult r = grammar::parse(*g, seq, ws, {.tree = true});
    REQUIRE(r.tree);
    const SvgGraph svg = read_svg(render_svg(grammar::tree_graph(*g, *r.tree)));
    // START -> A, then n nested A's (A -> a A b, innermost A -> a b): 1 + n + 2n nodes, a tree.
    INFO("n = " << n);
    CHECK(svg.nodes.size() == 3 * n + 1);
    CHECK(svg.edges == static_cast<int>(3 * n));
    std::vector<std::string> expected(n, "a");
    expected.insert(expected.end(), n, "b");
    CHECK(leaves_left_to_right(svg) == expected);
  }
}

TEST_CASE("graph: a tic-tac-toe run's tree with keywords and targets", "[report][graph]") {
  const test::TictactoeRun t = test::run_tictactoe("pick_far", "place_right");
  REQUIRE(t.result.ok);
  const runtime::RunResult& r = t.result;
  const test::Compiled* c = t.compiled.get();
  const SvgGraph svg = read_svg(render_svg(runtime::tree_graph(*c->exe, *r.tree)));
  // Table 2 for pick_far and a right field: START -> MOVE -> pick_far TO, TO -> RIGHT home,
  // RIGHT -> close place_right open: 4 non-terminals and 5 terminals, 8 edges.
  const std::vector<std::string> expected = words("pick_far close place_right open home");
  CHECK(svg.nodes.size() == 4 + expected.size());
  CHECK(svg.edges == 8);
  CHECK(leaves_left_to_right(svg) == expected);
  for (const SvgNode& n : svg.nodes) {
    if (!n.ellipse) continue;
    const bool keyed = n.lines[0] == "pick_far" || n.lines[0] == "place_right";
    INFO(n.lines[0]);
    // A terminal with a keyword shows it and the target it traversed, as --tree does.
    REQUIRE(n.lines.size() == (keyed ? 3u : 1u));
    if (!keyed) continue;
    const std::string key = n.lines[0] == "pick_far" ? "stone" : "field";
    CHECK(n.lines[1] == "keywords: " + key);
    CHECK(n.lines[2].rfind(key + " = (", 0) == 0);
    CHECK(n.lines[2].find("at phase 1.00") != std::string::npos);
  }
}

TEST_CASE("graph: dot text escapes labels and keeps the bottom row in order", "[report][graph]") {
  ir::DotGraph g;
  g.name = "q\"uote";
  for (const char* label : {"root", "say \"hi\"", "back\\slash", "c"})
    g.nodes.push_back(ir::dot_node({label}, ir::DotShape::ellipse));
  g.nodes[0].shape = ir::DotShape::box;
  for (std::size_t k : {3u, 1u, 2u}) g.edges.push_back(ir::dot_edge(0, k, "1"));
  g.bottom_row = {3, 1, 2};
  const std::string dot = ir::print_dot(g);
  CHECK(dot.find(R"(label="say \"hi\"")") != std::string::npos);
  CHECK(dot.find(R"(label="back\\slash")") != std::string::npos);
  CHECK(dot.find("ordering=out;") != std::string::npos);
  const SvgGraph svg = read_svg(render_svg(g));
  CHECK(svg.nodes.size() == 4);
  CHECK(svg.edges == 3);
  CHECK(leaves_left_to_right(svg) == std::vector<std::string>{"c", "say \"hi\"", "back\\slash"});
}

TEST_CASE("graph: errors name the file and the reason", "[report][graph]") {
  std::string error;
  CHECK_FALSE(report::render_dot("digraph { a -> ", report::ImageFormat::svg, error));
  CHECK(error.find("Graphviz cannot read the graph") != std::string::npos);
  ir::DotGraph big;
  big.nodes.resize(report::kMaxGraphNodes + 1);
  CHECK_FALSE(report::write_graph(big, "never_written.svg", error));
  CHECK(error.find("more than the 3000") != std::string::npos);
  CHECK_FALSE(report::write_graph(big, "x.pdf", error));
  CHECK(error == "x.pdf: unknown figure format, use .svg or .png");
  ir::DotGraph one;
  one.nodes.push_back(ir::dot_node({"x"}, ir::DotShape::box));
  auto png = report::render_dot(ir::print_dot(one), report::ImageFormat::png, error);
  REQUIRE(png);
  CHECK(png->substr(1, 3) == "PNG");
}
