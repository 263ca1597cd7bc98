// bench_runtime (bench/): a tic-tac-toe run end to end (load the library, compile, lower,
// evaluate) and the batch throughput of 10000 runs (seeds 0..9999) on 1 and 2 cores, in runs/s.
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "frontend/frontend.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/runtime.hpp"
#include "stdlib/stdlib.hpp"

using namespace mpg;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::atoi(argv[1]) : 10000;
  std::string dir = std::string(MPG_SOURCE_DIR) + "/examples/tictactoe/";
  auto t0 = Clock::now();
  auto text = promp::read_text_file(dir + "tictactoe.mpg");
  auto lib = promp::load_library(dir + "tictactoe.promp.json");
  if (!text || !lib) return 1;
  SourceManager sources;
  Diagnostics diags;
  frontend::CompileOptions opts;
  opts.resolve_module = stdlib::find_module;
  auto program = frontend::compile_text(sources, "tictactoe.mpg", *text, opts, diags);
  if (!program) return 1;
  auto exe = runtime::lower(*program, &*lib, diags);
  if (!exe) return 1;
  runtime::RunOptions ro;
  ro.params.resize(exe->param_names.size());
  auto end_of = [&](const char* p) {
    return runtime::Value::make_point(promp::position_distribution(*lib->find(p), 1.0).mean);
  };
  ro.params[static_cast<std::size_t>(exe->param_index("initial"))] = end_of("home");
  runtime::Value tg = runtime::Value::make_map();
  tg.at_key("stone") = runtime::Value::make_list({end_of("pick_far")});
  tg.at_key("field") = runtime::Value::make_list({end_of("place_left")});
  ro.params[static_cast<std::size_t>(exe->param_index("targets"))] = tg;
  auto first = runtime::run(*exe, ro);
  auto t1 = Clock::now();
  if (!first.ok) return 1;
  std::printf("end to end (load library, compile, lower, one run): %.2f ms\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  for (int cores : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(cores));
    std::vector<char> ok(static_cast<std::size_t>(runs));
    auto b = Clock::now();
    tbb::parallel_for(0, runs, [&](int i) {
      runtime::RunOptions o = ro;
      o.seed = static_cast<std::uint64_t>(i);
      ok[static_cast<std::size_t>(i)] = runtime::run(*exe, o).ok;
    });
    double s = std::chrono::duration<double>(Clock::now() - b).count();
    std::size_t good = 0;
    for (char c : ok) good += c != 0;
    std::printf("%d runs on %d core(s): %.3f s, %.0f runs/s (%zu ok)\n", runs, cores, s,
                runs / s, good);
  }
}
