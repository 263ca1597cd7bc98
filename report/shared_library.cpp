// SPDX-License-Identifier: Apache-2.0
// dlopen and dlsym for the plotting libraries (report/shared_library.hpp), with the loader's
// message in the error.
#include "report/shared_library.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

namespace mpg::report {

namespace {

std::string loader_message() {
  const char* message = dlerror();
  return message ? message : "unknown error";
}

}  // namespace

void* open_shared_library(const char* soname, const char* purpose) {
  void* library = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (!library)
    throw MissingLibrary(
        fmt::format("{} needs {}, which cannot be loaded: {}", purpose, soname, loader_message()));
  return library;
}

void* shared_library_symbol(void* library, const char* soname, const char* name) {
  dlerror();  // clears an earlier message: dlsym may return null for a defined symbol
  void* address = dlsym(library, name);
  if (!address)
    throw MissingLibrary(fmt::format("{} has no function {}: {}", soname, name, loader_message()));
  return address;
}

}  // namespace mpg::report
