// SPDX-License-Identifier: Apache-2.0
// Benchmark of the analysis behind `mpgc lsp` (bench/): per-request latency on a generated
// 2,000-line attributed grammar (sequencing scheme, blocks in every production). Times the
// re-analysis after a change and each query on the analysed buffer; the target is 50 ms per
// request. Run: build/bench/bench_lsp [lines] [repetitions] [--emit FILE]
#include <fmt/format.h>
#include <time.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "ide/ide.hpp"
#include "util/files.hpp"

namespace {

// An attributed grammar of at least `lines` lines: 16 terminals with keywords, `use sequencing`,
// and rules R0 … Rn of two alternatives, each with a block that reads and writes the scheme's
// attributes and calls its builtins, as hand-edited grammars do.
std::string rule(int i, bool last) {
  std::string next = last ? fmt::format("t{}", (i + 7) % 16) : fmt::format("R{}", i + 1);
  std::string s = fmt::format("// Rule {}: a turn of the task.\n", i);
  s += fmt::format("R{} -> t{} {} (0.4) {{\n", i, i % 16, next);
  s += fmt::format("  assert reachable(t{}, R{}.transition)\n", i % 16, i);
  s +=
      fmt::format("  for key in t{}.keywords {{\n    assert key in R{}.targets\n  }}\n", i % 16, i);
  if (!last) s += fmt::format("  R{}.cost = R{}.cost + 1\n", i, i + 1);
  s += fmt::format("}}\n  | t{} t{} (0.6) {{\n", (i + 3) % 16, (i + 5) % 16);
  s += fmt::format("  let d = len(R{}.viapoints)\n  R{}.cost = d * 2\n}}\n", i, i);
  return s;
}

std::string generate(int lines) {
  std::string s = "grammar generated\nuse sequencing\n\n";
  for (int t = 0; t < 16; ++t)
    s += fmt::format("terminal t{} {{ keywords = [\"k{}\"] }}\n", t, t % 4);
  s += "\nattributes nonterminal {\n  synthesized cost: number = 0\n}\n\nstart R0\n\n";
  auto count = [](const std::string& t) {
    return static_cast<int>(std::count(t.begin(), t.end(), '\n'));
  };
  const int per_rule = count(rule(1, false));
  const int rules = std::max(1, (lines - count(s) + per_rule - 1) / per_rule);
  for (int i = 0; i < rules; ++i) s += rule(i, i + 1 == rules);
  return s;
}

// CPU time of this process in ms: on a loaded machine it shows what a request costs, while wall
// time also counts the waits for a core.
double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int lines = argc > 1 ? std::atoi(argv[1]) : 2000;
  int reps = argc > 2 ? std::atoi(argv[2]) : 20;
  std::string text = generate(lines);
  if (argc > 4 && std::string(argv[3]) == "--emit") {
    std::string error;
    if (mpg::write_file_atomic(argv[4], text, error)) return 0;
    std::fprintf(stderr, "lsp_bench: %s\n", error.c_str());
    return 1;
  }
  auto n_lines = std::count(text.begin(), text.end(), '\n');
  auto offset = [&](const std::string& needle) {
    return static_cast<std::uint32_t>(text.rfind(needle));
  };
  const std::uint32_t mid = offset(fmt::format("R{} -> ", n_lines / 30));
  const std::uint32_t attr = offset(".transition") + 1;

  std::vector<double> build, build_cpu;
  std::optional<mpg::ide::Analysis> a;
  for (int r = 0; r < reps; ++r) {
    a.reset();
    double c0 = cpu_ms();
    auto t0 = std::chrono::steady_clock::now();
    a.emplace(text, mpg::ide::AnalysisOptions{});
    build.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    build_cpu.push_back(cpu_ms() - c0);
  }
  if (!a->program()) {
    fmt::print(stderr, "bench_lsp: the generated grammar does not check\n");
    return 1;
  }
  if (!a->hover(mpg::ide::kMainFile, mid) || a->definition(mpg::ide::kMainFile, attr).empty() ||
      a->complete(attr).empty()) {
    fmt::print(stderr, "bench_lsp: the benchmark positions answer nothing\n");
    return 1;
  }
  struct Query {
    const char* name;
    std::function<void()> run;
  };
  std::vector<Query> queries = {
      {"hover (non-terminal)", [&] { (void)a->hover(mpg::ide::kMainFile, mid); }},
      {"hover (attribute)", [&] { (void)a->hover(mpg::ide::kMainFile, attr); }},
      {"definition", [&] { (void)a->definition(mpg::ide::kMainFile, attr); }},
      {"references", [&] { (void)a->references(mpg::ide::kMainFile, mid, true); }},
      {"completion (symbols)", [&] { (void)a->complete(mid + 6); }},
      {"completion (X.)", [&] { (void)a->complete(attr); }},
      {"rename", [&] { (void)a->rename(mid, "RENAMED"); }},
      {"formatting", [&] { (void)a->format(); }},
      {"document symbols", [&] { (void)a->document_symbols(); }},
      {"semantic tokens", [&] { (void)a->semantic_tokens(); }},
  };
  fmt::print("bench_lsp: {} lines, {} bytes, {} occurrences; median of {} runs\n", n_lines,
             text.size(), a->occurrences().size(), reps);
  fmt::print("  {:<34} {:>9} {:>9}\n", "", "wall", "CPU");
  fmt::print("  {:<34} {:>9.2f} {:>9.2f} ms\n", "analysis (after each change)", median(build),
             median(build_cpu));
  double worst = 0;
  for (const Query& q : queries) {
    std::vector<double> ms, cpu;
    for (int r = 0; r < reps; ++r) {
      double c0 = cpu_ms();
      auto t0 = std::chrono::steady_clock::now();
      q.run();
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu.push_back(cpu_ms() - c0);
    }
    worst = std::max(worst, median(ms));
    fmt::print("  {:<34} {:>9.3f} {:>9.3f} ms\n", q.name, median(ms), median(cpu));
  }
  fmt::print("  worst request after a change: {:.2f} ms wall (target 50 ms)\n",
             median(build) + worst);
  return 0;
}
