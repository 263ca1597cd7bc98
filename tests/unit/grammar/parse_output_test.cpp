// SPDX-License-Identifier: Apache-2.0
// Unit tests of the parse listing (grammar/parse_output.hpp): the streamed JSON is the document
// nlohmann::json reads back, with numbers worked out by hand for Table 1's grammar, and the text
// form's trees cap their indentation however deep they are.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "grammar/earley.hpp"
#include "grammar/parse_output.hpp"
#include "grammar_builder.hpp"

using namespace mpg;
using namespace mpg::grammar;
using test::build;
using test::compile_ok;
using test::seq;

namespace {

/// The listing of `demos` (one per line) under `g`, as `mpgc parse` lists them.
struct Listed {
  std::vector<std::uint32_t> lines, slot;
  Corpus corpus;
  CorpusScore scored;
};

Listed list(const CompiledGrammar& g, ir::SymbolTable& symbols,
            const std::vector<std::string>& demos, bool trees) {
  Listed l;
  std::vector<Sequence> seqs;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    seqs.push_back(seq(symbols, demos[i]));
    l.lines.push_back(static_cast<std::uint32_t>(i + 1));
  }
  l.corpus = Corpus::from(std::move(seqs), l.slot);
  l.scored = score(g, l.corpus, {.trees = trees});
  return l;
}

}  // namespace

TEST_CASE("parse listing: the JSON document of Table 1's grammar, read back", "[parse_output]") {
  auto b = build(
      "START -> A : 1.0\n"
      "A -> a b : 0.7 | a A b : 0.3\n");
  const CompiledGrammar g = compile_ok(b);
  // a b twice (p = 0.7), a a b b (p = 0.3 · 0.7) and a b b (not in the language: it fails at
  // the third terminal, after "a b" is complete).
  const Listed l = list(g, b.symbols, {"a b", "a a b b", "a b", "a b b"}, true);
  const ParseListing listing{.grammar = g,
                             .grammar_name = "table1",
                             .demos_path = "d.txt",
                             .lines = l.lines,
                             .slot = l.slot,
                             .corpus = l.corpus,
                             .scored = l.scored,
                             .all_ok = false};
  BufferedWriter out(nullptr);
  write_parse_json(out, listing, "[]");
  const nlohmann::json j = nlohmann::json::parse(out.take());
  CHECK(j["grammar"] == "table1");
  CHECK(j["demonstrations"] == 4);
  CHECK(j["distinct"] == 3);
  CHECK(j["ok"] == false);
  CHECK(j["log_likelihood"].is_null());  // -inf: one demonstration is outside the language
  const auto& s = j["sequences"];
  REQUIRE(s.size() == 4);
  CHECK(s[0]["log_likelihood"].get<double>() == Approx(std::log(0.7)).epsilon(1e-12));
  CHECK(s[1]["log_likelihood"].get<double>() == Approx(std::log(0.21)).epsilon(1e-12));
  CHECK(s[2]["line"] == 3);
  CHECK(s[3]["ok"] == false);
  CHECK(s[3]["fail_position"] == 2);
  CHECK(s[1]["terminals"] == nlohmann::json({"a", "a", "b", "b"}));
  // The tree of a a b b: START → A → a A b, with A → a b inside, and its spans.
  const auto& t = s[1]["tree"];
  CHECK(t["symbol"] == "START");
  CHECK(t["end"] == 4);
  const auto& a = t["children"][0];
  CHECK(a["probability"].get<double>() == 0.3);
  CHECK(a["children"][1]["begin"] == 1);
  CHECK(a["children"][1]["end"] == 3);
  CHECK(a["children"][1]["probability"].get<double>() == 0.7);
  CHECK(a["children"][2]["symbol"] == "b");
}

TEST_CASE("parse listing: text trees cap their indentation at 32 levels", "[parse_output]") {
  auto b = build("START -> A : 1.0\nA -> a A : 0.5 | a : 0.5\n");
  const CompiledGrammar g = compile_ok(b);
  ParseWorkspace ws;
  const ParseResult r = parse(g, test::repeat(b.symbols, "a", 40), ws, {.tree = true});
  REQUIRE(r.tree);
  const std::string text = format_tree(g, *r.tree);
  // START, then A at depths 1…40 and a leaf under each: 81 lines; none indented past 64.
  std::size_t lines = 0, widest = 0, marked = 0;
  for (std::size_t at = 0, end = 0; at < text.size(); at = end + 1, ++lines) {
    end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    widest = std::max(widest, line.find_first_not_of(' '));
    if (line.find("[depth ") != std::string::npos) ++marked;
  }
  CHECK(lines == 81);
  CHECK(widest == 64);
  // Depth d > 32 carries a marker: A at depths 33…40 and the leaves at depths 33…41.
  CHECK(marked == 8 + 9);
}
