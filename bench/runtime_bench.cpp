// SPDX-License-Identifier: Apache-2.0
// bench_runtime (bench/): a tic-tac-toe run end to end (load the library, compile, lower,
// evaluate), the batch throughput of 10000 tic-tac-toe runs (seeds 0..9999) on 1 and 2 threads,
// of the 40-primitive assembly grammar with its documented targets, and of the same turns
// written as a right recursion (TURNS -> TURN TURNS | TURN) for 8 and for 64 targets, in runs/s.
// Usage: bench_runtime [TICTACTOE_RUNS=10000] [ASSEMBLY_RUNS=500] [RECURSIVE_RUNS=100]
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "frontend/frontend.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/runtime.hpp"
#include "stdlib/stdlib.hpp"
#include "util/files.hpp"

using namespace mpg;
using Clock = std::chrono::steady_clock;

namespace {

/// A grammar compiled and lowered against its library, with the run options bound.
struct Task {
  promp::Library lib;
  SourceManager sources;
  std::optional<ir::Program> program;
  std::optional<runtime::Executable> exe;
  runtime::RunOptions ro;
};

/// The assembly's turns as a right recursion: any number of board and screw turns.
constexpr const char* kRecursiveTurns = R"(grammar turns
use sequencing
terminal take_board { keywords = ["board"] }
terminal take_screw { keywords = ["screw"] }
terminal give_board, close_board, open_board
terminal give_screw, close_screw, open_screw
terminal home
start START
START -> TURNS (1.0)
TURNS -> TURN TURNS (0.8) | TURN (0.2)
TURN -> take_board close_board give_board open_board home (0.5)
      | take_screw close_screw give_screw open_screw home (0.5)
)";

/// Compiles `name`.mpg of `dir` (or `text`, when given) against `dir`/`library`.promp.json.
bool load(Task& t, const std::string& dir, const std::string& name,
          const char* text_or_null = nullptr, const std::string& library = {}) {
  std::string text;
  if (text_or_null) {
    text = text_or_null;
  } else {
    std::string error;
    auto read = read_file(dir + name + ".mpg", error);
    if (!read) return false;
    text = std::move(*read);
  }
  auto lib = promp::load_library(dir + (library.empty() ? name : library) + ".promp.json");
  if (!lib) return false;
  t.lib = std::move(lib.value());
  Diagnostics diags;
  frontend::CompileOptions opts;
  opts.resolve_module = stdlib::find_module;
  t.program = frontend::compile_text(t.sources, name + ".mpg", text, opts, diags);
  if (!t.program) return false;
  t.exe = runtime::lower(*t.program, &t.lib, diags);
  if (!t.exe) return false;
  t.ro.params.resize(t.exe->param_names.size());
  return true;
}

runtime::Value end_of(const Task& t, const char* primitive) {
  return runtime::Value::make_point(promp::position_distribution(*t.lib.find(primitive), 1.0).mean);
}

void set(Task& t, const char* param, runtime::Value v) {
  t.ro.params[static_cast<std::size_t>(t.exe->param_index(param))] = std::move(v);
}

/// `runs` seeds on 1 and 2 threads; prints runs/s and how many found a sequence.
void batch(const Task& t, const char* what, int runs) {
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    std::vector<char> ok(static_cast<std::size_t>(runs));
    auto b = Clock::now();
    tbb::parallel_for(0, runs, [&](int i) {
      runtime::RunOptions o = t.ro;
      o.seed = static_cast<std::uint64_t>(i);
      ok[static_cast<std::size_t>(i)] = runtime::run(*t.exe, o).ok;
    });
    double s = std::chrono::duration<double>(Clock::now() - b).count();
    std::size_t good = 0;
    for (char c : ok) good += c != 0;
    std::printf("%s: %d runs on %d thread(s): %.3f s, %.0f runs/s (%zu ok)\n", what, runs, threads,
                s, runs / s, good);
  }
}

