// SPDX-License-Identifier: Apache-2.0
// Round trips over every example (frontend/ + ir/): parse → print → parse gives the same IR,
// fmt is idempotent, and the expanded form is a fixed point that checks on its own.
#include <fmt/format.h>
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

TEST_CASE("long terminal lists and productions wrap within 100 columns and read back") {
  // 40 terminals of 10 characters on one line (479 columns) and a production of all of them,
  // with keywords and a grouped repetition in a second production.
  std::string names, rhs;
  for (int i = 0; i < 40; ++i) {
    const std::string name = fmt::format("primitive{}", i);
    names += (i ? ", " : "") + name;
    rhs += (i ? " " : "") + name;
  }
  const std::string text = "grammar w\nuse sequencing\nterminal " + names +
                           " { keywords = [\"part\", \"slot\"] }\nstart S\nS -> " + rhs +
                           " (0.5)\n  | (primitive1 primitive2 | primitive3)+ " + rhs + " (0.5)\n";
  auto once = test::compile(text);
  INFO(once->messages());
  REQUIRE(once->program);
  const std::string printed = ir::print_mpg(*once->program);
  INFO(printed);
  std::size_t lines = 0;
  for (std::size_t at = 0, end = 0; at < printed.size(); at = end + 1, ++lines) {
    end = printed.find('\n', at);
    CHECK(end - at <= 100);
  }
  CHECK(lines > 10);
  // The same program read back, and a fixed point; no name is split.
  auto twice = test::compile(printed);
  REQUIRE(twice->program);
  CHECK(twice->program->grammar == once->program->grammar);
  CHECK(ir::print_json(*twice->program) == ir::print_json(*once->program));
  CHECK(ir::print_mpg(*twice->program) == printed);
  for (int i = 0; i < 40; ++i)
    CHECK(printed.find(fmt::format("primitive{}", i)) != std::string::npos);
}
