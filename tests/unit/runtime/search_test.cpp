// SPDX-License-Identifier: Apache-2.0
// Tests of the derivation search (runtime/search.cpp): right, left, nested and mutual recursion
// bound by targets, an unbounded repetition, the coffee shape, the distribution of the first
// satisfying derivation against its closed form (chi-square), --best against an exhaustive
// enumeration of random small grammars, and budgets told apart from unsatisfiability.
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>

#include "helpers.hpp"

using namespace mpg;

namespace {

/// The assembly example's library, relative to the source tree.
std::string assembly_library() {
  return std::string(MPG_SOURCE_DIR) + "/examples/assembly/assembly.promp.json";
}

/// A grammar of board and screw turns whose repetition is written as `rules`.
std::string turns_grammar(const std::string& rules) {
  return R"(grammar turns
use sequencing
terminal take_board { keywords = ["board"] }
terminal take_screw { keywords = ["screw"] }
terminal give_board, close_board, open_board
terminal give_screw, close_screw, open_screw
terminal home
start START
START -> TURNS (1.0)
TURN -> take_board close_board give_board open_board home (0.5)
      | take_screw close_screw give_screw open_screw home (0.5)
)" + rules;
}

/// Targets for k turns, boards and screws alternating (board first), as in the tutorial.
runtime::Value turn_targets(int k) {
  const double boards[] = {0.57, 0.59, 0.61, 0.63};
  const double screws[] = {0.98, 0.995, 1.01, 1.025};
  runtime::Value m = runtime::Value::make_map();
  for (int i = 0; i < k; ++i) {
    Eigen::VectorXd p(8);
    if (i % 2 == 0)
      p << boards[i / 2 % 4], 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0;
    else
      p << screws[i / 2 % 4], 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0;
    runtime::Value& l = m.at_key(i % 2 == 0 ? "board" : "screw");
    l.kind = runtime::Value::Kind::List;
    l.list.push_back(runtime::Value::make_point(p));
  }
  return m;
}

runtime::RunResult run_turns(const test::Compiled& c, int k, std::uint64_t seed, bool best) {
  runtime::RunOptions o;
  o.seed = seed;
  o.best = best;
  o.sources = &c.sources;
  o.params.resize(c.exe->param_names.size());
  o.params[static_cast<std::size_t>(c.exe->param_index("initial"))] =
      runtime::Value::make_point(promp::position_distribution(*c.library->find("home"), 1.0).mean);
  o.params[static_cast<std::size_t>(c.exe->param_index("targets"))] = turn_targets(k);
  return runtime::run(*c.exe, o);
}

std::vector<std::string> words(const test::Compiled& c, const runtime::TreeNode& tree) {
  std::vector<std::string> out;
  for (const runtime::TreeNode* n : runtime::leaves(tree))
    out.push_back(c.exe->symbols[n->symbol].name);
  return out;
}

/// ln of the probability of a tree: the sum of ln rho of its productions.
double tree_log_probability(const runtime::Executable& exe, const runtime::TreeNode& tree) {
  double lp = 0.0;
  std::vector<const runtime::TreeNode*> stack{&tree};
  while (!stack.empty()) {
    const runtime::TreeNode* n = stack.back();
    stack.pop_back();
    if (n->code < 0) continue;
    lp += std::log(exe.codes[static_cast<std::size_t>(n->code)].probability);
    for (const auto& ch : n->children) stack.push_back(ch.get());
  }
  return lp;
}

}  // namespace