/// Targets for `k` turns, boards and screws alternating: the documented points, repeated.
runtime::Value turn_targets(int k) {
  runtime::Value at = runtime::Value::make_map();
  std::vector<runtime::Value> boards, screws;
  const double board_a1[] = {0.57, 0.59, 0.61, 0.63}, screw_a1[] = {0.98, 0.995, 1.01, 1.025};
  for (int i = 0; i < k; ++i) {
    Eigen::VectorXd q(8);
    if (i % 2 == 0) {
      q << board_a1[i / 2 % 4], 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0;
      boards.push_back(runtime::Value::make_point(q));
    } else {
      q << screw_a1[i / 2 % 4], 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0;
      screws.push_back(runtime::Value::make_point(q));
    }
  }
  at.at_key("board") = runtime::Value::make_list(std::move(boards));
  at.at_key("screw") = runtime::Value::make_list(std::move(screws));
  return at;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::atoi(argv[1]) : 10000;
  int assembly_runs = argc > 2 ? std::atoi(argv[2]) : 500;
  int recursive_runs = argc > 3 ? std::atoi(argv[3]) : 100;
  if (runs < 1 || assembly_runs < 0 || recursive_runs < 0) {
    std::fprintf(stderr,
                 "usage: bench_runtime [TICTACTOE_RUNS>=1] [ASSEMBLY_RUNS>=0] "
                 "[RECURSIVE_RUNS>=0]\n");
    return 2;
  }
  const std::string examples = std::string(MPG_SOURCE_DIR) + "/examples/";
  auto t0 = Clock::now();
  Task ttt;
  if (!load(ttt, examples + "tictactoe/", "tictactoe")) return 1;
  set(ttt, "initial", end_of(ttt, "home"));
  runtime::Value tg = runtime::Value::make_map();
  tg.at_key("stone") = runtime::Value::make_list({end_of(ttt, "pick_far")});
  tg.at_key("field") = runtime::Value::make_list({end_of(ttt, "place_left")});
  set(ttt, "targets", tg);
  auto first = runtime::run(*ttt.exe, ttt.ro);
  auto t1 = Clock::now();
  if (!first.ok) return 1;
  std::printf("tic-tac-toe end to end (load library, compile, lower, one run): %.2f ms\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  batch(ttt, "tic-tac-toe", runs);
  if (assembly_runs == 0) return 0;

  // The documented assembly targets (tests/golden/run/assembly.args, docs/runtime.md).
  Task as;
  if (!load(as, examples + "assembly/", "assembly")) return 1;
  set(as, "initial", end_of(as, "home"));
  runtime::Value at = runtime::Value::make_map();
  std::vector<runtime::Value> boards, screws;
  for (double a1 : {0.57, 0.59, 0.61, 0.63}) {
    Eigen::VectorXd q(8);
    q << a1, 0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0;
    boards.push_back(runtime::Value::make_point(q));
  }
  for (double a1 : {0.98, 0.995, 1.01, 1.025}) {
    Eigen::VectorXd q(8);
    q << a1, 0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0;
    screws.push_back(runtime::Value::make_point(q));
  }
  at.at_key("board") = runtime::Value::make_list(std::move(boards));
  at.at_key("screw") = runtime::Value::make_list(std::move(screws));
  set(as, "targets", at);
  batch(as, "assembly", assembly_runs);
  if (recursive_runs == 0) return 0;

  Task rec;
  if (!load(rec, examples + "assembly/", "turns", kRecursiveTurns, "assembly")) return 1;
  set(rec, "initial", end_of(rec, "home"));
  for (int k : {8, 64}) {
    set(rec, "targets", turn_targets(k));
    batch(rec, k == 8 ? "recursive turns, 8 targets" : "recursive turns, 64 targets",
          k == 8 ? recursive_runs : std::max(1, recursive_runs / 10));
  }
}
