// SPDX-License-Identifier: Apache-2.0
// Shared driver plumbing (tools/): loading grammars with diagnostics, reading and atomically
// writing files, the warning flags every grammar-reading subcommand accepts.
#include "tools/mpgc/driver.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "grammar/earley.hpp"
#include "stdlib/stdlib.hpp"

namespace mpg::cli {

void CompileFlags::add_to(CLI::App& app) {
  app.add_option("-W", no_warnings,
                 "-Wno-NAME disables warning NAME (unreachable, renormalized, endless-recursion, "
                 "library, dead-assignment, scheme-overwrite); -Werror makes warnings errors")
      ->type_name("FLAG")
      ->allow_extra_args(false);
  app.add_flag("-w", no_warnings_at_all, "Disable all warnings");
  app.add_option("--module-path", module_path,
                 "A folder searched for `use NAME` (NAME.mpg) after the grammar's own folder and "
                 "before MPG_MODULE_PATH and the built-in modules (repeatable)")
      ->type_name("DIR");
  app.add_flag("--renormalize", renormalize,
               "Rescale each rule's probabilities to sum to 1 instead of reporting an error");
}

int route_standard_output(CLI::App& root) {
  // Every flag of a subcommand that names a file it writes.
  constexpr std::array kOutputFlags = {
      "--output", "--trace", "--plot",   "--plot-tree",  "--plot-psi",
      "--dot",    "--log",   "--report", "--trajectory", "--joint-trajectory"};
  CLI::App* app = &root;
  while (!app->get_subcommands().empty()) app = app->get_subcommands().front();
  std::vector<std::string> to_stdout;
  for (const char* name : kOutputFlags) {
    const CLI::Option* option = app->get_option_no_throw(name);
    if (option == nullptr || option->count() == 0) continue;
    if (is_standard_output(option->as<std::string>())) to_stdout.emplace_back(name);
  }
  if (to_stdout.empty()) return kExitOk;
  std::string command = app->get_name();
  if (app->get_parent() != nullptr && app->get_parent() != &root)
    command = app->get_parent()->get_name() + " " + command;
  if (to_stdout.size() > 1) {
    print_command_error(command, fmt::format("{} write to the standard output; only one output can",
                                             fmt::join(to_stdout, " and ")));
    return kExitUsage;
  }
  std::fflush(stdout);
  const int original = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
  if (original < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    print_command_error(command,
                        fmt::format("cannot move the standard output: {}", std::strerror(errno)));
    return kExitDiagnostics;
  }
  set_standard_output(original);
  return kExitOk;
}

void add_max_errors_option(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({})) {
    if (!sub->get_subcommands({}).empty()) {
      add_max_errors_option(*sub);
      continue;
    }
    sub->add_option_function<std::size_t>(
           "--max-errors", [](std::size_t n) { Diagnostics::set_default_max_errors(n); },
           fmt::format("Print at most N diagnostics, errors first, then what was hidden; 0 prints "
                       "all (default {})",
                       Diagnostics::kDefaultMaxErrors))
        ->type_name("N");
  }
}

namespace {

/// A decimal integer, '-' allowed when `is_signed`, in the range of a 64-bit integer; leading
/// zeros are dropped so that CLI11's base-0 conversion reads it as decimal.
CLI::Validator decimal_integer(bool is_signed) {
  return {[is_signed](std::string& text) -> std::string {
            const bool minus = is_signed && text.starts_with('-');
            const std::string_view digits = std::string_view(text).substr(minus ? 1 : 0);
            if (digits.empty() || !std::all_of(digits.begin(), digits.end(),
                                               [](char c) { return c >= '0' && c <= '9'; }))
              return fmt::format("'{}' is not {}", text,
                                 is_signed ? "a whole number" : "a whole number >= 0");
            errno = 0;
            if (minus) {
              (void)std::strtoll(text.c_str(), nullptr, 10);
            } else {
              (void)std::strtoull(text.c_str(), nullptr, 10);
            }
            if (errno == ERANGE) return fmt::format("'{}' is out of range", text);
            const std::size_t first = digits.find_first_not_of('0');
            const std::string_view kept = first == std::string_view::npos
                                              ? digits.substr(digits.size() - 1)
                                              : digits.substr(first);
            text = (minus ? "-" : "") + std::string(kept);
            return {};
          },
          ""};
}

/// A finite number: CLI11 reads "nan" and "inf" as numbers, and a range check lets NaN pass.
CLI::Validator finite_number() {
  return {[](std::string& text) -> std::string {
            char* end = nullptr;
            const double x = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end != '\0')
              return fmt::format("'{}' is not a number", text);
            return std::isfinite(x) ? std::string()
                                    : fmt::format("'{}' is not a finite number", text);
          },
          ""};
}

}  // namespace

