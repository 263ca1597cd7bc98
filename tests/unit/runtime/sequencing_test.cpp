// Tests of `use sequencing` with the example ProMP libraries (runtime/): tic-tac-toe targets
// decide the primitives, unsatisfiable targets are explained, trajectories are continuous and
// pass their targets, runs are reproducible; the assembly grammar runs.
#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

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

runtime::Value targets(std::vector<std::pair<std::string, Eigen::VectorXd>> kv) {
  runtime::Value m = runtime::Value::make_map();
  for (auto& [k, p] : kv) {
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
  o.params[static_cast<std::size_t>(c.exe->param_index("initial"))] = runtime::Value::make_point(start);
  o.params[static_cast<std::size_t>(c.exe->param_index("targets"))] = tg;
  return runtime::run(*c.exe, o);
}

/// Every target a terminal was conditioned on lies within 2 sigma of its trajectory (it was
/// conditioned on it, so the mean passes it within a few sigma_y).
void check_targets_passed(const test::Compiled& c, const runtime::TreeNode& tree) {
  for (const runtime::TreeNode* leaf : runtime::leaves(tree)) {
    const auto& info = c.exe->symbols[leaf->symbol];
    for (const runtime::Conditioning& cd : leaf->terminal.conditionings) {
      if (cd.label == "transition") continue;
      auto g = promp::position_distribution(runtime::current_promp(info, leaf->terminal), cd.phase);
      for (int d : info.dofs) {
        double sd = std::sqrt(g.cov(d, d));
        REQUIRE(std::abs(g.mean[d] - cd.point[d]) <= 2.0 * sd + 1e-9);
        REQUIRE(std::abs(g.mean[d] - cd.point[d]) <= 1e-4);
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
  CHECK_THAT(why, Catch::Contains("sequencing.mpg:"));  // the position of the scheme's assert
}

TEST_CASE("tic-tac-toe: the trajectory is continuous and sampled as documented") {
  auto c = tictactoe();
  auto tg = targets({{"stone", mean_at(*c, "pick_near", 1.0)},
                     {"field", mean_at(*c, "place_right", 1.0)}});
  auto r = run(*c, 3, tg, mean_at(*c, "home", 1.0));
  REQUIRE(r.ok);
  auto traj = runtime::build_trajectory(*c->exe, *r.tree, 0.01);
  REQUIRE(traj.jumps.size() == 4);
  double worst = 0;
  for (double j : traj.jumps) worst = std::max(worst, j);
  CHECK(worst <= kJumpTolerance);
  // Consecutive samples never differ by more than the fastest primitive moves in 10 ms, plus
  // the tolerance: no jumps anywhere, not only at the transitions.
  for (Eigen::Index i = 1; i < traj.mean.rows(); ++i)
    REQUIRE((traj.mean.row(i) - traj.mean.row(i - 1)).cwiseAbs().maxCoeff() < 0.05);
  CHECK(traj.t.back() == Approx(traj.duration));
  std::string csv = runtime::trajectory_csv(*c->exe, *r.tree, traj);
  CHECK(csv.rfind("t,segment,primitive,arm_1,", 0) == 0);
}

TEST_CASE("assembly: the grammar runs; where it stops, it says why") {
  auto c = test::compile(test::read_example("examples/assembly/assembly.mpg"),
                         kDir + "assembly/assembly.promp.json");
  REQUIRE(c->exe);
  Eigen::VectorXd home = promp::position_distribution(*c->library->find("home"), 1.0).mean;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    auto r = run(*c, seed, runtime::Value::make_map(), home);
    REQUIRE_FALSE(r.error);
    if (r.ok) {
      for (double j : runtime::transition_jumps(*c->exe, *r.tree)) REQUIRE(j <= kJumpTolerance);
    } else {
      // With every start pinned to the previous end, the example data drift out of the 2 sigma
      // start region of a later primitive; the explanation names it.
      REQUIRE(r.explanation);
      CHECK_THAT(runtime::format_explanation(*c->exe, *r.explanation, &c->sources),
                 Catch::Contains("σ from the start of"));
    }
  }
}

TEST_CASE("tic-tac-toe: runs in parallel give what sequential runs give") {
  auto c = tictactoe();
  auto tg = targets({{"stone", mean_at(*c, "pick_far", 1.0)}, {"field", mean_at(*c, "place_left", 1.0)}});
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
  auto tg = targets({{"stone", mean_at(*c, "pick_far", 1.0)}, {"field", field}});
  std::string log;
  runtime::RunOptions o;
  o.sources = &c->sources;
  o.log = &log;
  o.params.resize(c->exe->param_names.size());
  o.params[static_cast<std::size_t>(c->exe->param_index("initial"))] =
      runtime::Value::make_point(mean_at(*c, "home", 1.0));
  o.params[static_cast<std::size_t>(c->exe->param_index("targets"))] = tg;
  auto r = runtime::run(*c->exe, o);
  REQUIRE(r.ok);
  CHECK_THAT(log, Catch::Contains(R"("event":"assert")"));
  CHECK_THAT(log, Catch::Contains(R"("outcome":false)"));  // pick_near cannot reach the stone
  CHECK_THAT(log, Catch::Contains(R"("at":"<stdlib>/sequencing.mpg:36:5")"));
  CHECK_THAT(log, Catch::Contains(R"("event":"producible")"));
}
