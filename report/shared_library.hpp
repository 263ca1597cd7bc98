// SPDX-License-Identifier: Apache-2.0
// The plotting libraries (report/): cairo (plot.cpp) and Graphviz's libgvc and libcgraph
// (graph.cpp) are opened with dlopen at the first figure, not linked, so that a command without
// a figure (`mpgc check`, `parse`, `fit`, `run` without --plot) maps neither them nor the two
// dozen libraries they pull in (X11, fontconfig, freetype, …). Each file takes its functions by
// name into pointers of the types its headers declare, so a signature cannot drift.
#pragma once

#include <bit>
#include <stdexcept>
#include <string>

namespace mpg::report {

/// A plotting library (or one of its functions) that cannot be loaded. The message says what
/// needed it, which library and why: "drawing a figure needs libcairo.so.2, which cannot be
/// loaded: libcairo.so.2: cannot open shared object file: No such file or directory".
struct MissingLibrary : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Opens the shared library `soname` with dlopen (resolving every symbol now, none made global)
/// and keeps it for the process; opening it again returns the same handle. `purpose` names
/// what needs it ("drawing a figure"). Throws MissingLibrary if the loader cannot open it.
void* open_shared_library(const char* soname, const char* purpose);

/// The address of the function `name` in `library` (opened as `soname`); throws MissingLibrary
/// if it has none.
void* shared_library_symbol(void* library, const char* soname, const char* name);

/// The function `name` of `library`, as a pointer of type F.
template <typename F>
F shared_library_function(void* library, const char* soname, const char* name) {
  return std::bit_cast<F>(shared_library_symbol(library, soname, name));
}

}  // namespace mpg::report