TEST_CASE("recursion bound by targets: right, left, nested and mutual, 1 to 8 targets") {
  const std::map<std::string, std::string> forms = {
      {"right", "TURNS -> TURN TURNS (0.8) | TURN (0.2)\n"},
      {"left", "TURNS -> TURNS TURN (0.8) | TURN (0.2)\n"},
      {"nested", "TURNS -> ROW TURNS (0.5) | ROW (0.5)\nROW -> TURN ROW (0.6) | TURN (0.4)\n"},
      {"mutual", "TURNS -> TURN MORE (0.8) | TURN (0.2)\nMORE -> TURN TURNS (0.5) | TURN (0.5)\n"},
  };
  for (const auto& [form, rules] : forms) {
    auto c = test::compile(turns_grammar(rules), assembly_library());
    INFO(form << ": " << c->errors);
    REQUIRE(c->exe);
    CHECK(c->errors.find("endless recursion") == std::string::npos);
    for (int k = 1; k <= 8; ++k) {
      for (bool best : {false, true}) {
        INFO("k = " << k << (best ? ", --best" : ""));
        auto r = run_turns(*c, k, static_cast<std::uint64_t>(k), best);
        REQUIRE(r.ok);
        const std::vector<std::string> w = words(*c, *r.tree);
        // k turns of five primitives each; ceil(k/2) boards and floor(k/2) screws, each turn
        // handing over what it took.
        REQUIRE(w.size() == static_cast<std::size_t>(5 * k));
        int boards = 0, screws = 0;
        for (std::size_t t = 0; t < w.size(); t += 5) {
          const std::string kind = w[t] == "take_board" ? "board" : "screw";
          (kind == "board" ? boards : screws) += 1;
          CHECK(w[t + 1] == "close_" + kind);
          CHECK(w[t + 2] == "give_" + kind);
          CHECK(w[t + 3] == "open_" + kind);
          CHECK(w[t + 4] == "home");
        }
        CHECK(boards == (k + 1) / 2);
        CHECK(screws == k / 2);
      }
    }
  }
}

TEST_CASE("too few targets for the shortest sequence: unsatisfiable, with the count as a note") {
  // START -> TURN TURNS: every sequence has at least two turns, each taking one target.
  std::string text = turns_grammar("TURNS -> TURN TURNS (0.5) | TURN (0.5)\n");
  text.replace(text.find("START -> TURNS"), 14, "START -> TURN TURNS");
  auto c = test::compile(text, assembly_library());
  REQUIRE(c->exe);
  auto r = run_turns(*c, 1, 0, false);
  REQUIRE_FALSE(r.ok);
  REQUIRE_FALSE(r.error);
  REQUIRE(r.explanation);
  const std::string why = runtime::format_explanation(*c->exe, *r.explanation, &c->sources);
  CHECK_THAT(why, Catch::Contains("1 target given, but every sequence of the grammar has at "
                                  "least 2 terminals with keywords"));
  CHECK(run_turns(*c, 2, 0, false).ok);
}

TEST_CASE("an unbounded repetition samples its geometric law, and an assert conditions it") {
  // SUGARS -> add_sugar SUGARS (0.6) | add_sugar (0.4): n sugars with probability 0.6^(n-1) 0.4.
  // With `assert SUGARS.n <= 3` the law is conditioned on n <= 3: weights 0.4, 0.24, 0.144.
  for (bool bounded : {false, true}) {
    auto c = test::compile(fmt::format(R"(grammar coffee
terminal add_sugar, serve
attributes SUGARS {{
  synthesized n: int
}}
start START
START -> SUGARS serve (1.0) {{
  assert {}
}}
SUGARS -> add_sugar SUGARS (0.6) {{
  SUGARS[1].n = SUGARS[2].n + 1
}} | add_sugar (0.4) {{
  SUGARS.n = 1
}}
)",
                                       bounded ? "SUGARS.n <= 3" : "true"));
    REQUIRE(c->exe);
    CHECK(c->errors.empty());
    constexpr int kRuns = 4000;
    std::vector<double> expected = {0.4, 0.24, 0.144, 0.0864};  // n = 1, 2, 3, 4
    expected.push_back(1.0 - 0.4 - 0.24 - 0.144 - 0.0864);      // n >= 5
    if (bounded) expected = {0.4 / 0.784, 0.24 / 0.784, 0.144 / 0.784, 0.0, 0.0};
    std::vector<int> count(5, 0);
    for (int seed = 0; seed < kRuns; ++seed) {
      runtime::RunOptions o;
      o.seed = static_cast<std::uint64_t>(seed);
      auto r = runtime::run(*c->exe, o);
      REQUIRE(r.ok);
      const std::size_t n = runtime::leaves(*r.tree).size() - 1;  // without `serve`
      if (bounded) REQUIRE(n <= 3);
      count[std::min<std::size_t>(n, 5) - 1] += 1;
    }
    double chi2 = 0.0;
    int cells = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      if (expected[i] == 0.0) continue;
      const double e = expected[i] * kRuns;
      chi2 += (count[i] - e) * (count[i] - e) / e;
      ++cells;
    }
    INFO("chi2 = " << chi2 << " over " << cells << " cells");
    CHECK(chi2 < (cells == 5 ? 18.47 : 13.82));  // the 0.999 quantiles for 4 and 2 dof
  }
}

