// SPDX-License-Identifier: Apache-2.0
// The names of 30 induced suite grammars read against the rules of docs/induction.md ("Names"):
// at most three whole words and 24 characters, no numeric suffix, a repetition the plural of its
// unit, a choice named for a word its alternatives share or for its slot, a sequence for a
// distinctive primitive. The reading here is written from the rules, not from names.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <set>
#include <string>
#include <vector>

#include "bench/suite/task_suite.hpp"
#include "grammar/induce/induce_report.hpp"
#include "suite_fixture.hpp"

using namespace mpg;
using induce::InductionGrammar;
using induce::Rhs;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out{""};
  for (char c : s) {
    if (c == '_') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// Rules derivable from k (k included).
std::vector<bool> below(const InductionGrammar& g, std::uint32_t k) {
  std::vector<bool> seen(g.rules.size(), false);
  std::vector<std::uint32_t> todo{k};
  seen[k] = true;
  while (!todo.empty()) {
    const std::uint32_t j = todo.back();
    todo.pop_back();
    for (const Rhs& p : g.rules[j])
      for (induce::Sym s : p)
        if (induce::is_nonterminal_sym(s) && !seen[induce::nonterminal_index(s)]) {
          seen[induce::nonterminal_index(s)] = true;
          todo.push_back(induce::nonterminal_index(s));
        }
  }
  return seen;
}

/// The terminals written in the rules derivable from the symbols of `p`.
std::set<induce::Sym> terminals_of(const InductionGrammar& g, const Rhs& p) {
  std::set<induce::Sym> out;
  for (induce::Sym s : p) {
    if (!induce::is_nonterminal_sym(s)) {
      out.insert(s);
      continue;
    }
    const auto seen = below(g, induce::nonterminal_index(s));
    for (std::size_t j = 0; j < g.rules.size(); ++j)
      if (seen[j])
        for (const Rhs& q : g.rules[j])
          for (induce::Sym t : q)
            if (!induce::is_nonterminal_sym(t)) out.insert(t);
  }
  return out;
}

struct Reading {
  std::vector<std::string> violations;
  int qualified = 0;  ///< names that needed a qualifier word (OTHER_, ALT_)
  int repetitions = 0, choices = 0, sequences = 0;
};

/// Every name of `g` read against the rules.
void read_names(const InductionGrammar& g, const std::vector<std::string>& alphabet,
                const std::vector<std::string>& names, Reading& out) {
  const std::set<std::string> connectors = {"AFTER", "BEFORE", "TO", "OR"};
  const std::set<std::string> qualifiers = {"OTHER",   "THIRD",  "FOURTH", "FIFTH", "SIXTH",
                                            "SEVENTH", "EIGHTH", "NINTH",  "TENTH", "ALT"};
  std::set<std::string> vocabulary;
  for (const std::string& t : alphabet)
    for (const std::string& w : split(upper(t))) {
      vocabulary.insert(w);
      vocabulary.insert(w + "S");
      vocabulary.insert(w + "ES");
    }
  auto words_of_terminal = [&](induce::Sym t) { return split(upper(alphabet[t])); };
  for (std::uint32_t k = 1; k < g.rules.size(); ++k) {
    const std::string& name = names[k];
    auto fail = [&](const std::string& why) {
      std::string v = name;
      v += ": ";
      v += why;
      out.violations.push_back(std::move(v));
    };
    std::vector<std::string> w = split(name);
    if (w.size() > 3) fail("more than three words");
    if (name.size() > 24 && w.size() > 1) fail("more than 24 characters");
    if (std::isdigit(static_cast<unsigned char>(name.back()))) fail("a numeric suffix");
    if (qualifiers.count(w[0])) {
      ++out.qualified;
      w.erase(w.begin(), w.begin() + (w[0] == "ALT" ? 2 : 1));
      if (w.empty()) continue;
    }
    for (const std::string& x : w)
      if (!vocabulary.count(x) && !connectors.count(x)) fail("'" + x + "' is not a whole word");
    const auto& rule = g.rules[k];
    const induce::Sym self = induce::nonterminal_sym(k);
    // X → U X | U or X → X U | U.
    Rhs unit;
    // Y Y …, a repetition written out, is read as one too.
    if (rule.size() == 1 && rule[0].size() >= 2 && induce::is_nonterminal_sym(rule[0][0]) &&
        std::all_of(rule[0].begin(), rule[0].end(), [&](induce::Sym x) { return x == rule[0][0]; }))
      unit = {rule[0][0]};
    if (rule.size() == 2)
      for (int b = 0; b < 2; ++b) {
        const Rhs& base = rule[static_cast<std::size_t>(b)];
        const Rhs& step = rule[static_cast<std::size_t>(1 - b)];
        if (std::find(base.begin(), base.end(), self) != base.end() ||
            step.size() != base.size() + 1)
          continue;
        if ((step.back() == self && std::equal(base.begin(), base.end(), step.begin())) ||
            (step.front() == self && std::equal(base.begin(), base.end(), step.begin() + 1)))
          unit = base;
      }
    if (!unit.empty()) {
      ++out.repetitions;
      std::set<std::string> plurals;
      if (unit.size() == 1 && induce::is_nonterminal_sym(unit[0])) {
        const std::string last = split(names[induce::nonterminal_index(unit[0])]).back();
        plurals = {last + "S", last + "ES"};
      } else {
        for (induce::Sym t : terminals_of(g, unit))
          for (const std::string& x : words_of_terminal(t)) plurals.insert({x + "S", x + "ES"});
      }
      if (std::none_of(w.begin(), w.end(), [&](const std::string& x) { return plurals.count(x); }))
        fail("a repetition that is not the plural of its unit");
    } else if (rule.size() >= 2) {
      ++out.choices;
      std::set<std::string> shared;
      for (std::size_t a = 0; a < rule.size(); ++a) {
        std::set<std::string> here;
        for (induce::Sym t : terminals_of(g, rule[a]))
          for (const std::string& x : words_of_terminal(t)) here.insert(x);
        if (a == 0) {
          shared = here;
        } else {
          std::set<std::string> both;
          for (const std::string& x : shared)
            if (here.count(x)) both.insert(x);
          shared = both;
        }
      }
      const bool by_share =
          std::any_of(w.begin(), w.end(), [&](const auto& x) { return shared.count(x) > 0; });
      const bool by_slot = w.size() >= 2 && (w[0] == "AFTER" || w[0] == "BEFORE");
      const bool by_alternatives = w.size() == 3 && w[1] == "OR";
      if (!by_share && !by_slot && !by_alternatives)
        fail("a choice named neither for what it shares nor for its slot");
    } else {
      ++out.sequences;
      const auto mine = below(g, k);
      std::set<std::string> first_words, any_words;
      for (induce::Sym t : terminals_of(g, rule[0])) {
        bool alone = true;
        for (std::size_t j = 0; j < g.rules.size(); ++j)
          if (!mine[j])
            for (const Rhs& q : g.rules[j])
              alone = alone && std::find(q.begin(), q.end(), t) == q.end();
        for (const std::string& x : words_of_terminal(t)) {
          any_words.insert(x);
          if (alone) first_words.insert(x);
        }
      }
      const auto& allowed = first_words.empty() ? any_words : first_words;
      if (!allowed.count(w[0])) fail("a sequence not named for a distinctive primitive");
    }
  }
}

}  // namespace

