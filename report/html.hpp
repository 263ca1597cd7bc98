// SPDX-License-Identifier: Apache-2.0
// One self-contained HTML page for what was given (report/): `mpgc report` and `mpgc run
// --report` both write it. Each part is optional and its section is left out when absent: the
// grammar with syntax colouring (its non-terminals link to their first node in a tree), the
// ProMP library (Fig. 5 and 10, ψ^vel against the thresholds, Eq. 7-8, and the connectivity
// of Fig. 6 when demonstrations are given), the demonstrations (count, lengths, ln p(d|G) of
// each, the failed parses with their position, one Viterbi tree, Fig. 9), a run (the sequence,
// ln p of its tree, the jumps, which target was traversed where, its tree and trajectory),
// an induction (the posteriors of Fig. 8 and 11, the chosen grammar and its scores) and
// continuous recordings with their segmentation (report/recordings.hpp). Figures
// are inline SVG; no network, no external file; sections fold (<details>). A small script at
// the end writes, as data- attributes of the hidden #mpg-selfcheck, how many figures the page
// holds, how many have an empty bounding box, and the errors raised while loading (the
// headless-browser test reads them). The page opens with a summary of the inputs and the
// headline numbers and a table of contents; a figure is shrunk to the page's width only as far
// as its text stays 10 px high, and scrolls sideways beyond.
#pragma once

#include <string>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/induce/induce.hpp"
#include "ir/demos.hpp"
#include "runtime/output.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::report {

/// The grammar as written.
struct GrammarPart {
  std::string path;  ///< as given on the command line
  std::string text;  ///< its source, shown coloured
};

/// A ProMP library; `demos` (each a sequence of primitive indices, promp::read_demos) adds the
/// connectivity heat map of Fig. 6.
struct LibraryPart {
  const promp::Library* library = nullptr;
  std::string path;
  const std::vector<std::vector<int>>* demos = nullptr;  ///< may be null
};

/// Demonstrations read against a grammar (ir::read_demonstrations). Without `grammar` the
/// section has the counts and lengths only.
struct DemosPart {
  const ir::Demonstrations* demos = nullptr;
  const SourceManager* sources = nullptr;             ///< holds the demonstrations' file
  const ir::SymbolTable* symbols = nullptr;           ///< the words' names
  const grammar::CompiledGrammar* grammar = nullptr;  ///< may be null
  std::string path;
  /// The 1-based demonstration whose Viterbi tree is drawn; 0: the first one in the language.
  std::size_t chosen = 0;
};

/// One run of the attribute interpreter that produced a sequence.
struct RunPart {
  const runtime::Executable* exe = nullptr;  ///< with its program; the library may be null
  const runtime::TreeNode* tree = nullptr;   ///< the produced parse tree
  double dt = 0.01;                          ///< trajectory sample period, s
};

/// An induction (induce::induce with a trace) and the chosen grammar as a program text, shown
/// and offered as the download NAME.mpg.
struct InductionPart {
  const induce::InduceResult* result = nullptr;
  induce::PriorKind prior = induce::PriorKind::Description;  ///< the search's prior
  std::string name;                                          ///< the induced grammar's name
  std::string grammar_text;                                  ///< the chosen grammar, printed
  std::string demos_path;                                    ///< what it was induced from
};

struct RecordingsData;  // report/recordings.hpp

struct ReportInput {
  std::string title{};    ///< the page's heading
  std::string command{};  ///< the command line that made the page
  const GrammarPart* grammar = nullptr;
  const LibraryPart* library = nullptr;
  const DemosPart* demos = nullptr;
  const RunPart* run = nullptr;
  const InductionPart* induction = nullptr;
  const RecordingsData* recordings = nullptr;  ///< continuous recordings and their segmentation
};

/// The page as HTML text; false and `error` set if a figure cannot be drawn (Graphviz, a tree
/// of more than kMaxGraphNodes nodes).
bool report_html(const ReportInput& in, std::string& html, std::string& error);

}  // namespace mpg::report
