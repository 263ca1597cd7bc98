// SPDX-License-Identifier: Apache-2.0
// The one reader of demonstrations files (ir/, a shared format): one demonstration per line,
// terminals separated by white space, `#` comments, blank lines ignored (docs/pcfg.md). Used by
// the PCFG engine, the inducer, the ProMP library and the driver. Errors go to mpg::Diagnostics
// at file:line:col, like every other stage. One pass over the text, no copies of it: the words
// are looked up as string views, and each demonstration keeps only the range of its text.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "ir/diagnostics.hpp"
#include "ir/grammar.hpp"
#include "ir/source.hpp"

namespace mpg::ir {

/// One demonstration: its terminals as symbol ids, in order.
using Sequence = std::vector<SymbolId>;

/// The demonstrations of one file, in file order (a repeated line is a repeated demonstration).
struct Demonstrations {
  std::vector<Sequence> sequences;
  std::vector<SourceRange> ranges;   ///< each demonstration's text, first to last terminal
  std::vector<std::uint32_t> lines;  ///< each demonstration's 1-based line
};

/// What the reader does with a word that is not a symbol of the table.
enum class UnknownWords {
  error,   ///< "unknown terminal 'x'" at the word (every such word is reported)
  intern,  ///< interned as a new terminal, in order of first appearance (the inducer's alphabet)
};

/// Reads file `file` of `sources` against `symbols`. A word naming a non-terminal is always an
/// error; an unknown word is an error or a new terminal, as `unknown` says. Returns nullopt when
/// an error was reported.
std::optional<Demonstrations> read_demonstrations(const SourceManager& sources, FileId file,
                                                  SymbolTable& symbols, Diagnostics& diagnostics,
                                                  UnknownWords unknown = UnknownWords::error);

/// The same, for a table that must not change (unknown words are errors), read by up to
/// `threads` threads at once, each taking a run of whole lines of a large file. The result and
/// the diagnostics are the same for every thread count.
std::optional<Demonstrations> read_demonstrations(const SourceManager& sources, FileId file,
                                                  const SymbolTable& symbols,
                                                  Diagnostics& diagnostics, unsigned threads = 1);

/// The text of terminal `k` (0-based) of the demonstration whose text is `range` (an element of
/// Demonstrations::ranges), found again by the reader's own word splitting. For k at or past
/// the demonstration's length: the empty range just after its last terminal.
SourceRange word_range(const SourceManager& sources, SourceRange range, std::size_t k);

}  // namespace mpg::ir
