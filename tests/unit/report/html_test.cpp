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
