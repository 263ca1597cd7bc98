// SPDX-License-Identifier: Apache-2.0
// Demonstrations as primitive indices (runtime/promp/), read by the one reader, ir/demos.hpp.
#include "runtime/promp/demos.hpp"

#include <sstream>

#include "ir/demos.hpp"
#include "ir/diagnostics.hpp"

namespace mpg::promp {

Expected<std::vector<std::vector<int>>> read_demos(std::string_view text,
                                                   const std::vector<std::string>& names,
                                                   std::string_view filename) {
  // Primitives interned in order, so symbol ids are primitive indices.
  ir::SymbolTable symbols;
  for (const std::string& n : names) symbols.intern(n, ir::SymbolKind::Terminal);
  SourceManager sources;
  FileId file = sources.add(std::string(filename), std::string(text));
  Diagnostics diagnostics;
  auto demos = ir::read_demonstrations(sources, file, symbols, diagnostics);
  if (!demos) {
    std::string message;
    for (const Diagnostic& d : diagnostics.all()) {
      if (!message.empty()) message += "\n";
      message += format_position(sources, d.range) + ": " + d.message;
    }
    return make_error(std::move(message));
  }
  std::vector<std::vector<int>> out;
  for (const auto& sequence : demos->sequences) out.emplace_back(sequence.begin(), sequence.end());
  return out;
}

}  // namespace mpg::promp