TEST_CASE("the first satisfying derivation is drawn in proportion to its probability") {
  // S -> x {n = 1} (0.5) | y S {n + 1} (0.3) | z {n = 5} (0.2), and START asserts n != 1, which
  // rules out the derivation `x` (probability 0.5) only. The others keep their weights, divided
  // by 0.5: z 0.4, y x 0.3, y z 0.12, anything longer 0.18. Inverting the weights of the
  // order (ln(u) * p for ln(u) / p, or ranking by the least probable) fails this.
  auto c = test::compile(R"(grammar w
terminal x, y, z
attributes S {
  synthesized n: int
}
start START
START -> S (1.0) {
  assert S.n != 1
}
S -> x (0.5) {
  S.n = 1
} | y S (0.3) {
  S[1].n = S[2].n + 1
} | z (0.2) {
  S.n = 5
}
)");
  REQUIRE(c->exe);
  constexpr int kRuns = 4000;
  std::map<std::string, int> count;
  for (int seed = 0; seed < kRuns; ++seed) {
    runtime::RunOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    auto r = runtime::run(*c->exe, o);
    REQUIRE(r.ok);
    std::string s = runtime::format_sequence(*c->exe, *r.tree);
    REQUIRE(s != "x");
    count[s == "z" || s == "y x" || s == "y z" ? s : "longer"] += 1;
  }
  const std::map<std::string, double> expected = {
      {"z", 0.4}, {"y x", 0.3}, {"y z", 0.12}, {"longer", 0.18}};
  double chi2 = 0.0;
  for (const auto& [s, p] : expected) chi2 += std::pow(count[s] - p * kRuns, 2) / (p * kRuns);
  INFO("chi2 = " << chi2);
  CHECK(chi2 < 16.27);  // the 0.999 quantile for 3 dof
  // --best: the most probable satisfying derivation, z (0.2), for every seed.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    runtime::RunOptions o;
    o.seed = seed;
    o.best = true;
    auto r = runtime::run(*c->exe, o);
    REQUIRE(r.ok);
    CHECK(runtime::format_sequence(*c->exe, *r.tree) == "z");
    CHECK(r.log_probability == Approx(std::log(0.2)));
  }
}

