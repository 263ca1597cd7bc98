// SPDX-License-Identifier: Apache-2.0
// `mpgc lsp`: a Language Server Protocol server on stdin/stdout (tools/). The analysis lives in
// ide/; this subcommand only starts the transport (lsp_transport.cpp) and the server loop.
#include <unistd.h>
#include <csignal>

#include "tools/mpgc/driver.hpp"
#include "tools/mpgc/lsp_server.hpp"

namespace mpg::cli {

void add_lsp_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand(
      "lsp", "Language server on stdin/stdout (JSON-RPC, LSP 3.17) for editors");
  cmd->callback([&registry] {
    registry.action = [] {
      // A client that goes away closes the pipe: writes then fail instead of killing the server.
      std::signal(SIGPIPE, SIG_IGN);
      auto inbox = std::make_shared<lsp::Inbox>();
      lsp::start_reader(inbox, STDIN_FILENO);
      try {
        return lsp::Server(inbox).run();
      } catch (const lsp::OutputClosed&) {
        return 1;
      }
    };
  });
}

}  // namespace mpg::cli
