// SPDX-License-Identifier: Apache-2.0
// Tests of `use sequencing` with the example ProMP libraries (runtime/): tic-tac-toe targets
// decide the primitives, unsatisfiable targets are explained, trajectories are continuous and
// pass their targets, runs are reproducible; the assembly grammar hands over four boards and
// four screws for the documented targets.
#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>

#include "helpers.hpp"
#include "runtime/builtins.hpp"

using namespace mpg;

namespace {

const std::string kDir = std::string(MPG_SOURCE_DIR) + "/examples/";
/// The documented continuity tolerance: the largest jump at a transition, joint units.
constexpr double kJumpTolerance = 1e-3;

std::unique_ptr<test::Compiled> tictactoe() {
  auto c = test::compile(test::read_example("examples/tictactoe/tictactoe.mpg"),
                         kDir + "tictactoe/tictactoe.promp.json");
  REQUIRE(c->exe);
  return c;
}

Eigen::VectorXd mean_at(const test::Compiled& c, const char* primitive, double z) {
  return promp::position_distribution(*c.library->find(primitive), z).mean;
}

runtime::Value targets(const std::vector<std::pair<std::string, Eigen::VectorXd>>& kv) {
  runtime::Value m = runtime::Value::make_map();
  for (const auto& [k, p] : kv) {
    runtime::Value& l = m.at_key(k);
    l.kind = runtime::Value::Kind::List;
    l.list.push_back(runtime::Value::make_point(p));
  }
  return m;
}

runtime::RunResult run(const test::Compiled& c, std::uint64_t seed, const runtime::Value& tg,
                       const Eigen::VectorXd& start) {
  runtime::RunOptions o;
  o.seed = seed;
  o.sources = &c.sources;
  o.params.resize(c.exe->param_names.size());
  o.params[static_cast<std::size_t>(c.exe->param_index("initial"))] =
      runtime::Value::make_point(start);
  o.params[static_cast<std::size_t>(c.exe->param_index("targets"))] = tg;
  return runtime::run(*c.exe, o);
}

/// Every target a terminal was conditioned on lies within 2 sigma of its trajectory (it was
/// conditioned on it, so the mean passes it within a few sigma_y).
void check_targets_passed(const test::Compiled& c, const runtime::TreeNode& tree) {
  for (const runtime::TreeNode* leaf : runtime::leaves(tree)) {
    const auto& info = c.exe->symbols[leaf->symbol];
    for (const runtime::Conditioning& cd : leaf->terminal.conditionings) {
      if (!cd.is_traversed()) continue;  // the targets and via points
      auto g = promp::position_distribution(runtime::current_promp(info, leaf->terminal), cd.phase);
      for (int d : info.dofs) {
        double sd = std::sqrt(g.cov(d, d));
        REQUIRE(std::abs(g.mean[d] - cd.point[d]) <= 2.0 * sd + 1e-9);
        REQUIRE(std::abs(g.mean[d] - cd.point[d]) <= 1e-4);
      }
    }
  }
}

/// Every primitive of the sequence, as conditioned, stays inside its library tube: at every
/// phase 0, 0.01, …, 1 its mean is within `n_std` sigma (Eq. 5) of the library primitive's mean
/// on the DOFs it drives. Conditioning bends the primitive, it does not throw it out. The
/// executed plan starts at the predecessor's velocity (often rest, where the demonstrations
/// were cut while moving, and where the predecessor's end velocity opposes the successor's
/// start velocity, home -> take_screw), which bends it further: up to 15.7 sigma measured on
/// these runs (take_screw, arm_7 at phase 0.31), so the callers allow 16 (docs/runtime.md).
void check_within_tube(const test::Compiled& c, const runtime::TreeNode& tree, double n_std) {
  for (const runtime::TreeNode* leaf : runtime::leaves(tree)) {
    const auto& info = c.exe->symbols[leaf->symbol];
    for (int k = 0; k <= 100; ++k) {
      double z = k / 100.0;
      auto lib = promp::position_distribution(*info.primitive, z);
      auto now = promp::position_distribution(runtime::current_promp(info, leaf->terminal), z);
      for (int d : info.dofs) {
        INFO(info.name << " at phase " << z << ", DOF " << d);
        const double sigmas = std::abs(now.mean[d] - lib.mean[d]) / std::sqrt(lib.cov(d, d));
        REQUIRE(sigmas <= n_std);
      }
    }
  }
}

}  // namespace

