// SPDX-License-Identifier: Apache-2.0
// mpgc: the command-line driver. Registers every subcommand, parses flags, runs one action.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "report/shared_library.hpp"
#include "tools/mpgc/driver.hpp"

namespace {

/// "mpgc promp learn": the root and the subcommands parsed below it.
std::string command_path(const CLI::App& root) {
  std::string command = root.get_name();
  for (const CLI::App* at = &root; at;) {
    const std::vector<CLI::App*> parsed = at->get_subcommands();
    at = parsed.empty() ? nullptr : parsed.front();
    if (at) command += " " + at->get_name();
  }
  return command;
}

}  // namespace

// What the registration throws (CLI11's ConstructionError, bad_alloc) is a programming error,
// for which std::terminate is the right end.
// NOLINTNEXTLINE(bugprone-exception-escape)
int main(int argc, char** argv) {
  using namespace mpg::cli;
  CLI::App app{"mpgc: compile, analyse, learn and run movement primitive grammars (.mpg)", "mpgc"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "mpgc " MPG_VERSION);
  Action action;
  Registry registry{app, action};
  add_check_command(registry);
  add_fmt_command(registry);
  add_compile_command(registry);
  add_pcfg_commands(registry);
  add_promp_command(registry);
  add_segment_command(registry);
  add_induce_commands(registry);
  add_run_command(registry);
  add_report_command(registry);
  add_lsp_command(registry);
  // Further subcommand families register here (one line each).
  add_max_errors_option(app);
  add_number_checks(app);
  // A usage error names the subcommand it belongs to: "mpgc induce: --demos is required".
  app.failure_message([](const CLI::App* root, const CLI::Error& e) {
    const std::string command = command_path(*root);
    return fmt::format("{}: {}\nRun '{} --help' for more information.\n", command, e.what(),
                       command);
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  if (!action) return kExitUsage;
  mpg::Diagnostics::set_origin(command_path(app));
  if (const int code = route_standard_output(app); code != kExitOk) return code;
  try {
    return action();
  } catch (const mpg::report::MissingLibrary& e) {  // a figure without cairo or Graphviz
    std::fputs(fmt::format("mpgc: {}\n", e.what()).c_str(), stderr);
    return kExitDiagnostics;
  } catch (const std::exception& e) {
    std::fputs(fmt::format("mpgc: internal error: {}\n", e.what()).c_str(), stderr);
    return 70;
  }
}
