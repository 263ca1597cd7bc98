// SPDX-License-Identifier: Apache-2.0
// Compiles a grammar with the installed mpg and prints ln p("a a b") under it; then draws a
// figure with mpg::report (cairo, opened at that figure) and prints the start of its SVG.
#include <cstdio>
#include <iostream>

#include "frontend/frontend.hpp"
#include "grammar/compiled_grammar.hpp"
#include "grammar/earley.hpp"
#include "report/plot.hpp"
#include "stdlib/stdlib.hpp"

int main() {
  mpg::SourceManager sources;
  mpg::Diagnostics diags;
  mpg::frontend::CompileOptions options{.resolve_module = mpg::stdlib::find_module};
  auto program = mpg::frontend::compile_text(
      sources, "g.mpg", "grammar g\nterminal a, b\nstart S\nS -> a S (0.3)\n  | b (0.7)\n", options,
      diags);
  if (!program) {
    diags.print(std::cerr, sources);
    return 1;
  }
  auto g = mpg::grammar::CompiledGrammar::compile(program->symbols, program->grammar);
  if (!g) return 1;
  const auto a = *program->symbols.find("a"), b = *program->symbols.find("b");
  mpg::grammar::ParseWorkspace ws;
  const std::vector<mpg::ir::SymbolId> seq{a, a, b};
  std::printf("%.12f\n", mpg::grammar::parse(*g, seq, ws).log_prob);
  mpg::report::Figure figure{.title = "ln p", .axes = {{.series = {{.x = {1, 2}, .y = {0, 1}}}}}};
  const std::string svg = mpg::report::render(figure, mpg::report::ImageFormat::svg);
  std::printf("%s\n", svg.substr(0, svg.find('\n')).c_str());
  return 0;
}
