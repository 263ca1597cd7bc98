// SPDX-License-Identifier: Apache-2.0
// `mpgc check FILE…`: parse and check grammars, then bind each to its ProMP library (the
// `library` line, or --library) as `mpgc run` would; report every diagnostic (tools/).
#include "runtime/library_use.hpp"
#include "runtime/runtime.hpp"
#include "tools/mpgc/driver.hpp"

namespace mpg::cli {

namespace {

/// Compiles `file`, then checks it against its library: every terminal has a primitive, point
/// literals have the library's DOF count, no left recursion the runtime cannot leave (a
/// warning). A missing library file is an error, as for `mpgc run`; with `no_library` the
/// grammar is checked alone. A module file has no library: its builtins are checked against
/// the runtime's.
bool check_file(const std::string& file, const std::string& library, bool no_library,
                const CompileFlags& flags) {
  Loaded loaded = load_program(file, flags);
  if (!loaded.program) return false;
  loaded.diagnostics.clear();  // printed; the settings (-Werror, -Wno-…) stay
  runtime::ProgramLibrary bound;
  if (!no_library && !loaded.program->is_module) {
    bound =
        runtime::load_program_library(*loaded.program, file, library, loaded.diagnostics, false);
    if (bound.failed && !loaded.diagnostics.all().empty())
      loaded.diagnostics.stored(loaded.diagnostics.all().size() - 1)
          ->notes.push_back({{}, "--no-library checks the grammar without its library"});
  }
  if (!bound.failed)
    runtime::lower(*loaded.program, bound.library ? &*bound.library : nullptr, loaded.diagnostics,
                   false);
  print_diagnostics(loaded);
  return !loaded.diagnostics.has_errors();
}

}  // namespace

void add_check_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand("check",
                                           "Parse and check .mpg files; report every "
                                           "error and warning");
  struct Options {
    std::vector<std::string> files;
    std::string library;
    bool no_library = false;
    CompileFlags flags;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("FILE", opts->files, "Grammar or module files")->required();
  cmd->add_option("--library", opts->library,
                  "ProMP library to check against (default: each grammar's `library \"…\"`, "
                  "relative to the grammar)");
  cmd->add_flag("--no-library", opts->no_library,
                "Check the grammar alone, without the ProMP library it names")
      ->excludes(cmd->get_option("--library"));
  opts->flags.add_to(*cmd);
  opts->flags.accept_module = true;
  cmd->callback([opts, &registry] {
    registry.action = [opts] {
      int status = kExitOk;
      for (const std::string& f : opts->files)
        if (!check_file(f, opts->library, opts->no_library, opts->flags)) status = kExitDiagnostics;
      return status;
    };
  });
}

}  // namespace mpg::cli
