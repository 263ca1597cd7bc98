// SPDX-License-Identifier: Apache-2.0
// Unit tests of report::report_html (report/html.hpp): the page of a tic-tac-toe run with its
// grammar, library and demonstrations holds the six figures (library, psi_vel, overlap, a
// Viterbi tree, the run's tree and trajectory), loads nothing from outside, keeps the ids of
// its inlined SVGs unique (so that each figure's glyphs and clip paths stay its own), and every
// in-page link (the grammar's non-terminals) reaches an element of the page; parts left out
// leave their sections out.
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <regex>
#include <set>

#include "ir/demos.hpp"
#include "report/html.hpp"
#include "runtime/promp/demos.hpp"
#include "tictactoe_run.hpp"

using namespace mpg;

namespace {

/// An attribute value as the browser sees it: the entities Graphviz writes decoded.
std::string decoded(const std::string& s) {
  return std::regex_replace(s, std::regex("&#45;"), "-");
}

}  // namespace

TEST_CASE("html report: figures, unique ids, links that land", "[report][html]") {
  const std::string source = test::read_example("examples/tictactoe/tictactoe.mpg");
  const test::TictactoeRun t = test::run_tictactoe("pick_near", "place_left");
  REQUIRE(t.result.ok);
  const runtime::RunResult& r = t.result;
  const test::Compiled* c = t.compiled.get();
  // Demonstrations: one in the language, one that stops before `open` (terminal 4).
  const std::string demo_text =
      "pick_far close place_right open home\npick_near close place_left home\n";
  SourceManager sources;
  Diagnostics diags;
  const auto demos =
      ir::read_demonstrations(sources, sources.add("d.txt", demo_text), c->program->symbols, diags);
  REQUIRE(demos);
  auto compiled = grammar::CompiledGrammar::compile(c->program->symbols, c->program->grammar);
  REQUIRE(compiled);
  const auto promp_demos = promp::read_demos(demo_text, c->library->names(), "d.txt");
  REQUIRE(promp_demos);
  const report::GrammarPart g{.path = "tictactoe.mpg", .text = source};
  const report::LibraryPart l{.library = &*c->library, .path = "lib.json", .demos = &*promp_demos};
  const report::DemosPart d{.demos = &*demos,
                            .sources = &sources,
                            .symbols = &c->program->symbols,
                            .grammar = &*compiled,
                            .path = "d.txt"};
  const report::RunPart run{.exe = &*c->exe, .tree = &*r.tree, .dt = 0.02};
  std::string html, error;
  REQUIRE(report::report_html({.title = "test",
                               .command = "mpgc report <test>",
                               .grammar = &g,
                               .library = &l,
                               .demos = &d,
                               .run = &run},
                              html, error));
  auto occurrences = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = html.find(what); at != std::string::npos; at = html.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(occurrences("<figure class=\"mpg-figure\"><svg") == 6);
  CHECK(occurrences("<details open id=") == 4);
  // ln p(d|G) of the first: ln(0.6 · 0.53) (Table 2); the second fails at terminal 4, column 28.
  CHECK(html.find(fmt::format("<td class=\"n\">{:.4f}</td>", std::log(0.6 * 0.53))) !=
        std::string::npos);
  CHECK(html.find("d.txt:2:28: demonstration 2 is not in the language: no derivation continues "
                  "with &#39;home&#39;") == std::string::npos);
  CHECK(html.find("d.txt:2:28: demonstration 2 is not in the language: no derivation continues "
                  "with 'home' (terminal 4)") != std::string::npos);
  // Self-contained: no URL other than in-page fragments and the SVG namespaces.
  const std::regex url(R"re((?:src|href)="([^"#][^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url); it != std::sregex_iterator();
       ++it)
    CHECK((*it)[1] == "");
  CHECK(html.find("<link") == std::string::npos);
  std::map<std::string, int> ids;
  const std::regex id(R"re(\sid="([^"]+)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), id); it != std::sregex_iterator();
       ++it)
    ++ids[decoded((*it)[1])];
  for (const auto& [name, count] : ids) {
    INFO(name);
    CHECK(count == 1);
  }
  // Every fragment reference (glyph uses, clip paths, the non-terminal links) lands.
  const std::regex ref(R"re((?:href="#|url\(#)([^")]+))re");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator();
       ++it) {
    INFO((*it)[1]);
    CHECK(ids.count((*it)[1]) == 1);
    linked.insert((*it)[1]);
  }
  // The grammar's non-terminals on this run's path link to their tree nodes: START, MOVE, TO
  // and LEFT (Table 2 for pick_near and a left field); RIGHT is not in the tree.
  for (const char* nt : {"START", "MOVE", "TO", "LEFT"})
    CHECK(linked.count(std::string("tree-nt_") + nt));
  CHECK_FALSE(linked.count("tree-nt_RIGHT"));
  CHECK(html.find("<a class=\"nt\" href=\"#tree-nt_MOVE\">MOVE</a>") != std::string::npos);
  // RIGHT is in the Viterbi tree of the first demonstration, so it links there.
  CHECK(linked.count("demo-nt_RIGHT"));
}

TEST_CASE("html report: a part left out leaves its section out", "[report][html]") {
  const test::TictactoeRun t = test::run_tictactoe("pick_far", "place_right");
  REQUIRE(t.result.ok);
  const report::GrammarPart g{.path = "tictactoe.mpg",
                              .text = test::read_example("examples/tictactoe/tictactoe.mpg")};
  const report::RunPart run{.exe = &*t.compiled->exe, .tree = &*t.result.tree};
  std::string html, error;
  REQUIRE(report::report_html({.title = "t", .grammar = &g, .run = &run}, html, error));
  CHECK(html.find("<details open id=\"grammar\">") != std::string::npos);
  CHECK(html.find("<details open id=\"run\">") != std::string::npos);
  for (const char* absent : {"library", "demos", "induction"})
    CHECK(html.find(std::string("<details open id=\"") + absent + "\">") == std::string::npos);
  REQUIRE(report::report_html({.title = "t", .grammar = &g}, html, error));
  CHECK(html.find("<figure") == std::string::npos);
  CHECK(html.find("<a class=\"nt\"") == std::string::npos);  // no tree to link to
}

TEST_CASE("html report: summary, contents, distinct demonstrations, readable figures",
          "[report][html]") {
  const std::string source = test::read_example("examples/tictactoe/tictactoe.mpg");
  const test::TictactoeRun t = test::run_tictactoe("pick_far", "place_left");
  REQUIRE(t.result.ok);
  const test::Compiled* c = t.compiled.get();
  // Three demonstrations of two distinct sequences: the second twice (lines 2 and 3).
  const std::string demo_text =
      "pick_far close place_right open home\npick_near close place_left open home\n"
      "pick_near close place_left open home\n";
  SourceManager sources;
  Diagnostics diags;
  const auto demos =
      ir::read_demonstrations(sources, sources.add("d.txt", demo_text), c->program->symbols, diags);
  REQUIRE(demos);
  auto compiled = grammar::CompiledGrammar::compile(c->program->symbols, c->program->grammar);
  REQUIRE(compiled);
  const report::GrammarPart g{.path = "tictactoe.mpg", .text = source};
  const report::LibraryPart l{.library = &*c->library, .path = "lib.json"};
  const report::DemosPart d{.demos = &*demos,
                            .sources = &sources,
                            .symbols = &c->program->symbols,
                            .grammar = &*compiled,
                            .path = "d.txt"};
  const report::RunPart run{.exe = &*c->exe, .tree = &*t.result.tree, .dt = 0.02};
  std::string html, error;
  REQUIRE(report::report_html(
      {.title = "t", .grammar = &g, .library = &l, .demos = &d, .run = &run}, html, error));
  // The summary comes before every section, then the contents link each section in order.
  const auto summary = html.find("<section id=\"summary\">");
  const auto contents = html.find("<nav id=\"contents\">");
  REQUIRE(summary != std::string::npos);
  REQUIRE(contents != std::string::npos);
  CHECK(summary < contents);
  CHECK(contents < html.find("<details"));
  const std::string nav = html.substr(contents, html.find("</nav>", contents) - contents);
  std::string order;
  const std::regex href(R"re(href="#([a-z]+)")re");
  for (auto it = std::sregex_iterator(nav.begin(), nav.end(), href); it != std::sregex_iterator();
       ++it)
    order += (*it)[1].str() + " ";
  CHECK(order == "grammar library demos run ");
  // ln p(D|G) = ln(0.6 · 0.53) + 2 ln(0.4 · 0.47) (Table 2), in the summary and the section.
  const double lp = std::log(0.6 * 0.53) + 2 * std::log(0.4 * 0.47);
  const std::string section = html.substr(summary, contents - summary);
  CHECK(section.find(fmt::format("{:.6f} nats (the demonstrations", lp)) != std::string::npos);
  CHECK(section.find("<b>pick_far close place_left open home</b>") != std::string::npos);
  CHECK(section.find("3 demonstrations, 2 distinct") != std::string::npos);
  // One row per distinct sequence, the most frequent first: count 2 on lines 2 and 3.
  CHECK(html.find(fmt::format("<tr><td class=\"n\">1</td><td class=\"n\">2</td><td>2, 3</td><td "
                              "class=\"n\">5</td><td>pick_near close place_left open home</td>"
                              "<td class=\"n\">{:.4f}</td>",
                              std::log(0.4 * 0.47))) != std::string::npos);
  CHECK(html.find("<tr><td class=\"n\">2</td><td class=\"n\">1</td><td>1</td>") !=
        std::string::npos);
  CHECK(html.find("<tr><td class=\"n\">3</td>") == std::string::npos);
  // Every figure keeps its smallest text at 10 px or more at its narrowest: font size (user
  // units) × min-width (px) / viewBox width (user units).
  const std::regex root(
      R"re(<figure class="mpg-figure"><svg[^>]* width="([0-9.]+)pt"[^>]* viewBox="[0-9.]+ [0-9.]+ ([0-9.]+) [0-9.]+"[^>]* data-font-size="([0-9.]+)" style="min-width: ([0-9.]+)px")re");
  std::size_t figures = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), root); it != std::sregex_iterator();
       ++it, ++figures) {
    const double natural = std::stod((*it)[1]) * 4 / 3, view = std::stod((*it)[2]);
    const double font = std::stod((*it)[3]), keep = std::stod((*it)[4]);
    INFO("figure " << figures + 1 << ": " << natural << " px natural, min-width " << keep);
    CHECK(font * keep / view >= 10.0);
    CHECK(keep <= std::ceil(natural));
  }
  CHECK(figures == 5);  // library, psi_vel, Viterbi tree, run tree, trajectory
  CHECK(html.find("figures ") == std::string::npos);
  CHECK(html.find("<p id=\"mpg-selfcheck\" hidden></p>") != std::string::npos);
}
