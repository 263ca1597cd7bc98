// SPDX-License-Identifier: Apache-2.0
// Builds a printable ir::Program around a bare grammar structure (ir/): what the inducer and
// `mpgc fit` emit. The result has no statements of its own; with `use sequencing` the schemes
// come back when the printed text is compiled again.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ir/program.hpp"

namespace mpg::ir {

/// What goes around the rules of an emitted program.
struct ProgramSkeleton {
  std::string name = "induced";        ///< `grammar NAME`
  std::vector<std::string> uses;       ///< `use NAME` lines, e.g. {"sequencing"}
  std::optional<std::string> library;  ///< `library "…"`
  /// Terminal ↦ its `keywords` (needs a module that declares the attribute, i.e. sequencing).
  std::map<std::string, std::vector<std::string>> keywords;
};

/// A program with every terminal of `symbols` declared (grouped by keyword set), the start
/// symbol, and the rules of `grammar` in order. Print it with print_mpg.
Program make_program(const SymbolTable& symbols, const Grammar& grammar,
                     const ProgramSkeleton& skeleton);

/// Terminal ↦ its `keywords` as `program` declares them (`terminal a, b { keywords = […] }`,
/// string literals), the form ProgramSkeleton::keywords takes; terminals without keywords are
/// left out.
std::map<std::string, std::vector<std::string>> terminal_keywords(const Program& program);

}  // namespace mpg::ir