TEST_CASE("the coffee shape: a choice, an optional run and 0 to 5 sugars inside a sequence") {
  auto c = test::compile(R"(grammar coffee
terminal espresso, lungo, grasp_milk, pour_milk, return_milk, add_sugar, stir, serve, home
attributes START {
  inherited want: int
}
attributes SUGARS {
  synthesized n: int
}
start START(sugars: int = 0) {
  START.want = sugars
}
START -> BREW MILK SUGARS stir serve home (0.3) {
           assert SUGARS.n == START.want
         }
       | BREW SUGARS stir serve home (0.3) {
           assert SUGARS.n == START.want
         }
       | BREW MILK stir serve home (0.2) {
           assert START.want == 0
         }
       | BREW stir serve home (0.2) {
           assert START.want == 0
         }
BREW -> espresso (0.5) | lungo (0.5)
MILK -> grasp_milk pour_milk return_milk (1.0)
SUGARS -> add_sugar SUGARS (0.5) {
            SUGARS[1].n = SUGARS[2].n + 1
          }
        | add_sugar (0.5) {
            SUGARS.n = 1
          }
)");
  REQUIRE(c->exe);
  for (int want = 0; want <= 5; ++want) {
    int milk = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      runtime::RunOptions o;
      o.seed = seed;
      o.params = {runtime::Value::make_int(want)};
      auto r = runtime::run(*c->exe, o);
      REQUIRE(r.ok);
      std::vector<std::string> w = words(*c, *r.tree);
      // brew, then grasp pour return or nothing, then exactly `want` sugars, then the end.
      REQUIRE((w[0] == "espresso" || w[0] == "lungo"));
      std::size_t i = 1;
      if (w[i] == "grasp_milk") {
        REQUIRE((w[i + 1] == "pour_milk" && w[i + 2] == "return_milk"));
        i += 3;
        ++milk;
      }
      int sugars = 0;
      while (w[i] == "add_sugar") ++sugars, ++i;
      CHECK(sugars == want);
      REQUIRE(w.size() == i + 3);
      CHECK((w[i] == "stir" && w[i + 1] == "serve" && w[i + 2] == "home"));
    }
    // With or without milk have equal weight for every count (0.3 vs 0.3, 0.2 vs 0.2): about
    // half of 200 runs, sd 7.
    CHECK(milk > 60);
    CHECK(milk < 140);
  }
}

namespace {

/// A random grammar over N0..N2 and terminals a, b whose START asserts that the derivation has
/// `want` a's (a synthesized count), from the 64-bit random source `rng`.
struct RandomGrammar {
  std::string text;
  // For the enumeration: per non-terminal, its productions (probability, right-hand side).
  std::vector<std::vector<std::pair<double, std::vector<int>>>> rules;  // symbols: 0-2 N, 3 a, 4 b
  int want = 0;
};

RandomGrammar random_grammar(std::mt19937_64& rng) {
  RandomGrammar g;
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  g.want = pick(4);
  const char* names[] = {"N0", "N1", "N2", "a", "b"};
  std::string rules_text;
  g.rules.resize(3);
  for (int nt = 0; nt < 3; ++nt) {
    const int n = 1 + pick(3);
    std::vector<double> w(static_cast<std::size_t>(n));
    for (double& x : w) x = 1.0 + pick(9);
    double total = 0;
    for (double x : w) total += x;
    std::string alts;
    for (int p = 0; p < n; ++p) {
      std::vector<int> rhs;
      auto& prods = g.rules[static_cast<std::size_t>(nt)];
      do {  // a new right-hand side (duplicate alternatives are an error)
        rhs.clear();
        const int len = 1 + pick(2);
        for (int k = 0; k < len; ++k) rhs.push_back(p == 0 ? 3 + pick(2) : pick(5));  // p 0 ends
      } while (
          std::any_of(prods.begin(), prods.end(), [&](const auto& q) { return q.second == rhs; }));
      // Exactly representable probabilities: weights over `total`, printed in full.
      const double prob = w[static_cast<std::size_t>(p)] / total;
      prods.push_back({prob, rhs});
      // Occurrence names: a symbol that occurs more than once (the left-hand side counts) is
      // numbered, the left-hand side first.
      std::map<int, int> uses{{nt, 1}};
      for (int s : rhs) uses[s] += 1;
      std::map<int, int> seen{{nt, 1}};
      std::string body = fmt::format("{} =", uses[nt] > 1 ? fmt::format("{}[1].na", names[nt])
                                                          : fmt::format("{}.na", names[nt]));
      std::string rhs_text;
      int as = 0;
      for (int s : rhs) {
        rhs_text += std::string(" ") + names[s];
        if (s == 3) ++as;
        if (s >= 3) continue;
        const int k = ++seen[s];
        body += uses[s] > 1 ? fmt::format(" {}[{}].na +", names[s], k)
                            : fmt::format(" {}.na +", names[s]);
      }
      body += fmt::format(" {}", as);
      alts += fmt::format("{}{} ({:.17g}) {{\n  {}\n}}", p ? " | " : "", rhs_text.substr(1), prob,
                          body);
    }
    rules_text += fmt::format("{} -> {}\n", names[nt], alts);
  }
  g.text = fmt::format(R"(grammar random
terminal a, b
attributes N0, N1, N2 {{
  synthesized na: int
}}
start START
START -> N0 (1.0) {{
  assert N0.na == {}
}}
{})",
                       g.want, rules_text);
  return g;
}

