// SPDX-License-Identifier: Apache-2.0
// The trial grammars of issue 25 as docs/language.md shows them (tests/golden/flow/): a stack
// bounded by a start parameter through an inherited counter, and a step budget as the author's
// own scheme composed with `use sequencing`. (The screws are in threading_test.cpp.) Expected
// values follow from the grammars by hand: the stack's height along each sequence, and the
// screws a budget allows.
#include <catch2/catch.hpp>
#include <set>
#include <sstream>

#include "helpers.hpp"
#include "runtime/params.hpp"

using namespace mpg;

namespace {

const std::string kFlow = std::string(MPG_SOURCE_DIR) + "/tests/golden/flow/";

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

TEST_CASE("trials: the stack never exceeds the start parameter's bound in 1,000 runs") {
  auto c = test::compile(test::read_example("tests/golden/flow/bounded_stack.mpg"));
  INFO(c->errors);
  REQUIRE(c->exe);
  REQUIRE(c->errors.empty());  // checks clean: no warning either
  for (std::int64_t bound : {1, 2, 3}) {
    std::set<std::int64_t> reached;
    for (std::uint64_t seed = 0; seed < 1000; ++seed) {
      runtime::RunOptions o;
      o.seed = seed;
      o.sources = &c->sources;
      o.params.resize(c->exe->param_names.size());
      o.params[runtime::param_slot(*c->exe, "max_height")] = runtime::Value::make_int(bound);
      auto r = runtime::run(*c->exe, o);
      REQUIRE(r.ok);
      std::vector<std::string> w = split_words(runtime::format_sequence(*c->exe, *r.tree));
      REQUIRE(!w.empty());
      REQUIRE(w.back() == "stop");
      std::int64_t height = 0;
      for (std::size_t i = 0; i + 1 < w.size(); ++i) {
        height += w[i] == "push" ? 1 : -1;
        INFO("seed " << seed << ", bound " << bound);
        REQUIRE(height >= 0);
        REQUIRE(height <= bound);
        reached.insert(height);
      }
    }
    // Every height up to the bound occurs: reaching `bound` takes `bound` pushes in a row,
    // probability 0.4^bound · 0.3 ≥ 0.0192 per run, so missing it in 1,000 runs has
    // probability below (1 - 0.0192)^1000 < 1e-8.
    CHECK(reached.size() == static_cast<std::size_t>(bound) + 1);
  }
}

TEST_CASE(
    "trials: a step budget of one's own composes with use sequencing and reaches the "
    "targets") {
  auto c = std::make_unique<test::Compiled>();
  {
    Diagnostics d;
    frontend::CompileOptions opts;
    opts.resolve_module = stdlib::find_module;
    opts.module_names = stdlib::module_names();
    opts.module_path = {kFlow};
    c->program =
        frontend::compile_text(c->sources, kFlow + "screwdriver.mpg",
                               test::read_example("tests/golden/flow/screwdriver.mpg"), opts, d);
    auto lib =
        promp::load_library(std::string(MPG_SOURCE_DIR) + "/examples/assembly/assembly.promp.json");
    REQUIRE(lib);
    c->library = std::move(lib.value());
    if (c->program) c->exe = runtime::lower(*c->program, &*c->library, d);
    std::ostringstream out;
    d.print(out, c->sources);
    c->errors = out.str();
  }
  INFO(c->errors);
  REQUIRE(c->exe);
  REQUIRE(c->errors.empty());
  const std::vector<std::string> screw_points{"0.98,0.50,0.19,-1.30,-0.11,1.71,1.20,0",
                                              "0.995,0.50,0.19,-1.30,-0.11,1.71,1.20,0",
                                              "1.01,0.50,0.19,-1.30,-0.11,1.71,1.20,0"};
  const std::vector<std::string> one{"take_screw", "close_screw", "give_screw", "open_screw",
                                     "home"};
  // k screws need START, k SCREWS and the last SCREW's GIVE to be given a step each, and each
  // parent must keep one: k screws fit in a budget b exactly when k <= b - 2 (screwdriver.mpg).
  for (std::int64_t budget = 2; budget <= 5; ++budget)
    for (std::size_t k = 1; k <= screw_points.size(); ++k) {
      runtime::RunOptions o;
      o.seed = 7;
      o.sources = &c->sources;
      o.params.resize(c->exe->param_names.size());
      o.params[runtime::param_slot(*c->exe, "budget")] = runtime::Value::make_int(budget);
      o.params[runtime::param_slot(*c->exe, "initial")] =
          runtime::Value::make_point(runtime::parse_point("home", "--start", *c->exe));
      runtime::Value targets = runtime::Value::make_map();
      runtime::Value& screws = targets.at_key("screw");
      screws.kind = runtime::Value::Kind::List;
      for (std::size_t i = 0; i < k; ++i)
        screws.list.push_back(
            runtime::Value::make_point(runtime::parse_point(screw_points[i], "--target", *c->exe)));
      o.params[runtime::param_slot(*c->exe, "targets")] = targets;
      auto r = runtime::run(*c->exe, o);
      INFO("budget " << budget << ", " << k << " screws");
      const bool fits = static_cast<std::int64_t>(k) <= budget - 2;
      REQUIRE_FALSE(r.error.has_value());  // a miss is "no derivation" (exit 3), not an error
      REQUIRE(r.ok == fits);
      if (!fits) continue;
      std::vector<std::string> expected;
      for (std::size_t i = 0; i < k; ++i) expected.insert(expected.end(), one.begin(), one.end());
      CHECK(split_words(runtime::format_sequence(*c->exe, *r.tree)) == expected);
    }
}
