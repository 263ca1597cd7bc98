// `mpgc check FILE…`: parse and check grammars, report every diagnostic (tools/).
#include "tools/mpgc/driver.hpp"

namespace mpg::cli {

void add_check_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand("check", "Parse and check .mpg files; report every "
                                                    "error and warning");
  struct Options {
    std::vector<std::string> files;
    CompileFlags flags;
  };
  auto opts = std::make_shared<Options>();
  cmd->add_option("FILE", opts->files, "Grammar files")->required();
  opts->flags.add_to(*cmd);
  cmd->callback([opts, &registry] {
    registry.action = [opts] {
      int status = kExitOk;
      for (const std::string& f : opts->files)
        if (!load_program(f, opts->flags).program) status = kExitDiagnostics;
      return status;
    };
  });
}

}  // namespace mpg::cli
