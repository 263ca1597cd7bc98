// SPDX-License-Identifier: Apache-2.0
// The ProMP library a grammar runs with (runtime/): path resolution relative to the grammar,
// and load errors as diagnostics at the `library` line.
#include "runtime/library_use.hpp"

#include <fmt/format.h>
#include <filesystem>

namespace mpg::runtime {

ProgramLibrary load_program_library(const ir::Program& program, const std::string& grammar_path,
                                    const std::string& override_path, Diagnostics& diagnostics,
                                    bool missing_is_warning) {
  namespace fs = std::filesystem;
  ProgramLibrary out;
  SourceRange at;  // the library line, when the path comes from it
  if (!override_path.empty()) {
    out.path = override_path;
  } else if (program.library) {
    out.path =
        (fs::path(grammar_path).parent_path() / *program.library).lexically_normal().string();
    at = program.library_range;
  } else {
    return out;
  }
  std::error_code ec;
  if (!fs::exists(out.path, ec)) {
    std::string message = at.valid() ? fmt::format("library file '{}' not found (looked for '{}')",
                                                   *program.library, out.path)
                                     : fmt::format("library file '{}' not found", out.path);
    if (missing_is_warning) {
      diagnostics.warning(Warning::Library, at, message + "; checking the grammar alone");
    } else {
      diagnostics.error(at, message);
      out.failed = true;
    }
    return out;
  }
  auto lib = promp::load_library(out.path);
  if (!lib) {
    diagnostics.error(
        at, at.valid() ? fmt::format("the library does not load: {}", lib.error()) : lib.error());
    out.failed = true;
    return out;
  }
  out.library = std::move(lib.value());
  return out;
}

}  // namespace mpg::runtime
