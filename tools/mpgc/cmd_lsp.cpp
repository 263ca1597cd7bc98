// SPDX-License-Identifier: Apache-2.0
// `mpgc lsp`: the language server (mpg::lsp, ide/lsp/) on stdin and stdout.
#include <unistd.h>
#include <csignal>

#include "ide/lsp/server.hpp"
#include "tools/mpgc/driver.hpp"

namespace mpg::cli {

void add_lsp_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand(
      "lsp", "Language server on stdin/stdout (JSON-RPC, LSP 3.17) for editors");
  cmd->callback([&registry] {
    registry.action = [] {
      // A client that goes away closes the pipe: writes then fail instead of killing the server.
      std::signal(SIGPIPE, SIG_IGN);
      return lsp::serve(STDIN_FILENO, STDOUT_FILENO);
    };
  });
}

}  // namespace mpg::cli
