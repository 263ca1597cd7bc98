// SPDX-License-Identifier: Apache-2.0
// Round trips over every example (frontend/ + ir/): parse → print → parse gives the same IR,
// fmt is idempotent, and the expanded form is a fixed point that checks on its own.
#include <catch2/catch.hpp>
#include <filesystem>

#include "compile_helper.hpp"
#include "ir/printer.hpp"

using namespace mpg;

namespace {
std::vector<std::filesystem::path> example_grammars() {
  std::vector<std::filesystem::path> out;
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(test::source_dir() / "examples"))
    if (e.path().extension() == ".mpg") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("every example checks, prints canonically and round-trips") {
  auto files = example_grammars();
  REQUIRE(files.size() >= 6);
  for (const auto& f : files) {
    INFO(f.string());
    std::string text = test::read(f);
    auto first = test::compile(text, f.filename().string());
    INFO(first->messages());
    REQUIRE(first->program);
    CHECK(first->diagnostics.all().empty());
    std::string printed = ir::print_mpg(*first->program);
    CHECK(printed == text);  // the examples are kept in canonical form
    auto second = test::compile(printed, f.filename().string());
    REQUIRE(second->program);
    CHECK(second->program->grammar == first->program->grammar);
    CHECK(ir::print_json(*second->program) == ir::print_json(*first->program));
    CHECK(ir::print_mpg(*second->program) == printed);

    ir::PrintOptions expand;
    expand.expand = true;
    std::string expanded = ir::print_mpg(*first->program, expand);
    auto standalone = test::compile(expanded, "expanded.mpg");
    INFO(standalone->messages());
    REQUIRE(standalone->program);
    CHECK(standalone->program->uses.empty());
    CHECK(ir::print_mpg(*standalone->program, expand) == expanded);
    CHECK(ir::print_json(*standalone->program, expand) == ir::print_json(*first->program, expand));
  }
}

TEST_CASE("comments survive formatting and formatting is idempotent") {
  std::string text =
      "grammar c // name\n// before terminals\nterminal a,b\nstart S\n"
      "S -> a (0.5) // first\n  /* second */ | b (0.5)\n// the end\n";
  auto once = test::compile(text);
  REQUIRE(once->program);
  std::string printed = ir::print_mpg(*once->program);
  for (const char* c : {"// name", "// before terminals", "// first", "/* second */", "// the end"})
    CHECK(printed.find(c) != std::string::npos);
  auto twice = test::compile(printed);
  REQUIRE(twice->program);
  CHECK(ir::print_mpg(*twice->program) == printed);
}
