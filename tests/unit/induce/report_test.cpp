// SPDX-License-Identifier: Apache-2.0
// Unit tests of the inducer's output side (grammar/induce_report.hpp) and of the paper mode:
// names, finite languages, complete actions, and Eq. 21's reverse move as printed vs checked.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "grammar/induce/induce_report.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;
using induce_test::parse;

namespace {
const std::vector<std::string> kTicTacToe = {"pick_far",   "pick_near", "close", "place_right",
                                             "place_left", "open",      "home"};
}

TEST_CASE("names are readable, unique and stable", "[names]") {
  const auto g =
      canonicalize(
          parse(
              "START -> MOVE ; MOVE -> pick_near TO | pick_far TO ; TO -> LEFT home | RIGHT home ;"
              "LEFT -> close place_left open ; RIGHT -> close place_right open",
              kTicTacToe))
          .grammar;
  const auto names = nonterminal_names(g, kTicTacToe);
  REQUIRE(names.size() == 5);
  CHECK(names[0] == "START");
  const std::set<std::string> unique(names.begin(), names.end());
  CHECK(unique.size() == names.size());
  // `close` and `open` are in both turns, so each turn is named for its place.
  CHECK(unique.count("PLACE_LEFT") == 1);
  CHECK(unique.count("PLACE_RIGHT") == 1);
  CHECK(unique.count("PLACE") == 1);  // LEFT home | RIGHT home: the word the places share
  CHECK(unique.count("PICK") == 1);
  CHECK(nonterminal_names(g, kTicTacToe) == names);
  // Same production twice under different non-terminals: told apart by more of the content
  // (no numeric suffix), never a terminal's name.
  const auto g2 = parse("START -> A x | B y ; A -> a b ; B -> a b", {"a", "b", "x", "y"});
  const auto n2 = nonterminal_names(g2, {"a", "b", "x", "y"});
  CHECK(n2[1] == "A");
  CHECK(n2[2] == "A_B");
}

TEST_CASE("finite languages are memoised and capped", "[names]") {
  const auto g = parse("START -> A A A A A A ; A -> B B | b ; B -> a | b", {"a", "b"});
  const auto langs = finite_languages(g, 1000, 100);
  REQUIRE(langs[2]);
  CHECK(langs[2]->size() == 2);
  REQUIRE(langs[1]);
  CHECK(langs[1]->size() == 5);                   // aa ab ba bb b
  CHECK_FALSE(finite_languages(g, 100, 100)[0]);  // 5^6 strings exceed the cap
  const auto rec = parse("START -> A ; A -> a A | a", {"a"});
  CHECK_FALSE(finite_languages(rec)[1]);
}

TEST_CASE("complete actions need a library's categories", "[tiebreak]") {
  ConnectivityRelation rel;
  rel.alphabet_size = kTicTacToe.size();
  rel.category_names = {"arm", "hand"};
  rel.categories = {{0}, {0}, {1}, {0}, {0}, {1}, {0}};
  rel.connectible.assign(kTicTacToe.size(), std::vector<char>(kTicTacToe.size(), 0));
  rel.connectible[5][2] = rel.connectible[2][5] = 1;  // open <-> close
  rel.connectible[6][0] = rel.connectible[6][1] = 1;  // home -> pick
  const auto turn = parse(
      "START -> N1 home | N2 home ; N1 -> pick_far L | pick_near L ; N2 -> pick_far R | "
      "pick_near R ; L -> close place_left open ; R -> close place_right open",
      kTicTacToe);
  const auto other = parse(
      "START -> pick_far X | pick_near X ; X -> close Y ; Y -> place_left Z | place_right Z ;"
      "Z -> open home",
      kTicTacToe);
  CHECK(complete_actions(turn, rel) == 2);
  CHECK(complete_actions(other, rel) == 0);
  CHECK(complete_actions(turn, ConnectivityRelation::everything(kTicTacToe.size())) == 0);
  const Rhs whole = {0, 2, 4, 5, 6};  // pick_far close place_left open home: home -> pick_far
  CHECK(is_complete_action(whole, rel));
  const Rhs twice = {2, 5, 2, 5};  // close open close open: not minimal
  CHECK_FALSE(is_complete_action(twice, rel));
}

TEST_CASE("paper mode takes Eq. 21's reverse as printed; the default checks it", "[paper]") {
  // Inserting A → a b where "a b" also occurs elsewhere: the reverse chunk would replace both.
  const std::vector<std::string> ab = {"a", "b", "c"};
  const auto g = canonicalize(parse("START -> A c | a b ; A -> a b", ab));
  const ProposalOptions opts{OpWeights{}, ChunkProposal::Uniform, 0.1};
  const auto rel = ConnectivityRelation::everything(3);
  const Domains d = compute_domains(g.grammar, rel, opts, {});
  Move m;
  m.op = Op::Insert;
  m.a = d.insert.at(0);
  const CanonicalGrammar next = canonicalize(apply_move(g.grammar, m));
  const Domains dn = compute_domains(next.grammar, rel, opts, {});
  const ProposalProbs paper = proposal_probs(ProposalMode::Paper, opts.weights, g, d, m, next, dn);
  const ProposalProbs checked =
      proposal_probs(ProposalMode::Formula, opts.weights, g, d, m, next, dn);
  const ProposalProbs exact = proposal_probs(ProposalMode::Exact, opts.weights, g, d, m, next, dn);
  CHECK(std::isfinite(paper.log_reverse));
  CHECK(checked.log_reverse == -INFINITY);
  CHECK(exact.log_reverse == -INFINITY);
  CHECK(paper.log_forward == Approx(exact.log_forward));
  const InduceOptions p = paper_options();
  CHECK(p.prior == PriorKind::GrammarPoisson);
  CHECK(p.proposal.chunk == ChunkProposal::Uniform);
  CHECK(p.mode == ProposalMode::Paper);
  CHECK(p.chains == 1);
  CHECK(p.schedule.t0 == 1.0);
}