TEST_CASE("tic-tac-toe: the stone target decides pick_far or pick_near in 100 of 100 seeds") {
  auto c = tictactoe();
  Eigen::VectorXd home = mean_at(*c, "home", 1.0);
  struct Case {
    const char* stone;
    const char* other;
  };
  for (Case k : {Case{"pick_far", "pick_near"}, Case{"pick_near", "pick_far"}}) {
    for (const char* place : {"place_left", "place_right"}) {
      auto tg = targets({{"stone", mean_at(*c, k.stone, 1.0)}, {"field", mean_at(*c, place, 1.0)}});
      for (std::uint64_t seed = 0; seed < 100; ++seed) {
        auto r = run(*c, seed, tg, home);
        REQUIRE(r.ok);
        std::string seq = runtime::format_sequence(*c->exe, *r.tree);
        REQUIRE(seq == fmt::format("{} close {} open home", k.stone, place));
        for (double j : runtime::transition_jumps(*c->exe, *r.tree)) REQUIRE(j <= kJumpTolerance);
        check_targets_passed(*c, *r.tree);
        if (seed < 3) {  // same seed, same output
          auto again = run(*c, seed, tg, home);
          REQUIRE(runtime::run_json(*c->exe, again, seed, &c->sources) ==
                  runtime::run_json(*c->exe, r, seed, &c->sources));
        }
      }
    }
  }
}

TEST_CASE("tic-tac-toe: a field outside both place primitives is explained") {
  auto c = tictactoe();
  Eigen::VectorXd field = mean_at(*c, "place_left", 1.0);
  field[0] += 1.5;  // arm_1 far beyond both placing primitives
  auto tg = targets({{"stone", mean_at(*c, "pick_far", 1.0)}, {"field", field}});
  auto r = run(*c, 7, tg, mean_at(*c, "home", 1.0));
  REQUIRE_FALSE(r.ok);
  REQUIRE_FALSE(r.error);
  REQUIRE(r.explanation);
  std::string why = runtime::format_explanation(*c->exe, *r.explanation, &c->sources);
  CHECK_THAT(why, Catch::Contains("target 'field' is"));
  CHECK_THAT(why, Catch::Contains("σ outside place_left"));
  CHECK_THAT(why, Catch::Contains("σ outside place_right"));
  CHECK_THAT(why, Catch::Contains("target 'stone' is"));  // pick_near cannot reach the stone
  CHECK_THAT(why, Catch::Contains("sequencing.mpg:"));    // the position of the scheme's assert
}

TEST_CASE("tic-tac-toe: the trajectory is continuous and sampled as documented") {
  auto c = tictactoe();
  auto tg = targets(
      {{"stone", mean_at(*c, "pick_near", 1.0)}, {"field", mean_at(*c, "place_right", 1.0)}});
  auto r = run(*c, 3, tg, mean_at(*c, "home", 1.0));
  REQUIRE(r.ok);
  auto traj = runtime::build_trajectory(*c->exe, *r.tree, 0.01);
  REQUIRE(traj.jumps.size() == 4);
  double worst = 0;
  for (double j : traj.jumps) worst = std::max(worst, j);
  CHECK(worst <= kJumpTolerance);
  check_within_tube(*c, *r.tree, 16.0);
  // Consecutive samples never differ by more than the fastest primitive moves in 10 ms, plus
  // the tolerance: no jumps anywhere, not only at the transitions.
  for (Eigen::Index i = 1; i < traj.mean.rows(); ++i)
    REQUIRE((traj.mean.row(i) - traj.mean.row(i - 1)).cwiseAbs().maxCoeff() < 0.05);
  CHECK(traj.t.back() == Approx(traj.duration));
  std::string csv = runtime::trajectory_csv(*c->exe, *r.tree, traj);
  CHECK(csv.rfind("t,segment,primitive,arm_1,", 0) == 0);
}

namespace {

/// The documented assembly target set (also tests/golden/run/assembly.args): four boards in a
/// row, 0.02 rad apart in arm_1 around take_board's mean end, and four screws 0.015 rad apart
/// around take_screw's, all within about 1 sigma; hand entries 0 (the arm primitives do not
/// drive the hand).
runtime::Value assembly_targets() {
  runtime::Value m = runtime::Value::make_map();
  auto add = [&](const char* key, std::vector<double> q) {
    runtime::Value& l = m.at_key(key);
    l.kind = runtime::Value::Kind::List;
    l.list.push_back(runtime::Value::make_point(Eigen::Map<Eigen::VectorXd>(q.data(), 8)));
  };
  for (double a1 : {0.57, 0.59, 0.61, 0.63})
    add("board", {a1, 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0});
  for (double a1 : {0.98, 0.995, 1.01, 1.025})
    add("screw", {a1, 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0});
  return m;
}

std::unique_ptr<test::Compiled> assembly() {
  auto c = test::compile(test::read_example("examples/assembly/assembly.mpg"),
                         kDir + "assembly/assembly.promp.json");
  REQUIRE(c->exe);
  return c;
}

}  // namespace

