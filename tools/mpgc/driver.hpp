// SPDX-License-Identifier: Apache-2.0
// Shared plumbing of the mpgc driver (tools/): exit codes, subcommand registration, loading a
// grammar with diagnostics on stderr, atomic output files. Subcommands stay thin on top of it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frontend/frontend.hpp"
#include "ir/diagnostics.hpp"
#include "ir/program.hpp"
#include "util/files.hpp"

namespace mpg::cli {

/// Exit codes: 0 success, 1 diagnostics (bad input), 2 usage errors, 3 unsatisfiable targets.
inline constexpr int kExitOk = 0;
inline constexpr int kExitDiagnostics = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitUnsatisfiable = 3;

/// What a subcommand does once CLI11 has parsed its flags; returns the exit code.
using Action = std::function<int()>;

/// Handed to every add_*_command: the root app and the slot for the chosen action.
struct Registry {
  CLI::App& root;
  Action& action;
};

/// Flags shared by every subcommand that reads grammars (warnings, renormalisation, color).
struct CompileFlags {
  std::vector<std::string> no_warnings;  ///< -Wno-NAME
  bool no_warnings_at_all = false;       ///< -w
  bool warnings_as_errors = false;       ///< -Werror
  bool renormalize = false;              ///< --renormalize
  std::vector<std::string> module_path;  ///< --module-path DIR (repeatable)
  /// Not a flag: check and fmt accept a module file (frontend::CompileOptions::accept_module).
  bool accept_module = false;
  void add_to(CLI::App& app);
};

/// A loaded program with the sources and diagnostics it was compiled with.
struct Loaded {
  SourceManager sources;
  Diagnostics diagnostics;
  std::optional<ir::Program> program;
};

/// Reads and compiles one .mpg file; prints its diagnostics on stderr. `program` is empty on
/// errors. `use NAME` searches frontend::module_search_path (the grammar's folder,
/// --module-path, MPG_MODULE_PATH), then mpg::stdlib.
Loaded load_program(const std::string& path, const CompileFlags& flags);
/// Prints a Loaded's diagnostics to stderr (with color when stderr is a terminal).
void print_diagnostics(const Loaded& loaded);

/// --max-memory SIZE of the commands that parse demonstrations: the chart memory budget of one
/// demonstration (grammar::set_memory_budget; K, M, G suffixes are powers of 1024; 0: none).
struct MemoryFlag {
  std::size_t bytes = 0;
  void add_to(CLI::App& app);
  /// Sets the engine's budget to the flag (or to its default when the flag is absent).
  void apply() const;
  /// "needs more chart memory than the budget of N MiB (--max-memory)".
  [[nodiscard]] static std::string over_budget(std::size_t terminals);
};

/// Prints "mpgc COMMAND: error: MESSAGE" on stderr.
void print_command_error(std::string_view command, std::string_view message);

// read_file and write_file_atomic (the one writer of outputs) are util/files.hpp's, shared with
// the Python module and the tools.

/// After parsing: when an output flag of the chosen subcommand (-o, --trace, --plot, --dot, …)
/// names the standard output (`-`, /dev/stdout), the command's own printout goes to stderr and
/// that output alone to the original standard output, so that it can be piped. Two such flags
/// are a usage error. Returns the exit code to stop with, or kExitOk to go on.
int route_standard_output(CLI::App& root);

/// Adds `--max-errors N` to every subcommand: at most N errors are printed (0: all), then
/// "... and M more errors" (Diagnostics::set_default_max_errors).
void add_max_errors_option(CLI::App& app);

/// Makes every number flag of every subcommand take a number it can mean. An integer flag
/// (CLI11's type names UINT and INT, and `--max-errors`) takes a plain decimal number in its
/// type's range: CLI11 2.1 reads them with strtoull/strtoll in base 0, so "-1" wraps to
/// 2^64 - 1, a number past 2^64 saturates, "010" is octal and "0x10" hexadecimal; each of these
/// is a usage error naming the flag (leading zeros are read as decimal). A FLOAT flag takes a
/// finite number: "nan" passes CLI11's range checks, and "inf" fails them with a 309-digit bound.
void add_number_checks(CLI::App& app);

// One registrar per subcommand family, each in its own cmd_*.cpp.
void add_check_command(Registry& registry);
void add_fmt_command(Registry& registry);
void add_compile_command(Registry& registry);
void add_pcfg_commands(Registry& registry);  ///< parse, sample, fit (cmd_pcfg.cpp)
void add_promp_command(Registry& registry);
void add_induce_commands(Registry& registry);  ///< induce, score (cmd_induce.cpp)
void add_run_command(Registry& registry);      ///< run (cmd_run.cpp)
void add_report_command(Registry& registry);   ///< report (cmd_report.cpp)
void add_lsp_command(Registry& registry);      ///< lsp (cmd_lsp.cpp)
void add_segment_command(Registry& registry);  ///< segment (cmd_segment.cpp)

}  // namespace mpg::cli
