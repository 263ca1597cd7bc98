// SPDX-License-Identifier: Apache-2.0
// The task suite's bridge to the PCFG engine (bench/suite/, internal): an InductionGrammar over a
// task's alphabet compiled for grammar::sample and grammar::parse, and the portable integer draw.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/sampler.hpp"

namespace mpg::suite {

/// Uniform in [0, n) from one uniform() draw (n ≥ 1); portable, no std::*_distribution.
std::size_t uniform_index(grammar::Rng& rng, std::size_t n);

/// A grammar compiled over a symbol table whose terminal ids are the alphabet indices.
struct EngineGrammar {
  std::unique_ptr<ir::SymbolTable> symbols;  ///< owned here: CompiledGrammar points into it
  ir::Grammar ir;
  std::unique_ptr<grammar::CompiledGrammar> compiled;  ///< null when compilation failed
  std::string error;                                   ///< why, when it failed

  /// Terminal t is `alphabet[t]` (ir id t); non-terminal k is `names[k]` or "N<k>". `grammar`
  /// must be deduplicated; `log_probs` rule-major (empty: uniform).
  static EngineGrammar make(std::span<const std::string> alphabet,
                            const induce::InductionGrammar& grammar,
                            std::span<const double> log_probs,
                            std::span<const std::string> names = {});
};

}  // namespace mpg::suite
