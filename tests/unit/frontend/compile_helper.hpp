// SPDX-License-Identifier: Apache-2.0
// Test helpers for the front end: compile a text or a file and keep its diagnostics printable.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "frontend/frontend.hpp"
#include "stdlib/stdlib.hpp"

namespace mpg::test {

struct Compiled {
  SourceManager sources;
  Diagnostics diagnostics;
  std::optional<ir::Program> program;
  std::string messages() const {
    std::ostringstream out;
    diagnostics.print(out, sources);
    return out.str();
  }
};

inline std::unique_ptr<Compiled> compile(std::string text, std::string name = "test.mpg") {
  auto c = std::make_unique<Compiled>();
  frontend::CompileOptions options;
  options.resolve_module = stdlib::find_module;
  options.module_names = stdlib::module_names();
  c->program =
      frontend::compile_text(c->sources, std::move(name), std::move(text), options, c->diagnostics);
  return c;
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::filesystem::path source_dir() {
  return MPG_SOURCE_DIR;
}

}  // namespace mpg::test
