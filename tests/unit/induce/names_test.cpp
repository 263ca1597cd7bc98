// SPDX-License-Identifier: Apache-2.0
// Unit tests of the names that describe the language (grammar/induce/induce_report.hpp) on
// hand-built grammars: plurals for repeated units, the common part of a choice, the defining
// primitive of a sub-task; deterministic and unique.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <set>

#include "grammar/induce/induce_report.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;
using induce_test::parse;

namespace {

const std::vector<std::string> kAb = {"pick_far",    "pick_near",  "close",     "place_left",
                                      "place_right", "open",       "home",      "take_board",
                                      "close_board", "give_board", "open_board"};

/// The name of the non-terminal called `rule` in `text` (parse order = index).
std::string name_in(const std::string& text, std::size_t rule) {
  return nonterminal_names(parse(text, kAb), kAb)[rule];
}

}  // namespace

TEST_CASE("a choice is named by its common part", "[names]") {
  CHECK(name_in("START -> P close X open home ; P -> pick_far | pick_near ;"
                "X -> place_left | place_right",
                1) == "PICK");
  CHECK(name_in("START -> P close X open home ; P -> pick_far | pick_near ;"
                "X -> place_left | place_right",
                2) == "PLACE");
  // The choice inside a frame: the common word at the differing position.
  CHECK(name_in("START -> pick_far T home ; T -> close place_left open | close place_right open",
                1) == "PLACE");
  // No shared word: named for its slot, before `home`.
  CHECK(name_in("START -> C home ; C -> close | open", 1) == "BEFORE_HOME");
  CHECK(name_in("START -> pick_far C ; C -> close | open", 1) == "AFTER_PICK_FAR");
}

TEST_CASE("a repeated unit gets a plural, a sequence its first distinctive primitive", "[names]") {
  const std::string right =
      "START -> BOARDS home ; BOARDS -> BOARD BOARDS | BOARD ;"
      "BOARD -> take_board close_board give_board open_board";
  const auto names = nonterminal_names(parse(right, kAb), kAb);
  CHECK(names[2] == "TAKE_BOARD");
  CHECK(names[1] == "TAKE_BOARDS");
  // `home` is written elsewhere too, so the sequence is named for `open`, its first primitive
  // that belongs to it alone.
  CHECK(name_in("START -> home T ; T -> home open close", 1) == "OPEN");
  // Left recursion too, and the unit a terminal.
  CHECK(name_in("START -> HS pick_far ; HS -> HS home | home", 1) == "HOMES");
  // A unit of several symbols written inline: the plural of the name of its string.
  CHECK(name_in("START -> R home ; R -> take_board close_board give_board open_board R |"
                " take_board close_board give_board open_board",
                1) == "TAKE_BOARDS");
  CHECK(name_in("START -> R home ; R -> close open R | close open", 1) == "CLOSES");
  CHECK(name_in("START -> R home ; R -> R close open | close open", 1) == "CLOSES");
  // Not a repetition (two different units): no plural.
  CHECK(name_in("START -> R ; R -> home R | open", 1) != "HOMES");
}

TEST_CASE("names stay unique and deterministic", "[names]") {
  const std::string text =
      "START -> P close X open Q ; P -> pick_far | pick_near ; X -> place_left | place_right ;"
      "Q -> pick_near | pick_far";
  const auto g = canonicalize(parse(text, kAb)).grammar;
  const auto names = nonterminal_names(g, kAb);
  const std::set<std::string> unique(names.begin(), names.end());
  CHECK(unique.size() == names.size());
  // The second choice over the picks is told apart by its slot, not by a number.
  CHECK(unique.count("PICK") == 1);
  CHECK(unique.count("AFTER_OPEN") + unique.count("BEFORE_CLOSE") == 1);
  for (const std::string& n : names)
    CHECK_FALSE(std::isdigit(static_cast<unsigned char>(n.back())));
  CHECK(nonterminal_names(g, kAb) == names);
  for (const std::string& t : kAb) CHECK(unique.count(t) == 0);
}

TEST_CASE("names are identifiers whatever the words, and START gives way to a word START",
          "[names]") {
  const std::vector<std::string> words = {"START", "pick-far", "a.b", "é"};
  // START -> N1 N2 ; N1 -> 'START' 'pick-far' ; N2 -> 'a.b' 'é' (terminals by index).
  InductionGrammar g;
  g.rules = {{Rhs{nonterminal_sym(1), nonterminal_sym(2)}}, {Rhs{0, 1}}, {Rhs{2, 3}}};
  const auto names = nonterminal_names(g, words);
  CHECK(names[0] == "START_RULE");
  for (const std::string& n : names) {
    INFO(n);
    CHECK(std::all_of(n.begin(), n.end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    }));
    CHECK(std::find(words.begin(), words.end(), n) == words.end());
  }
}

TEST_CASE("a choice of sequences is named for a word they share", "[names]") {
  const std::string units =
      "START -> US home ; US -> U US | U ; U -> B | P C ;"
      "B -> take_board close_board give_board open_board ; P -> pick_far | pick_near ;"
      "C -> close place_left open | close place_right open";
  const auto names = nonterminal_names(parse(units, kAb), kAb);
  // The board turn and the pick-and-place share the word CLOSE (close_board, close).
  CHECK(names[2] == "CLOSE");
  CHECK(names[1] == "CLOSES");
  // Two alternatives that start with the same unit are not "PICK_OR_PICK".
  const auto same =
      nonterminal_names(parse("START -> U home ; U -> P C | P open ; P -> pick_far | pick_near ;"
                              "C -> close place_left open | close place_right open",
                              kAb),
                        kAb);
  CHECK(same[1].find("PICK_OR_PICK") == std::string::npos);
}
