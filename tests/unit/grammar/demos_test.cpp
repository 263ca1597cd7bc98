// SPDX-License-Identifier: Apache-2.0
// Unit tests of the demonstrations reader (ir/demos.hpp): comments, blank lines, repeats,
// and clang-style errors naming file:line:col, with a did-you-mean among the terminals.
#include <catch2/catch.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "grammar/corpus.hpp"
#include "grammar_builder.hpp"
#include "ir/demos.hpp"

using namespace mpg;
using namespace mpg::grammar;

TEST_CASE("demonstrations: comments, blank lines and repeats", "[demos]") {
  auto b = test::build(
      "START -> MOVE : 1.0\n"
      "MOVE -> pick close place open home : 1.0\n");
  SourceManager sources;
  const FileId f = sources.add("demos.txt",
                               "# tic-tac-toe turns\n"
                               "pick close place open home\n"
                               "\n"
                               "   \t\n"
                               "pick  close\tplace open home   # the same again\r\n"
                               "home#no space before the comment\n"
                               "pick close place open home");  // no final newline
  Diagnostics diags;
  auto d = ir::read_demonstrations(sources, f, b.symbols, diags);
  REQUIRE(d);
  CHECK_FALSE(diags.has_errors());
  REQUIRE(d->sequences.size() == 4);
  CHECK(d->sequences[0] == test::seq(b.symbols, "pick close place open home"));
  CHECK(d->sequences[1] == d->sequences[0]);
  CHECK(d->sequences[2] == test::seq(b.symbols, "home"));
  CHECK(d->sequences[3] == d->sequences[0]);
  CHECK(d->lines == std::vector<std::uint32_t>{2, 5, 6, 7});
  // Line 5 is "pick  close\tplace open home   # ...": its third word starts at column 13.
  const SourceRange place = ir::word_range(sources, d->ranges[1], 2);
  CHECK(sources.file(f).line_column(place.begin).column == 13);
  CHECK(place.end - place.begin == 5);
  const SourceRange past = ir::word_range(sources, d->ranges[1], 5);  // just after "home"
  CHECK(sources.file(f).line_column(past.begin).column == 28);
  CHECK(past.begin == past.end);
  const Corpus c = Corpus::from(d->sequences);
  CHECK(c.distinct() == 2);
  CHECK(c.counts == std::vector<std::uint64_t>{3, 1});
  CHECK(c.total() == 4);
}

TEST_CASE("demonstrations: unknown terminals are errors at file:line:col", "[demos]") {
  auto b = test::build("START -> a b : 1.0\n");
  SourceManager sources;
  const FileId f = sources.add("d.txt", "a b\n  a  bogus\nSTART b\n");
  Diagnostics diags;
  auto d = ir::read_demonstrations(sources, f, b.symbols, diags);
  CHECK_FALSE(d);
  REQUIRE(diags.error_count() == 2);
  std::ostringstream out;
  diags.print(out, sources);
  const std::string text = out.str();
  CHECK_THAT(text, Catch::Contains("d.txt:2:6: error: unknown terminal 'bogus'"));
  CHECK_THAT(text, Catch::Contains("d.txt:3:1: error: 'START' is a non-terminal"));
  CHECK(format_position(sources, diags.all()[0].range) == "d.txt:2:6");
}

TEST_CASE("demonstrations: an unknown word near a terminal gets a did-you-mean", "[demos]") {
  auto b = test::build("START -> pick_far place_right : 1.0\n");
  SourceManager sources;
  // One edit, two edits, a non-terminal's near-spelling (never suggested) and a far word.
  const FileId f = sources.add("d.txt", "pick_fra place_rihgt\nSTAR xyzzy\n");
  Diagnostics diags;
  CHECK_FALSE(ir::read_demonstrations(sources, f, b.symbols, diags));
  REQUIRE(diags.all().size() == 4);
  CHECK(diags.all()[0].message == "unknown terminal 'pick_fra'; did you mean 'pick_far'?");
  CHECK(diags.all()[1].message == "unknown terminal 'place_rihgt'; did you mean 'place_right'?");
  CHECK(diags.all()[2].message == "unknown terminal 'STAR'");
  CHECK(diags.all()[3].message == "unknown terminal 'xyzzy'");
}

TEST_CASE("demonstrations: unknown words interned as terminals in order of first appearance",
          "[demos]") {
  ir::SymbolTable symbols;
  symbols.intern("START", ir::SymbolKind::NonTerminal);
  symbols.intern("home", ir::SymbolKind::Terminal);
  SourceManager sources;
  const FileId f = sources.add("d.txt", "pick home # pick again\nplace pick home\n");
  Diagnostics diags;
  auto d = ir::read_demonstrations(sources, f, symbols, diags, ir::UnknownWords::intern);
  REQUIRE(d);
  REQUIRE(symbols.size() == 4);
  CHECK(symbols.name(2) == "pick");
  CHECK(symbols.name(3) == "place");
  CHECK(d->sequences == std::vector<ir::Sequence>{{2, 1}, {3, 2, 1}});
  CHECK(diags.all().empty());
  // A non-terminal stays an error even when unknown words are interned.
  const FileId g = sources.add("e.txt", "pick START\n");
  CHECK_FALSE(ir::read_demonstrations(sources, g, symbols, diags, ir::UnknownWords::intern));
  CHECK(diags.error_count() == 1);
}

