// SPDX-License-Identifier: Apache-2.0
// Benchmark of the front end (bench/): parse and check a generated grammar of 10,000 rules with
// attributes and report MB/s. Run: build/bench/bench_frontend [rules] [repetitions].
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "frontend/frontend.hpp"
#include "stdlib/stdlib.hpp"

namespace {

// A grammar of `rules` non-terminals N0 … N(rules-1). Each has two alternatives over terminals
// and later non-terminals, with inherited/synthesized attributes and statements in each.
std::string generate(int rules) {
  std::string s = "grammar generated\n\nterminal t0, t1, t2, t3, t4, t5, t6, t7\n\n";
  s += "attributes nonterminal {\n  inherited budget: int = 10\n  synthesized size: int\n}\n\n";
  s += "start N0\n\n";
  for (int i = 0; i < rules; ++i) {
    int a = i + 1 < rules ? i + 1 : -1, b = i + 2 < rules ? i + 2 : -1;
    std::string first = a >= 0 ? fmt::format("t{} N{} t{}", i % 8, a, (i + 3) % 8)
                               : fmt::format("t{} t{}", i % 8, (i + 5) % 8);
    s += fmt::format("N{} -> {} (0.25) {{\n", i, first);
    if (a >= 0) {
      s += fmt::format("  assert N{}.budget > 0\n  N{}.budget = N{}.budget - 1\n", i, a, i);
      s += fmt::format("  N{}.size = N{}.size + 2\n", i, a);
    } else {
      s += fmt::format("  N{}.size = 2\n", i);
    }
    s += fmt::format("}}\n  | t{} {} t{} (0.75) {{\n", (i + 1) % 8,
                     b >= 0 ? fmt::format("N{}", b) : "t0", (i + 2) % 8);
    if (b >= 0)
      s +=
          fmt::format("  N{}.budget = N{}.budget * 2 % 7\n  N{}.size = N{}.size + 1\n", b, i, i, b);
    else
      s += fmt::format("  N{}.size = len([1, 2, 3])\n", i);
    s += "}\n";
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int rules = argc > 1 ? std::atoi(argv[1]) : 10000;
  int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  std::string text = generate(rules);
  std::vector<double> seconds;
  std::size_t productions = 0;
  for (int r = 0; r < reps; ++r) {
    mpg::SourceManager sources;
    mpg::Diagnostics diagnostics;
    mpg::frontend::CompileOptions options;
    options.resolve_module = mpg::stdlib::find_module;
    auto t0 = std::chrono::steady_clock::now();
    auto program =
        mpg::frontend::compile_text(sources, "generated.mpg", text, options, diagnostics);
    auto t1 = std::chrono::steady_clock::now();
    if (!program) {
      fmt::print(stderr, "generated grammar failed to check ({} diagnostics)\n",
                 diagnostics.all().size());
      return 1;
    }
    productions = program->grammar.production_count();
    seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  double median = seconds[seconds.size() / 2];
  double mb = static_cast<double>(text.size()) / 1e6;
  fmt::print(
      "frontend: {} rules, {} productions, {:.2f} MB; parse+check median {:.1f} ms "
      "(best {:.1f} ms) → {:.1f} MB/s\n",
      rules, productions, mb, median * 1e3, seconds.front() * 1e3, mb / median);
  return 0;
}
