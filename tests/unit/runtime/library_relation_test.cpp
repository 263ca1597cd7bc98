// SPDX-License-Identifier: Apache-2.0
// Unit tests of the library-to-inducer adapter (runtime/library_relation.hpp) on the tic-tac-toe
// example: every demonstrated pair is connectible (ε is at most the smallest demonstrated
// overlap), the relation follows the alphabet's order, missing terminals are reported, and
// demonstration words the library lacks are errors at their words with a did-you-mean.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "ir/demos.hpp"
#include "runtime/library_relation.hpp"
#include "runtime/promp/library.hpp"
#include "util/files.hpp"

using namespace mpg;

namespace {

struct Example {
  promp::Library library;
  ir::SymbolTable symbols;
  ir::Demonstrations demos;
};

Example load_tictactoe() {
  const std::string dir = std::string(MPG_SOURCE_DIR) + "/examples/tictactoe";
  auto lib = promp::load_library(dir + "/tictactoe.promp.json");
  REQUIRE(lib.ok());
  std::string read_error;
  auto text = read_file(dir + "/demos.txt", read_error);
  REQUIRE(text);
  Example ex{std::move(lib).value(), {}, {}};
  SourceManager sources;
  const FileId f = sources.add("demos.txt", std::move(text).value());
  Diagnostics diags;
  auto d = ir::read_demonstrations(sources, f, ex.symbols, diags, ir::UnknownWords::intern);
  REQUIRE(d);
  ex.demos = std::move(*d);
  return ex;
}

std::vector<std::string> alphabet_of(const ir::SymbolTable& symbols) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < symbols.size(); ++i)
    out.push_back(symbols.name(static_cast<ir::SymbolId>(i)));
  return out;
}

}  // namespace

TEST_CASE("library relation: demonstrated pairs connect, categories are the library's",
          "[library_relation]") {
  const Example ex = load_tictactoe();
  const auto alphabet = alphabet_of(ex.symbols);
  auto rel = runtime::library_relation(ex.library, alphabet, ex.demos.sequences);
  REQUIRE(rel.ok());
  CHECK(rel->unmatched.empty());
  const auto& r = rel->relation;
  CHECK(r.alphabet_size == alphabet.size());
  CHECK(r.category_names == std::vector<std::string>{"arm", "hand"});
  for (const ir::Sequence& s : ex.demos.sequences)
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      // Consecutive primitives of one category in a demonstration: overlap >= min >= ε.
      const auto& ca = r.categories[s[i]];
      const auto& cb = r.categories[s[i + 1]];
      const bool share = std::any_of(ca.begin(), ca.end(), [&](std::uint32_t c) {
        return std::find(cb.begin(), cb.end(), c) != cb.end();
      });
      if (share) CHECK(r.connectible[s[i]][s[i + 1]] == 1);
    }
}

TEST_CASE("library relation: follows the alphabet order and reports missing terminals",
          "[library_relation]") {
  const Example ex = load_tictactoe();
  const auto alphabet = alphabet_of(ex.symbols);
  auto base = runtime::library_relation(ex.library, alphabet, ex.demos.sequences);
  REQUIRE(base.ok());
  // The alphabet reversed, with one terminal the library lacks in front.
  std::vector<std::string> other{"spoon"};
  other.insert(other.end(), alphabet.rbegin(), alphabet.rend());
  const std::size_t n = alphabet.size();
  auto to_other = [&](ir::SymbolId t) { return static_cast<ir::SymbolId>(n - t); };
  std::vector<ir::Sequence> seqs;
  for (const ir::Sequence& s : ex.demos.sequences) {
    ir::Sequence m{0};  // spoon first: dropped before the threshold is derived
    for (ir::SymbolId t : s) m.push_back(to_other(t));
    seqs.push_back(std::move(m));
  }
  auto rel = runtime::library_relation(ex.library, other, seqs);
  REQUIRE(rel.ok());
  CHECK(rel->unmatched == std::vector<std::string>{"spoon"});
  CHECK(rel->relation.categories[0].empty());
  for (std::size_t t = 0; t < n; ++t) {
    const auto ot = to_other(static_cast<ir::SymbolId>(t));
    CHECK(rel->relation.categories[ot] == base->relation.categories[t]);
    for (std::size_t u = 0; u < n; ++u)
      CHECK(rel->relation.connectible[ot][to_other(static_cast<ir::SymbolId>(u))] ==
            base->relation.connectible[t][u]);
  }
}

TEST_CASE("library relation: demonstration words the library lacks are errors at their words",
          "[library_relation]") {
  const std::string dir = std::string(MPG_SOURCE_DIR) + "/examples/tictactoe";
  auto lib = promp::load_library(dir + "/tictactoe.promp.json");
  REQUIRE(lib.ok());
  SourceManager sources;
  // Line 2 holds two misspellings, line 3 the second one again and a word far from any name.
  const std::string text =
      "pick_far close place_left open home\n"
      "pick_far clse place_rihgt open home\n"
      "# a comment\n"
      "place_rihgt zzzzzz\n";
  const FileId f = sources.add("typo.txt", text);
  ir::SymbolTable symbols;
  Diagnostics read;
  auto demos = ir::read_demonstrations(sources, f, symbols, read, ir::UnknownWords::intern);
  REQUIRE(demos);
  Diagnostics diags;
  CHECK_FALSE(
      runtime::check_demonstration_words(*lib, "lib.json", sources, *demos, symbols, diags));
  const auto& all = diags.all();
  REQUIRE(all.size() == 3);
  // Positions from the text: line 2 starts at byte 36, "clse" 9 bytes in, "place_rihgt" 14.
  const std::size_t line2 = text.find('\n') + 1;
  CHECK(all[0].range.begin == line2 + 9);
  CHECK(all[0].range.end == line2 + 13);
  CHECK(all[0].message ==
        "unknown primitive 'clse': lib.json has no such primitive; did you mean 'close'?");
  CHECK(all[0].notes.size() == 1);
  CHECK(all[1].range.begin == line2 + 14);
  CHECK(all[1].message ==
        "unknown primitive 'place_rihgt' (2 occurrences): lib.json has no such "
        "primitive; did you mean 'place_right'?");
  CHECK(all[1].notes.empty());
  CHECK(all[2].range.begin == text.find("zzzzzz"));
  CHECK(all[2].message == "unknown primitive 'zzzzzz': lib.json has no such primitive");

  Diagnostics clean;
  SourceManager good_sources;
  const FileId g = good_sources.add("good.txt", "pick_far close place_left open home\n");
  ir::SymbolTable good_symbols;
  auto good =
      ir::read_demonstrations(good_sources, g, good_symbols, clean, ir::UnknownWords::intern);
  REQUIRE(good);
  CHECK(runtime::check_demonstration_words(*lib, "lib.json", good_sources, *good, good_symbols,
                                           clean));
  CHECK(clean.all().empty());
}
