// SPDX-License-Identifier: Apache-2.0
// The front end's one entry point: .mpg text → owned AST → checked → ir::Program.
// PEGTL stays inside frontend/; callers see only this header and ir/.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ir/diagnostics.hpp"
#include "ir/program.hpp"
#include "ir/source.hpp"

namespace mpg::frontend {

/// Finds the source text of a module named in `use NAME`; nullopt when there is none.
using ModuleResolver = std::function<std::optional<std::string>(std::string_view name)>;

struct CompileOptions {
  ModuleResolver resolve_module;  ///< the built-in modules: usually mpg::stdlib::find_module
  /// Folders searched for `use NAME` as the file NAME.mpg, in order, before the built-in
  /// modules; a file there with a built-in module's name is an error. Usually the grammar's
  /// folder, --module-path and MPG_MODULE_PATH (module_search_path).
  std::vector<std::string> module_path;
  /// Modules resolve_module can load, for hints such as "add `use sequencing`" when a name that
  /// one of them declares is used without it (usually mpg::stdlib::module_names()).
  std::vector<std::string> module_names;
  /// Rescale the probabilities of each left-hand side to sum to 1 instead of reporting an error.
  bool renormalize = false;
  /// Tolerance of the sum-to-one check.
  double probability_tolerance = 1e-6;
  /// Depth limit of nested expressions and blocks (deeper input is reported, never a crash).
  int max_nesting = 256;
  /// Accept a module file (`module NAME`) as the file compiled: its declarations are checked and
  /// the program has no grammar (Program::is_module). `mpgc check`, `mpgc fmt` and the editor
  /// set it; every command that runs a grammar refuses a module.
  bool accept_module = false;
};

/// The module search path of the grammar file `grammar_path` (docs/language.md, "Modules of
/// your own"): the grammar's folder, then `extra` in order (--module-path), then the folders of
/// the environment variable MPG_MODULE_PATH (colon-separated; empty entries are skipped).
std::vector<std::string> module_search_path(const std::string& grammar_path,
                                            const std::vector<std::string>& extra);

/// The file a module comes from: its name for diagnostics (a path, or `<stdlib>/NAME.mpg` for a
/// built-in module) and its text.
struct ModuleSource {
  std::string path;
  std::string text;
};

/// Finds module `name` as `use NAME` does: the first NAME.mpg in options.module_path, else
/// options.resolve_module; nullopt when neither has it or the file cannot be read.
std::optional<ModuleSource> find_module_source(std::string_view name,
                                               const CompileOptions& options);

/// Parses, checks and lowers the file `file` of `sources`. Every diagnostic goes to
/// `diagnostics`; returns the program when there were no errors.
std::optional<ir::Program> compile(SourceManager& sources, FileId file,
                                   const CompileOptions& options, Diagnostics& diagnostics);

/// Convenience: adds `text` under `name` to `sources` and compiles it.
std::optional<ir::Program> compile_text(SourceManager& sources, std::string name, std::string text,
                                        const CompileOptions& options, Diagnostics& diagnostics);

}  // namespace mpg::frontend
