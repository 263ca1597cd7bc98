// SPDX-License-Identifier: Apache-2.0
// Unit tests of the temperature schedules of the MCMC search (grammar/induce/induce.hpp,
// Schedule): every kind against its closed form, the paper mode's T_i = 0.99^i in the trace of a
// few assembly chains, and the named settings of induce_api.hpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "grammar/induce/induce_api.hpp"
#include "induce_test_util.hpp"

using namespace mpg;
using namespace mpg::grammar;
using namespace mpg::induce;

namespace {

// examples/assembly/demos.txt (Sec. 9.2): B B S B S B S S twice, S B S B S B S B, B S B S B S B S.
InductionProblem assembly_problem() {
  const std::string b = "take_board close_board give_board open_board home ";
  const std::string s = "take_screw close_screw give_screw open_screw home ";
  const std::string d = b + b + s + b + s + b + s + s + "x2 ;" + s + b + s + b + s + b + s + b +
                        ";" + b + s + b + s + b + s + b + s;
  return induce_test::problem({"take_board", "close_board", "give_board", "open_board", "home",
                               "take_screw", "close_screw", "give_screw", "open_screw"},
                              d);
}

}  // namespace

TEST_CASE("schedules follow their closed forms") {
  const int n = 400;
  SECTION("geometric: T_0 at the start, T_end at n - 1, a constant ratio between") {
    const Schedule g{Schedule::Kind::Geometric, 0.3, 0.03};
    CHECK(g.at(0, n) == Approx(0.3));
    CHECK(g.at(n - 1, n) == Approx(0.03));
    const double ratio = std::pow(0.1, 1.0 / (n - 1));  // (T_end / T_0)^{1/(n-1)}
    for (int i = 1; i < n; ++i) CHECK(g.at(i, n) / g.at(i - 1, n) == Approx(ratio));
  }
  SECTION("linear: a constant step from T_0 to T_end") {
    const Schedule l{Schedule::Kind::Linear, 1.0, 0.1};
    CHECK(l.at(0, n) == Approx(1.0));
    CHECK(l.at(n - 1, n) == Approx(0.1));
    CHECK(l.at(133, n) == Approx(1.0 - 0.9 * 133.0 / 399.0));
  }
  SECTION("decay: T_0 times decay^i, the same for every iteration count") {
    const Schedule d{Schedule::Kind::Decay, 2.0, 0.1, 0.95};
    double t = 2.0;  // by repeated multiplication, independently of std::pow
    for (int i = 0; i < n; ++i) {
      CHECK(d.at(i, n) == Approx(t).epsilon(1e-12));
      CHECK(d.at(i, 10 * n) == d.at(i, n));
      t *= 0.95;
    }
  }
}

TEST_CASE("the paper mode cools by 0.99 per iteration from T_0 = 1") {
  const InduceOptions p = paper_options();
  CHECK(p.schedule.kind == Schedule::Kind::Decay);
  CHECK(p.schedule.t0 == 1.0);
  CHECK(p.schedule.decay == 0.99);
  // After the paper's 400 iterations: 0.99^399 = exp(399 · (−0.0100503)) = exp(−4.01008) = 0.018132
  CHECK(p.schedule.at(399, 400) == Approx(std::exp(399.0 * std::log(0.99))));
  CHECK(p.schedule.at(399, 400) == Approx(0.018132).epsilon(1e-4));
}

TEST_CASE("paper-mode chains on the assembly task run at T_i = 0.99^i") {
  const InductionProblem problem = assembly_problem();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    InduceOptions o = paper_options();
    o.eta = PriorParams{9, 2, 2};  // Sec. 9.2
    o.proposal.weights = OpWeights{{1, 1, 2, 2}};
    o.seed = seed;
    const ChainResult r = run_chain(problem, o, 0);
    REQUIRE(r.trace.size() == 401);  // row 0 (the initial grammar), then one per iteration
    double t = 1.0;
    CHECK(r.trace[0].temperature == 1.0);
    for (std::size_t k = 1; k < r.trace.size(); ++k) {  // iteration k runs at T_{k-1}
      CHECK(r.trace[k].temperature == Approx(t).epsilon(1e-12));
      t *= 0.99;
    }
    CHECK(r.accepted > 0);
  }
}

TEST_CASE("the decay schedule by name") {
  InduceSettings s;
  s.schedule = "decay";
  s.t0 = 0.5;
  s.decay = 0.5;
  auto o = make_induce_options(s);
  REQUIRE(o);
  CHECK(o->schedule.at(3, 10) == Approx(0.0625));  // 0.5 · 0.5³
  for (double bad : {0.0, -0.1, 1.5, std::nan("")}) {
    s.decay = bad;
    CHECK_FALSE(make_induce_options(s));
  }
  InduceSettings paper;
  paper.mode = "paper";
  paper.iterations = 1000;  // the decay per iteration does not stretch with the count
  auto po = make_induce_options(paper);
  REQUIRE(po);
  CHECK(po->schedule.at(999, 1000) == Approx(std::exp(999.0 * std::log(0.99))));
}