TEST_CASE("demonstrations: words that hash alike and more words than the cache holds", "[demos]") {
  // The reader's word cache hashes a word's first and last 8 bytes and its length: these
  // 600 terminals share all three and differ only in the middle, and there are more of them
  // than the cache stores, so every lookup must still compare the whole word. The expected
  // ids come from the symbol table's own lookup.
  ir::SymbolTable symbols;
  symbols.intern("START", ir::SymbolKind::NonTerminal);
  std::vector<std::string> words;
  for (int i = 0; i < 600; ++i) {
    words.push_back("abcdefgh" + std::to_string(1000 + i).substr(1) + "stuvwxyz");
    symbols.intern(words.back(), ir::SymbolKind::Terminal);
  }
  std::string text;
  std::vector<ir::Sequence> expected;
  for (int line = 0; line < 50; ++line) {
    ir::Sequence s;
    for (int k = 0; k < 40; ++k) {
      const std::string& w = words[static_cast<std::size_t>((line * 37 + k * 101) % 600)];
      text += w + (k + 1 < 40 ? " " : "\n");
      s.push_back(*symbols.find(w));
    }
    expected.push_back(std::move(s));
  }
  SourceManager sources;
  const FileId f = sources.add("d.txt", std::move(text));
  Diagnostics diags;
  const ir::SymbolTable& fixed = symbols;
  auto d = ir::read_demonstrations(sources, f, fixed, diags);
  REQUIRE(d);
  CHECK(d->sequences == expected);
}

TEST_CASE("demonstrations: a control character in a word is an error at the word", "[demos]") {
  ir::SymbolTable symbols;
  symbols.intern("home", ir::SymbolKind::Terminal);
  SourceManager sources;
  const FileId f = sources.add("d.txt", std::string("home ho\x01me home\n"));
  Diagnostics diags;
  const ir::SymbolTable& fixed = symbols;
  CHECK_FALSE(ir::read_demonstrations(sources, f, fixed, diags));
  REQUIRE(diags.error_count() == 1);
  CHECK(diags.all()[0].range.begin == 5);
  CHECK(diags.all()[0].range.end == 10);
}

TEST_CASE("demonstrations: read by several threads, the same as by one", "[demos]") {
  auto b = test::build(
      "START -> MOVE : 1.0\n"
      "MOVE -> pick close place open home : 1.0\n");
  const std::vector<std::string> words{"pick", "close", "place", "open", "home"};
  // About 3.5 MB (three parts of a megabyte and more), with comments and blank lines; the
  // expectations are built alongside the text.
  std::string text;
  std::vector<ir::Sequence> expected;
  std::vector<std::uint32_t> lines;
  std::uint32_t line = 0;
  for (int d = 0; d < 60000; ++d) {
    ++line;
    if (d % 7 == 3) {
      text += "# a comment line\n";
      continue;
    }
    if (d % 11 == 5) {
      text += "  \n";
      continue;
    }
    ir::Sequence s;
    for (int k = 0; k < 8 + d % 9; ++k) {
      const std::string& w = words[static_cast<std::size_t>((d + k * k) % 5)];
      text += w + ' ';
      s.push_back(*b.symbols.find(w));
    }
    text += "# trailing\n";
    expected.push_back(std::move(s));
    lines.push_back(line);
  }
  REQUIRE(text.size() > (std::size_t{3} << 20));
  SourceManager sources;
  const FileId f = sources.add("d.txt", text);
  const ir::SymbolTable& symbols = b.symbols;
  for (unsigned threads : {1U, 2U, 3U, 8U}) {
    INFO(threads << " threads");
    Diagnostics diags;
    auto d = ir::read_demonstrations(sources, f, symbols, diags, threads);
    REQUIRE(d);
    CHECK(d->sequences == expected);
    CHECK(d->lines == lines);
    REQUIRE(d->ranges.size() == expected.size());
    CHECK(sources.file(f).line_column(d->ranges.back().begin).line == lines.back());
  }
  // An unknown word in the last part: the same single error at its line for any thread count.
  const FileId g = sources.add("e.txt", text + "pick bogus\n");
  for (unsigned threads : {1U, 3U}) {
    Diagnostics diags;
    CHECK_FALSE(ir::read_demonstrations(sources, g, symbols, diags, threads));
    REQUIRE(diags.error_count() == 1);
    CHECK(sources.file(g).line_column(diags.all()[0].range.begin).line == line + 1);
  }
}
