// SPDX-License-Identifier: Apache-2.0
// `mpgc fmt [--check | -i] FILE…`: print grammars in canonical form (tools/).
#include <fmt/format.h>
#include <iostream>

#include "ir/printer.hpp"
#include "tools/mpgc/driver.hpp"

namespace mpg::cli {

void add_fmt_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand(
      "fmt", "Print .mpg files in canonical form (to stdout, or in place with -i)");
  struct Options {
    std::vector<std::string> files;
    bool check = false;
    bool in_place = false;
    CompileFlags flags;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("FILE", opts->files, "Grammar or module files")->required();
  auto* check = cmd->add_flag("--check", opts->check,
                              "Print nothing; exit 1 and name each file that is not canonical");
  cmd->add_flag("-i,--in-place", opts->in_place, "Rewrite each file in place")->excludes(check);
  opts->flags.add_to(*cmd);
  opts->flags.accept_module = true;
  cmd->callback([opts, &registry] {
    registry.action = [opts] {
      int status = kExitOk;
      for (const std::string& f : opts->files) {
        Loaded loaded = load_program(f, opts->flags);
        if (!loaded.program) {
          status = kExitDiagnostics;
          continue;
        }
        std::string text = ir::print_mpg(*loaded.program);
        const std::string& original = loaded.sources.file(0).text();
        if (opts->check) {
          if (text != original) {
            std::cerr << fmt::format("{}: not in canonical form (run 'mpgc fmt -i {}')\n", f, f);
            status = kExitDiagnostics;
          }
        } else if (opts->in_place) {
          std::string error;
          if (text != original && !write_file_atomic(f, text, error, Replace::existing)) {
            print_command_error("fmt", error);
            status = kExitDiagnostics;
          }
        } else {
          std::cout << text;
        }
      }
      return status;
    };
  });
}

}  // namespace mpg::cli