TEST_CASE("assembly: four board and four screw turns, continuous, through every target") {
  auto c = assembly();
  Eigen::VectorXd home = mean_at(*c, "home", 1.0);
  auto tg = assembly_targets();
  std::set<std::string> orders;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    auto r = run(*c, seed, tg, home);
    INFO("seed " << seed);
    REQUIRE_FALSE(r.error);
    REQUIRE(r.ok);
    auto seq = runtime::leaves(*r.tree);
    REQUIRE(seq.size() == 40);
    std::string order;
    std::map<std::string, int> taken;
    for (std::size_t k = 0; k < seq.size(); k += 5) {  // one turn: take, close, give, open, home
      std::string take = c->exe->symbols[seq[k]->symbol].name;
      REQUIRE((take == "take_board" || take == "take_screw"));
      std::string what = take.substr(5);
      for (std::size_t i = 1; i < 5; ++i) {
        const char* expect[] = {"", "close_", "give_", "open_", "home"};
        std::string name = i == 4 ? "home" : expect[i] + what;
        REQUIRE(c->exe->symbols[seq[k + i]->symbol].name == name);
      }
      // The k-th take of a kind traverses the k-th target of that kind.
      const auto& cds = seq[k]->terminal.conditionings;
      auto hit = std::find_if(cds.begin(), cds.end(),
                              [&](const runtime::Conditioning& cd) { return cd.label == what; });
      REQUIRE(hit != cds.end());
      const auto& expected = tg.find(what)->list[static_cast<std::size_t>(taken[what]++)].point;
      REQUIRE((hit->point - expected).cwiseAbs().maxCoeff() == 0.0);
      order += what[0];
    }
    CHECK(taken["board"] == 4);
    CHECK(taken["screw"] == 4);
    orders.insert(order);
    for (double j : runtime::transition_jumps(*c->exe, *r.tree)) REQUIRE(j <= kJumpTolerance);
    check_targets_passed(*c, *r.tree);
    check_within_tube(*c, *r.tree, 16.0);
    // Pinning the start keeps the goal: every home ends at home's mean end, the start pose.
    for (const runtime::TreeNode* leaf : seq)
      if (c->exe->symbols[leaf->symbol].name == "home")
        REQUIRE((runtime::terminal_endpoint(c->exe->symbols[leaf->symbol], leaf->terminal) - home)
                    .head(7)
                    .cwiseAbs()
                    .maxCoeff() < 1e-6);
    if (seed < 3) {  // same seed, same output
      auto again = run(*c, seed, tg, home);
      REQUIRE(runtime::run_json(*c->exe, again, seed, &c->sources) ==
              runtime::run_json(*c->exe, r, seed, &c->sources));
    }
  }
  // The three orders of Table 4: BB first (ASSEMBLE_BB) and the two ASSEMBLE_SB alternatives.
  CHECK(orders == std::set<std::string>{"bbsbsbss", "sbsbsbsb", "bsbsbsbs"});
}

TEST_CASE("tic-tac-toe: a via point at a primitive's start does not pull the start away") {
  auto c = tictactoe();
  auto tg =
      targets({{"stone", mean_at(*c, "pick_far", 1.0)}, {"field", mean_at(*c, "place_left", 1.0)}});
  Eigen::VectorXd home = mean_at(*c, "home", 1.0);
  runtime::RunOptions o;
  o.sources = &c->sources;
  o.params.resize(c->exe->param_names.size());
  o.params[static_cast<std::size_t>(c->exe->param_index("initial"))] =
      runtime::Value::make_point(home);
  o.params[static_cast<std::size_t>(c->exe->param_index("targets"))] = tg;
  // pick_far's start mean: within 2 sigma of pick_far at phase 0, but not the transition point.
  o.params[static_cast<std::size_t>(c->exe->param_index("viapoints"))] =
      runtime::Value::make_list({runtime::Value::make_point(mean_at(*c, "pick_far", 0.0))});
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.ok);
  auto seq = runtime::leaves(*r.tree);
  const auto& first = seq.front()->terminal;
  auto via = std::find_if(first.conditionings.begin(), first.conditionings.end(),
                          [](const runtime::Conditioning& cd) { return cd.label == "viapoints"; });
  REQUIRE(via != first.conditionings.end());
  CHECK(via->phase > 0.0);  // phase 0 is the transition's
  auto start = promp::position_distribution(
      runtime::current_promp(c->exe->symbols[seq.front()->symbol], first), 0.0);
  CHECK((start.mean - home).head(7).cwiseAbs().maxCoeff() <= kJumpTolerance);
  for (double j : runtime::transition_jumps(*c->exe, *r.tree)) REQUIRE(j <= kJumpTolerance);
}

