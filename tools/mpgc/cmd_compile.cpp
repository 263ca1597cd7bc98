// SPDX-License-Identifier: Apache-2.0
// `mpgc compile FILE [--expand] --emit mpg|json|dot [-o OUT]`: dump a stage of the IR (tools/).
#include <iostream>

#include "ir/printer.hpp"
#include "tools/mpgc/driver.hpp"

namespace mpg::cli {

void add_compile_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand(
      "compile", "Compile a grammar and print its IR as .mpg, JSON or Graphviz dot");
  struct Options {
    std::string file;
    std::string emit = "mpg";
    std::string output;
    bool expand = false;
    CompileFlags flags;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("FILE", opts->file, "Grammar file")->required();
  cmd->add_option("--emit", opts->emit, "Output form")
      ->check(CLI::IsMember({"mpg", "json", "dot"}))
      ->capture_default_str();
  cmd->add_flag("--expand", opts->expand,
                "Apply the attribute schemes and inline the modules: a standalone program");
  cmd->add_option("-o,--output", opts->output,
                  "Write to this file instead of stdout (a symlink is followed to its target)");
  opts->flags.add_to(*cmd);
  cmd->callback([opts, &registry] {
    registry.action = [opts] {
      Loaded loaded = load_program(opts->file, opts->flags);
      if (!loaded.program) return kExitDiagnostics;
      ir::PrintOptions print;
      print.expand = opts->expand;
      std::string text = opts->emit == "json"  ? ir::print_json(*loaded.program, print)
                         : opts->emit == "dot" ? ir::print_dot(*loaded.program)
                                               : ir::print_mpg(*loaded.program, print);
      if (opts->output.empty()) {
        std::cout << text;
        return kExitOk;
      }
      std::string error;
      if (!write_file_atomic(opts->output, text, error)) {
        print_command_error("compile", error);
        return kExitDiagnostics;
      }
      return kExitOk;
    };
  });
}

}  // namespace mpg::cli
