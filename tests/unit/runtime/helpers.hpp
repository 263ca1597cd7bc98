// SPDX-License-Identifier: Apache-2.0
// Shared helpers of the runtime tests (tests/unit/runtime/): compile a grammar text, load an
// example library, lower and run.
#pragma once

#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "frontend/frontend.hpp"
#include "runtime/output.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/runtime.hpp"
#include "stdlib/stdlib.hpp"
#include "util/files.hpp"

namespace mpg::test {

/// A compiled and lowered program with everything it points into.
struct Compiled {
  SourceManager sources;
  std::optional<ir::Program> program;
  std::optional<promp::Library> library;
  std::optional<runtime::Executable> exe;
  std::string errors;
};

inline std::unique_ptr<Compiled> compile(const std::string& text,
                                         const std::string& library_path = {}) {
  auto c = std::make_unique<Compiled>();
  Diagnostics d;
  frontend::CompileOptions opts;
  opts.resolve_module = stdlib::find_module;
  opts.module_names = stdlib::module_names();
  c->program = frontend::compile_text(c->sources, "test.mpg", text, opts, d);
  if (!library_path.empty()) {
    auto lib = promp::load_library(library_path);
    if (!lib) throw std::runtime_error(lib.error());
    c->library = std::move(lib.value());
  }
  if (c->program) c->exe = runtime::lower(*c->program, c->library ? &*c->library : nullptr, d);
  std::ostringstream out;
  d.print(out, c->sources);
  c->errors = out.str();
  return c;
}

inline std::string read_example(const std::string& rel) {
  std::string error;
  auto t = read_file(std::string(MPG_SOURCE_DIR) + "/" + rel, error);
  if (!t) throw std::runtime_error(error);
  return std::move(*t);
}

}  // namespace mpg::test