void add_number_checks(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_expected_min() == 0) continue;     // a flag without a value
    const std::string full = option->get_type_name();  // "UINT:INT in [1 - 1024]"
    const std::string type = full.substr(0, full.find(':'));
    if (type == "UINT" || type == "INT" || option->get_name() == "--max-errors")
      option->transform(decimal_integer(type == "INT"));
    else if (type == "FLOAT")
      option->transform(finite_number());
  }
  for (CLI::App* sub : app.get_subcommands({})) add_number_checks(*sub);
}

void MemoryFlag::add_to(CLI::App& app) {
  bytes = grammar::default_memory_budget();
  app.add_option("--max-memory", bytes,
                 "Chart memory budget of one demonstration; a longer one is refused (default: "
                 "half of physical memory over the cores)")
      ->transform(CLI::AsSizeValue(false))
      ->type_name("SIZE")
      ->capture_default_str();
}

void MemoryFlag::apply() const {
  grammar::set_memory_budget(bytes);
}

std::string MemoryFlag::over_budget(std::size_t terminals) {
  return fmt::format(
      "demonstration of {} terminals needs more chart memory than the budget of "
      "{} MiB (--max-memory)",
      terminals, grammar::memory_budget() >> 20);
}

void print_command_error(std::string_view command, std::string_view message) {
  std::fputs(fmt::format("mpgc {}: error: {}\n", command, message).c_str(), stderr);
}

Loaded load_program(const std::string& path, const CompileFlags& flags) {
  Loaded loaded;
  for (const std::string& w : flags.no_warnings) {
    if (w == "error") {
      loaded.diagnostics.set_warnings_as_errors(true);
      continue;
    }
    std::string_view name = w;
    if (name.starts_with("no-")) name.remove_prefix(3);
    Warning kind = warning_from_name(name);
    if (kind == Warning::Count) {
      loaded.diagnostics.error({}, fmt::format("unknown warning flag '-W{}'", w));
      print_diagnostics(loaded);
      return loaded;
    }
    if (w.starts_with("no-")) loaded.diagnostics.disable(kind);
  }
  if (flags.no_warnings_at_all) loaded.diagnostics.disable_all_warnings();
  std::string error;
  auto text = read_file(path, error);
  if (!text) {
    loaded.diagnostics.error({}, error);
    print_diagnostics(loaded);
    return loaded;
  }
  frontend::CompileOptions options;
  options.resolve_module = stdlib::find_module;
  options.module_names = stdlib::module_names();
  options.module_path = frontend::module_search_path(path, flags.module_path);
  options.renormalize = flags.renormalize;
  options.accept_module = flags.accept_module;
  loaded.program =
      frontend::compile_text(loaded.sources, path, std::move(*text), options, loaded.diagnostics);
  print_diagnostics(loaded);
  return loaded;
}

void print_diagnostics(const Loaded& loaded) {
  if (loaded.diagnostics.all().empty()) return;
  std::ostringstream out;
  loaded.diagnostics.print(out, loaded.sources, ::isatty(STDERR_FILENO) != 0);
  std::cerr << out.str();
  std::cerr.flush();
}

}  // namespace mpg::cli