TEST_CASE("assembly: without the goal kept, starts drift out of reach, and it says so") {
  auto c = assembly();
  runtime::RunOptions o;
  o.sources = &c->sources;
  o.promp.pin_end = false;  // --free-end: the end follows the pinned start through Sigma_w
  o.params.resize(c->exe->param_names.size());
  o.params[static_cast<std::size_t>(c->exe->param_index("initial"))] =
      runtime::Value::make_point(mean_at(*c, "home", 1.0));
  o.params[static_cast<std::size_t>(c->exe->param_index("targets"))] = assembly_targets();
  auto r = runtime::run(*c->exe, o);
  REQUIRE_FALSE(r.error);
  REQUIRE_FALSE(r.ok);
  REQUIRE(r.explanation);
  CHECK_THAT(runtime::format_explanation(*c->exe, *r.explanation, &c->sources),
             Catch::Contains("σ from the start of"));
}

TEST_CASE("assembly: missing screw targets are explained before any search") {
  // The assembly grammar has exactly four screw turns (take_screw has keyword 'screw'), and
  // it makes targets a contract (use sequencing, empty_all in the start block).
  auto c = assembly();
  REQUIRE_FALSE(c->exe->target_bounds.keys.empty());
  auto tg = assembly_targets();
  tg.at_key("screw").list.pop_back();  // only three screws for four screw turns
  auto r = run(*c, 0, tg, mean_at(*c, "home", 1.0));
  REQUIRE_FALSE(r.error);
  REQUIRE_FALSE(r.ok);
  REQUIRE(r.explanation);
  CHECK(r.explanation->before_search);
  CHECK(r.expanded == 0);
  CHECK(runtime::unsatisfiable_message(*c->exe, r.explanation.get(), &c->sources) ==
        "no sequence satisfies the targets: 3 'screw' targets given, but every sequence of the "
        "grammar hands over at least 4 (it has at least 4 terminals with keyword 'screw')\n");
  runtime::Value boards_only = runtime::Value::make_map();
  boards_only.at_key("board") = *assembly_targets().find("board");
  auto none = run(*c, 0, boards_only, mean_at(*c, "home", 1.0));
  REQUIRE_FALSE(none.ok);
  REQUIRE(none.explanation);
  CHECK(none.explanation->before_search);
  CHECK(runtime::unsatisfiable_message(*c->exe, none.explanation.get(), &c->sources) ==
        "no sequence satisfies the targets: no 'screw' target given, but every sequence of the "
        "grammar has at least 4 terminals with keyword 'screw', each of which takes one\n");
}

TEST_CASE("tic-tac-toe: runs in parallel give what sequential runs give") {
  auto c = tictactoe();
  auto tg =
      targets({{"stone", mean_at(*c, "pick_far", 1.0)}, {"field", mean_at(*c, "place_left", 1.0)}});
  Eigen::VectorXd home = mean_at(*c, "home", 1.0);
  std::vector<std::string> seq(64), par(64);
  for (std::size_t i = 0; i < seq.size(); ++i)
    seq[i] = runtime::run_json(*c->exe, run(*c, i, tg, home), i, &c->sources);
  tbb::parallel_for(std::size_t{0}, par.size(), [&](std::size_t i) {
    par[i] = runtime::run_json(*c->exe, run(*c, i, tg, home), i, &c->sources);
  });
  CHECK(seq == par);
}

TEST_CASE("the evaluation log records asserts with positions and outcomes") {
  auto c = tictactoe();
  Eigen::VectorXd field = mean_at(*c, "place_left", 1.0);
  auto tg = targets({{"stone", mean_at(*c, "pick_near", 1.0)}, {"field", field}});
  std::string log;
  runtime::RunOptions o;
  o.sources = &c->sources;
  o.log = &log;
  o.best = true;  // pick_far (0.6) is tried before pick_near (0.4)
  o.params.resize(c->exe->param_names.size());
  o.params[static_cast<std::size_t>(c->exe->param_index("initial"))] =
      runtime::Value::make_point(mean_at(*c, "home", 1.0));
  o.params[static_cast<std::size_t>(c->exe->param_index("targets"))] = tg;
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.ok);
  CHECK_THAT(log, Catch::Contains(R"("event":"assert")"));
  CHECK_THAT(log, Catch::Contains(R"("outcome":false)"));  // pick_far cannot reach the stone
  CHECK_THAT(log, Catch::Contains(R"("at":"<stdlib>/sequencing.mpg:42:5")"));
  CHECK_THAT(log, Catch::Contains(R"("event":"producible")"));
}
