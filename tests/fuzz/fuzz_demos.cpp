// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the demonstrations reader (ir/demos.hpp), interning unknown words and
// against a fixed table. Checks that every word's range (ir::word_range) lies in the text and
// that a word read back from its range is the symbol it was read as.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ir/demos.hpp"
#include "ir/names.hpp"
#include "tests/fuzz/fuzz_checks.hpp"

namespace {

void check_ranges(const mpg::SourceManager& sources, const mpg::ir::Demonstrations& d,
                  const mpg::ir::SymbolTable& symbols, const std::string& text) {
  if (d.ranges.size() != d.sequences.size())
    mpg::fuzz::violated("one range per demonstration", text);
  for (std::size_t i = 0; i < d.sequences.size(); ++i)
    for (std::size_t k = 0; k < d.sequences[i].size(); ++k) {
      const mpg::SourceRange r = mpg::ir::word_range(sources, d.ranges[i], k);
      if (r.begin >= r.end || r.end > text.size())
        mpg::fuzz::violated("word range in the text", text);
      const std::string written = text.substr(r.begin, r.end - r.begin);
      const std::string name =
          written.front() == '\'' ? mpg::ir::unquote_name(written).value_or("") : written;
      if (symbols.name(d.sequences[i][k]) != name) mpg::fuzz::violated("word is its symbol", text);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static mpg::fuzz::ValidCounter counter("demos: read against {a, b, pick-far}");
  const std::string text(reinterpret_cast<const char*>(data), size);
  mpg::SourceManager sources;
  const mpg::FileId file = sources.add("fuzz.txt", text);
  {
    mpg::ir::SymbolTable symbols;
    mpg::Diagnostics diagnostics;
    const auto d = mpg::ir::read_demonstrations(sources, file, symbols, diagnostics,
                                                mpg::ir::UnknownWords::intern);
    if (d) check_ranges(sources, *d, symbols, text);
  }
  mpg::ir::SymbolTable fixed;
  for (const char* t : {"a", "b", "pick-far"}) fixed.intern(t, mpg::ir::SymbolKind::Terminal);
  fixed.intern("S", mpg::ir::SymbolKind::NonTerminal);
  mpg::Diagnostics diagnostics;
  const auto d = mpg::ir::read_demonstrations(sources, file, std::as_const(fixed), diagnostics);
  if (d) check_ranges(sources, *d, fixed, text);
  counter.add(d.has_value());
  return 0;
}
