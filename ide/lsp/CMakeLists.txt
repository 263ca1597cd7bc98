# SPDX-License-Identifier: Apache-2.0
# ide/lsp/: the language server as a library (mpg::lsp): the LSP base protocol (framing, a
# reader thread) and the server over ide::Analysis. `mpgc lsp` runs lsp::serve on stdio.
find_package(Threads REQUIRED)
mpg_add_library(lsp
  SOURCES transport.cpp server.cpp features.cpp
  DEPS mpg::ide nlohmann_json::nlohmann_json
  PRIVATE_DEPS mpg::stdlib fmt::fmt Threads::Threads)
