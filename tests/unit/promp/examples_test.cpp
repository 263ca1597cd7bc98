// SPDX-License-Identifier: Apache-2.0
// Checks the shipped example data (examples/tictactoe, examples/assembly): the libraries load,
// categories come out exactly arm / hand, every demonstrated pair connects, the designed-
// incompatible pairs do not, and relearning from the shipped CSVs reproduces the library.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/demos.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/promp/segments.hpp"
#include "util/files.hpp"

using namespace mpg::promp;
namespace fs = std::filesystem;

namespace {

struct Example {
  Library library;
  std::vector<std::vector<int>> demos;
  Connectivity rel;
};

Example load_example(const std::string& task) {
  const std::string dir = std::string(MPG_SOURCE_DIR) + "/examples/" + task;
  auto lib = load_library(dir + "/" + task + ".promp.json");
  REQUIRE(lib.ok());
  std::string error;
  auto text = mpg::read_file(dir + "/demos.txt", error);
  REQUIRE(text);
  auto demos = read_demos(*text, lib->names(), dir + "/demos.txt");
  REQUIRE(demos.ok());
  auto rel = compute_connectivity(*lib, *demos);  // alpha 0.95, n = 2 as in Fig. 6
  REQUIRE(rel.ok());
  return Example{std::move(lib).value(), std::move(demos).value(), std::move(rel).value()};
}

void check_categories(const Example& ex, const std::set<std::string>& arm,
                      const std::set<std::string>& hand) {
  REQUIRE(ex.rel.category_names == std::vector<std::string>{"arm", "hand"});
  REQUIRE(ex.library.primitives.size() == arm.size() + hand.size());
  for (size_t i = 0; i < ex.rel.primitives.size(); ++i) {
    const std::string& name = ex.rel.primitives[i];
    INFO(name);
    REQUIRE((arm.count(name) + hand.count(name)) == 1);
    CHECK(ex.rel.categories[i] == std::vector<int>{arm.count(name) ? 0 : 1});
  }
}

void check_demonstrated_pairs_connect(const Example& ex) {
  for (const auto& demo : ex.demos) {
    size_t a = 0, b = 0;
    const bool ok = ex.rel.sequence_connectible(demo, &a, &b);
    INFO("first failing pair at positions " << a << ", " << b);
    CHECK(ok);
  }
  CHECK(ex.rel.epsilon > 0.2);  // a degenerate epsilon would let everything connect
}

void check_incompatible(const Example& ex,
                        const std::vector<std::pair<std::string, std::string>>& pairs) {
  for (const auto& [from, to] : pairs) {
    INFO(from << " -> " << to);
    const int i = ex.library.index_of(from), j = ex.library.index_of(to);
    REQUIRE(i >= 0);
    REQUIRE(j >= 0);
    CHECK(ex.rel.subject(i, j));
    CHECK_FALSE(ex.rel.connectible(i, j));
  }
}

}  // namespace

TEST_CASE("tic-tac-toe example: categories and connectivity", "[promp][examples]") {
  const Example ex = load_example("tictactoe");
  check_categories(ex, {"pick_near", "pick_far", "place_left", "place_right", "home"},
                   {"close", "open"});
  check_demonstrated_pairs_connect(ex);
  check_incompatible(ex, {{"place_left", "pick_far"},
                          {"place_left", "pick_near"},
                          {"place_right", "pick_far"},
                          {"place_right", "pick_near"},
                          {"pick_far", "home"},
                          {"pick_near", "home"},
                          {"home", "place_left"},
                          {"home", "place_right"},
                          {"pick_far", "pick_near"},
                          {"home", "home"},
                          {"close", "close"},
                          {"open", "open"}});
  // Never demonstrated (turns are separate demonstrations) but connectible by design.
  const auto& lib = ex.library;
  CHECK(ex.rel.connectible(lib.index_of("home"), lib.index_of("pick_far")));
  CHECK(ex.rel.connectible(lib.index_of("home"), lib.index_of("pick_near")));
  CHECK(ex.rel.connectible(lib.index_of("open"), lib.index_of("close")));
  // Two turns in a row chain through home; without home they do not.
  const auto seq = [&](std::initializer_list<const char*> names) {
    std::vector<int> out;
    for (const char* n : names) out.push_back(lib.index_of(n));
    return out;
  };
  CHECK(ex.rel.sequence_connectible(seq({"pick_far", "close", "place_left", "open", "home",
                                         "pick_near", "close", "place_right", "open", "home"})));
  CHECK_FALSE(
      ex.rel.sequence_connectible(seq({"pick_far", "close", "place_left", "open", "pick_far"})));
}

TEST_CASE("assembly example: categories and connectivity", "[promp][examples]") {
  const Example ex = load_example("assembly");
  check_categories(ex, {"take_board", "take_screw", "give_board", "give_screw", "home"},
                   {"close_board", "open_board", "close_screw", "open_screw"});
  check_demonstrated_pairs_connect(ex);
  check_incompatible(ex, {{"take_board", "give_screw"},
                          {"take_screw", "give_board"},
                          {"give_board", "take_board"},
                          {"give_screw", "take_screw"},
                          {"give_board", "take_screw"},
                          {"home", "give_board"},
                          {"home", "give_screw"},
                          {"take_board", "home"},
                          {"close_board", "open_screw"},
                          {"close_screw", "open_board"},
                          {"close_board", "close_screw"},
                          {"open_board", "open_screw"}});
}

TEST_CASE("example libraries are what the shipped segments learn", "[promp][examples]") {
  for (const std::string task : {"tictactoe", "assembly"}) {
    const fs::path dir = fs::path(MPG_SOURCE_DIR) / "examples" / task;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir / "segments"))
      if (e.path().extension() == ".csv") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<Segment> segs;
    for (const auto& f : files) {
      auto s = read_segment_csv(f.string());
      REQUIRE(s.ok());
      segs.push_back(std::move(s).value());
    }
    auto shipped = load_library((dir / (task + ".promp.json")).string());
    REQUIRE(shipped.ok());
    LearnOptions opt;
    opt.basis = shipped->primitives.front().basis;
    auto learned = learn_library(segs, opt, shipped->categories);
    REQUIRE(learned.ok());
    REQUIRE(learned->names() == shipped->names());
    for (size_t i = 0; i < learned->primitives.size(); ++i) {
      INFO(task << " " << learned->primitives[i].name);
      CHECK(learned->primitives[i].n_demos >= 10);
      const auto& a = learned->primitives[i];
      const auto& b = shipped->primitives[i];
      CHECK((a.mu_w - b.mu_w).cwiseAbs().maxCoeff() < 1e-5);
      CHECK((a.Sigma_w - b.Sigma_w).cwiseAbs().maxCoeff() <
            1e-6 * std::max(1.0, b.Sigma_w.cwiseAbs().maxCoeff()));
    }
  }
}
