// SPDX-License-Identifier: Apache-2.0
// The front end's entry point (frontend/): parse the main file, load the modules it uses (each
// once, in order of first use), then check and lower everything into one ir::Program.
#include "frontend/frontend.hpp"

#include <fmt/format.h>
#include <algorithm>

#include "frontend/checker.hpp"
#include "frontend/desugar.hpp"
#include "frontend/parser.hpp"

namespace mpg::frontend {

namespace {

// Loads `file`'s modules depth first; modules come before the files that use them.
void load_uses(SourceManager& sources, const ast::File& file, const CompileOptions& options,
               Diagnostics& diagnostics, std::vector<std::string>& active, ParsedProgram& parsed) {
  for (const ast::Use& use : file.uses) {
    const std::string& name = use.module.text;
    bool loaded = std::any_of(parsed.modules.begin(), parsed.modules.end(),
                              [&](const ast::File& m) { return m.name.text == name; });
    if (loaded) continue;
    if (std::find(active.begin(), active.end(), name) != active.end()) {
      diagnostics.error(use.module.range, fmt::format("module '{}' uses itself", name));
      continue;
    }
    std::optional<std::string> text;
    if (options.resolve_module) text = options.resolve_module(name);
    if (!text) {
      diagnostics.error(use.module.range, fmt::format("unknown module '{}'", name));
      continue;
    }
    FileId id = sources.add(fmt::format("<stdlib>/{}.mpg", name), std::move(*text));
    auto module = parse(sources, id, diagnostics, options.max_nesting);
    if (!module) continue;
    if (!module->is_module || module->name.text != name) {
      diagnostics.error(
          module->name.range,
          fmt::format("module file for '{}' must start with 'module {}'", name, name));
      continue;
    }
    active.push_back(name);
    load_uses(sources, *module, options, diagnostics, active, parsed);
    active.pop_back();
    parsed.modules.push_back(std::move(*module));
  }
}

}  // namespace

std::optional<ir::Program> compile(SourceManager& sources, FileId file,
                                   const CompileOptions& options, Diagnostics& diagnostics) {
  auto main = parse(sources, file, diagnostics, options.max_nesting);
  if (!main) return std::nullopt;
  ParsedProgram parsed;
  std::vector<std::string> active;
  load_uses(sources, *main, options, diagnostics, active, parsed);
  if (diagnostics.has_errors()) return std::nullopt;
  parsed.main = std::move(*main);
  parsed.sugar = desugar(parsed, diagnostics);
  return check(parsed, options, diagnostics);
}

std::optional<ir::Program> compile_text(SourceManager& sources, std::string name, std::string text,
                                        const CompileOptions& options, Diagnostics& diagnostics) {
  FileId id = sources.add(std::move(name), std::move(text));
  return compile(sources, id, options, diagnostics);
}

}  // namespace mpg::frontend