TEST_CASE("names: 30 induced suite grammars read against the naming rules", "[names][quality]") {
  induce::InduceOptions options;
  options.iterations = 20;
  options.chains = 1;
  options.trace = false;
  const auto& tasks = test::the_suite();
  // The first 30 tasks with the families interleaved (5 of 6 per family, then 2 more... until 30).
  std::vector<const suite::Task*> chosen;
  for (std::size_t j = 0; chosen.size() < 30; ++j)
    for (int f = 0; f < suite::kFamilyCount && chosen.size() < 30; ++f) {
      std::size_t seen = 0;
      for (const suite::Task& t : tasks)
        if (static_cast<int>(t.family) == f && seen++ == j) chosen.push_back(&t);
    }
  REQUIRE(chosen.size() == 30);
  Reading reading;
  std::size_t named = 0;
  for (const suite::Task* t : chosen) {
    const auto demos = suite::sample_demonstrations(*t, 20, 1);
    options.seed = 1;
    const suite::Induced induced = suite::induce_task(*t, demos, options);
    const auto names = induce::nonterminal_names(induced.grammar, t->alphabet);
    INFO(t->name << "\n" << suite::induced_source(*t, induced));
    const std::set<std::string> unique(names.begin(), names.end());
    CHECK(unique.size() == names.size());
    const std::size_t before = reading.violations.size();
    read_names(induced.grammar, t->alphabet, names, reading);
    for (std::size_t i = before; i < reading.violations.size(); ++i)
      FAIL_CHECK(reading.violations[i]);
    named += names.size() - 1;
  }
  INFO("repetitions " << reading.repetitions << ", choices " << reading.choices << ", sequences "
                      << reading.sequences << ", qualified " << reading.qualified);
  // Every rule kind is read somewhere, and content tells names apart almost always.
  CHECK(reading.repetitions > 0);
  CHECK(reading.choices > 0);
  CHECK(reading.sequences > 0);
  CHECK(reading.qualified * 20 <= static_cast<int>(named));
}

TEST_CASE("names: hand-built grammars follow the rules", "[names]") {
  const std::vector<std::string> ab = {"espresso",  "lungo",       "grasp_milk",
                                       "pour_milk", "return_milk", "add_sugar",
                                       "stir",      "serve",       "home"};
  using induce::nonterminal_sym;
  // START → BREW MILK SUGARS stir serve home | BREW SUGARS stir serve home | BREW MILK stir …
  InductionGrammar g;
  const Rhs tail = {6, 7, 8};
  auto with = [&](Rhs head) {
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  g.rules = {{with({nonterminal_sym(1), nonterminal_sym(2), nonterminal_sym(3)}),
              with({nonterminal_sym(1), nonterminal_sym(3)}),
              with({nonterminal_sym(1), nonterminal_sym(2)}), with({nonterminal_sym(1)})},
             {{0}, {1}},
             {{2, 3, 4}},
             {{5, nonterminal_sym(3)}, {5}}};
  const auto names = induce::nonterminal_names(g, ab);
  CHECK(names[0] == "START");
  // espresso | lungo share no word: named for its slot, the primitive written after it.
  CHECK(names[1] == "BEFORE_STIR");
  CHECK(names[2] == "GRASP_MILK");
  CHECK(names[3] == "ADD_SUGARS");
  Reading reading;
  read_names(g, ab, names, reading);
  CHECK(reading.violations.empty());
}