/// Exhaustive enumeration by depth: for symbol `s` whose production runs at depth `d`, the
/// largest ln p of its derivations by number of a's (at most `cap`), none deeper than `max`.
std::map<int, double> best_by_count(const RandomGrammar& g, int s, int d, int max, int cap) {
  std::map<int, double> out;
  if (d > max) return out;
  for (const auto& [prob, rhs] : g.rules[static_cast<std::size_t>(s)]) {
    std::map<int, double> acc{{0, std::log(prob)}};
    for (int x : rhs) {
      std::map<int, double> part = x >= 3 ? std::map<int, double>{{x == 3 ? 1 : 0, 0.0}}
                                          : best_by_count(g, x, d + 1, max, cap);
      std::map<int, double> next;
      for (const auto& [na, lp] : acc)
        for (const auto& [nb, lq] : part)
          if (na + nb <= cap) {
            auto it = next.find(na + nb);
            if (it == next.end() || it->second < lp + lq) next[na + nb] = lp + lq;
          }
      acc = std::move(next);
    }
    for (const auto& [na, lp] : acc)
      if (!out.count(na) || out[na] < lp) out[na] = lp;
  }
  return out;
}

}  // namespace

TEST_CASE("best mode equals the most probable satisfying derivation of an exhaustive enumeration") {
  std::mt19937_64 rng(20261224);
  int decided = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomGrammar g = random_grammar(rng);
    auto c = test::compile(g.text);
    INFO(g.text << c->errors);
    REQUIRE(c->exe);
    constexpr int kMaxDepth = 5;
    // START's production runs at depth 1 and N0's at depth 2.
    const std::map<int, double> best = best_by_count(g, 0, 2, kMaxDepth, g.want);
    runtime::RunOptions o;
    o.best = true;
    o.seed = static_cast<std::uint64_t>(trial);
    o.limits.max_depth = kMaxDepth;
    o.limits.max_steps = 2'000'000;
    auto r = runtime::run(*c->exe, o);
    if (r.error && r.error->message.find("step budget") != std::string::npos) continue;
    ++decided;
    if (!best.count(g.want)) {
      CHECK_FALSE(r.ok);
      continue;
    }
    REQUIRE(r.ok);
    CHECK(r.log_probability == Approx(best.at(g.want)).margin(1e-9));
    CHECK(tree_log_probability(*c->exe, *r.tree) == Approx(best.at(g.want)).margin(1e-9));
    std::vector<std::string> w = words(*c, *r.tree);
    CHECK(std::count(w.begin(), w.end(), "a") == g.want);
  }
  CHECK(decided >= 50);
}

TEST_CASE("unsatisfiable is told apart from an exhausted budget") {
  // A finite space where nothing satisfies the assert: exit 3's case, with an explanation.
  auto finite = test::compile(R"(grammar f
terminal x, y
attributes S {
  synthesized n: int
}
start START
START -> S (1.0) {
  assert S.n == 3
}
S -> x (0.5) {
  S.n = 1
} | y (0.5) {
  S.n = 2
}
)");
  REQUIRE(finite->exe);
  auto r = runtime::run(*finite->exe, {});
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.error);
  CHECK(r.explanation);
  // S -> S S | x with an assert no derivation meets: the space is infinite. The depth budget
  // cuts it (an error, not a proof), and a small open budget stops the wide frontier first.
  auto infinite = test::compile(R"(grammar i
terminal x
attributes S {
  synthesized n: int
}
start START
START -> S (1.0) {
  assert S.n < 0
}
S -> S S (0.4) {
  S[1].n = S[2].n + S[3].n
} | x (0.6) {
  S.n = 1
}
)");
  REQUIRE(infinite->exe);
  runtime::RunOptions o;
  o.limits.max_depth = 6;
  r = runtime::run(*infinite->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("within the depth budget of 6"));
  o.limits.max_depth = 200;
  o.limits.max_open = 1000;
  r = runtime::run(*infinite->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message, Catch::Contains("budget of 1000 open partial derivations"));
}

