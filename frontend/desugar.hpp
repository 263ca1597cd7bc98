// SPDX-License-Identifier: Apache-2.0
// The one desugaring pass of the front end (frontend/): repetitions `X?`, `X+`, `X*` and groups
// `( a b | c )` in right-hand sides become ordinary rules with fresh non-terminals, so every later
// stage sees plain rules (docs/language.md, "Repetition, options and groups").
#pragma once

#include "frontend/checker.hpp"
#include "ir/diagnostics.hpp"

namespace mpg::frontend {

/// The most `?` and `*` items one alternative may have (it stands for 2^n plain alternatives).
inline constexpr int kMaxOptionalItems = 8;

/// Fills `expansions` of every alternative of the main file's rules and appends one generated
/// rule per group (`LHS_G1`, `LHS_G2`, … numbered per written rule in the order of their `(`)
/// and per distinct repetition (`X_PLUS`, `LHS_G1_PLUS`; `X_PLUS_2` for a second probability).
/// A fresh name that is already a symbol gets the next free `_2`, `_3`, … suffix. Reports
/// probabilities outside (0, 1), alternatives that could be empty and alternatives with more
/// than kMaxOptionalItems options. Returns whether any rule used the sugar.
bool desugar(ParsedProgram& parsed, Diagnostics& diagnostics);

}  // namespace mpg::frontend
