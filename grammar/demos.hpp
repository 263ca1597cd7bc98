// The demonstrations file reader of the PCFG engine (grammar/): one demonstration per line,
// terminals separated by white space, `#` comments, blank lines ignored (docs/pcfg.md). Errors go
// to mpg::Diagnostics at file:line:col, like every other stage.
#pragma once

#include <optional>
#include <vector>

#include "grammar/corpus.hpp"
#include "ir/diagnostics.hpp"
#include "ir/grammar.hpp"
#include "ir/source.hpp"

namespace mpg::grammar {

/// The demonstrations of one file, in file order (a repeated line is a repeated demonstration).
struct Demonstrations {
  std::vector<Sequence> sequences;
  std::vector<SourceRange> ranges;  ///< each demonstration's text, first to last terminal
  std::vector<std::uint32_t> lines;  ///< each demonstration's 1-based line
  std::vector<std::vector<SourceRange>> words;  ///< each terminal's text, per demonstration

  /// The multiset of the demonstrations.
  [[nodiscard]] Corpus corpus() const { return Corpus::from(sequences); }
};

/// Reads file `file` of `sources`. A word that is not a terminal of `symbols` is an error at its
/// position ("unknown terminal 'x'"); every line is checked, so all such errors are reported.
/// Returns nullopt when an error was reported.
std::optional<Demonstrations> read_demonstrations(const SourceManager& sources, FileId file,
                                                  const ir::SymbolTable& symbols,
                                                  Diagnostics& diagnostics);

}  // namespace mpg::grammar