TEST_CASE("a value error fails its alternative, unless the run is strict") {
  // x indexes 7 of 3 elements; y computes `y_value`.
  auto grammar = [](const char* y_value) {
    return test::compile(fmt::format(R"(grammar e
terminal x, y
attributes S {{
  inherited xs: list<int> = [1, 2, 3]
  synthesized v: int
}}
start START
START -> S (1.0)
S -> x (0.9) {{
  S.v = S.xs[7]
}} | y (0.1) {{
  S.v = {}
}}
)",
                                     y_value));
  };
  auto c = grammar("S.xs[0] % (S.xs[0] - 1)");
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.sources = &c->sources;
  // y: 1 % 0. Both fail as alternatives: no derivation, and the explanation names both errors.
  auto r = runtime::run(*c->exe, o);
  REQUIRE_FALSE(r.ok);
  REQUIRE_FALSE(r.error);
  REQUIRE(r.explanation);
  const std::string why = runtime::format_explanation(*c->exe, *r.explanation, &c->sources);
  CHECK_THAT(why, Catch::Contains("index 7 out of range (size 3)"));
  CHECK_THAT(why, Catch::Contains("modulo by zero"));
  o.strict = true;
  r = runtime::run(*c->exe, o);
  REQUIRE(r.error);
  CHECK_THAT(r.error->message,
             Catch::Contains("out of range") || Catch::Contains("modulo by zero"));
  // With y well defined (3 % 2), x's error only drops x: every seed gives y.
  auto ok = grammar("S.xs[2] % S.xs[1]");
  REQUIRE(ok->exe);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    runtime::RunOptions so;
    so.seed = seed;
    auto s = runtime::run(*ok->exe, so);
    REQUIRE(s.ok);
    CHECK(runtime::format_sequence(*ok->exe, *s.tree) == "y");
  }
}

TEST_CASE("a proven unsatisfiable left recursion stays exit 3 when its explanation hits a budget") {
  // `home` would need an 'h' target: none is given, so every derivation fails, which the target
  // bounds prove at once; the explanation evaluates R -> R close without them and hits the depth
  // budget, which becomes a note, not the run's error.
  auto c = test::compile(R"(grammar left
use sequencing
terminal close { keywords = ["c"] }
terminal home { keywords = ["h"] }
start START
START -> R (1.0)
R -> R close (0.5) | home (0.5)
)",
                         std::string(MPG_SOURCE_DIR) + "/examples/tictactoe/tictactoe.promp.json");
  REQUIRE(c->exe);
  runtime::RunOptions o;
  o.sources = &c->sources;
  o.params.resize(c->exe->param_names.size());
  const auto end_of = [&](const char* p) {
    return runtime::Value::make_point(promp::position_distribution(*c->library->find(p), 1.0).mean);
  };
  o.params[static_cast<std::size_t>(c->exe->param_index("initial"))] = end_of("home");
  runtime::Value tg = runtime::Value::make_map();
  tg.at_key("c") = runtime::Value::make_list({end_of("close")});
  // An 'h' target where home never ends: the counts leave the search something to try.
  tg.at_key("h") = runtime::Value::make_list({end_of("close")});
  o.params[static_cast<std::size_t>(c->exe->param_index("targets"))] = tg;
  auto r = runtime::run(*c->exe, o);
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.error);
  REQUIRE(r.explanation);
  CHECK_THAT(runtime::format_explanation(*c->exe, *r.explanation, &c->sources),
             Catch::Contains("stopped early: recursion depth budget of 200 exceeded"));
}
