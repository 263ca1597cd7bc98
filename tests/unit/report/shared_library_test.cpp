// SPDX-License-Identifier: Apache-2.0
// Unit tests of report/shared_library.hpp: a library that cannot be opened and a function a
// library lacks give MissingLibrary with the names in the message; a function taken from a
// library the process has anyway (libm) computes what the header's declaration does.
#include <catch2/catch.hpp>
#include <string>

#include "report/shared_library.hpp"

using namespace mpg::report;

TEST_CASE("a library that cannot be loaded is a MissingLibrary naming it and its purpose") {
  try {
    open_shared_library("libmpg-no-such-library.so.0", "drawing a test");
    FAIL("opened a library that does not exist");
  } catch (const MissingLibrary& e) {
    const std::string message = e.what();
    CHECK(message.starts_with(
        "drawing a test needs libmpg-no-such-library.so.0, which cannot be loaded: "));
    CHECK(message.find("No such file") != std::string::npos);  // the loader's own reason
  }
}

TEST_CASE("a function is taken by name, with the type of its declaration") {
  void* libm = open_shared_library("libm.so.6", "a test");
  REQUIRE(libm != nullptr);
  CHECK(open_shared_library("libm.so.6", "a test") == libm);  // the same handle again
  using Hypot = double (*)(double, double);
  const auto hypot = shared_library_function<Hypot>(libm, "libm.so.6", "hypot");
  CHECK(hypot(3.0, 4.0) == 5.0);
  CHECK(hypot(5.0, 12.0) == 13.0);
  try {
    shared_library_symbol(libm, "libm.so.6", "mpg_no_such_function");
    FAIL("found a function that does not exist");
  } catch (const MissingLibrary& e) {
    CHECK(std::string(e.what()).starts_with("libm.so.6 has no function mpg_no_such_function: "));
  }
}
