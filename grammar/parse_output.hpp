// SPDX-License-Identifier: Apache-2.0
// Parse results as `mpgc parse` prints them (docs/pcfg.md): a text line per demonstration with
// its numbers and Viterbi tree, or one JSON document streamed in nlohmann::json's key order. The
// one printer of PCFG parse trees; format_tree (grammar/earley.hpp) is its text form.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "util/buffered_output.hpp"

namespace mpg::grammar {

/// What one `parse` listing prints: the demonstrations in input order, demonstration i being
/// the distinct sequence `slot[i]` of `corpus` and `scored.results[slot[i]]` its result.
struct ParseListing {
  const CompiledGrammar& grammar;
  std::string_view grammar_name;         ///< the program's `grammar NAME`
  std::string_view demos_path;           ///< the demonstrations file, as text lines name it
  std::span<const std::uint32_t> lines;  ///< each demonstration's 1-based line
  std::span<const std::uint32_t> slot;   ///< each demonstration's distinct sequence
  const Corpus& corpus;
  const CorpusScore& scored;
  bool all_ok = true;    ///< every demonstration parsed (and every requested output was made)
  bool summary = false;  ///< totals only, no line per demonstration
  bool tree = false;     ///< text: each demonstration's Viterbi tree (from the results)
};

/// Appends the terminal names of `s`, separated by spaces.
void put_sequence(BufferedWriter& out, const ir::SymbolTable& symbols, const Sequence& s);

/// The text of `parse`: a line per demonstration and its result (and tree), then the total.
void write_parse_text(BufferedWriter& out, const ParseListing& listing);

/// The one JSON object of `parse --json`; `errors_json` is the array of failures as
/// nlohmann::json dumps it with an indent of 2.
void write_parse_json(BufferedWriter& out, const ParseListing& listing,
                      std::string_view errors_json);

}  // namespace mpg::grammar
