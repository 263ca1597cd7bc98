// SPDX-License-Identifier: Apache-2.0
// The inducer's last rewrite for the reader (grammar/induce/): sub-tasks that the description
// prior writes inline get rules of their own, without changing the language or the parses'
// probabilities. docs/induction.md, "Readable output".
#pragma once

#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/operators.hpp"

namespace mpg::induce {

/// Four language-preserving rewrites of a deduplicated grammar:
///   1. a repetition X → U X | U (or X → X U | U) whose unit U has ≥ 2 symbols gets the unit as
///      its own rule: W → U, X → W X | W;
///   2. of two productions u r v and u v of one rule, the optional run r (≥ 2 symbols) gets its
///      own rule R → r, and u r v becomes u R v;
///   3. an instance `a y b` of a frequent frame (a, b) (operators.hpp) inside a longer
///      production gets its own rule F → a y b, unless it overlaps another instance there;
///   4. in a choice other than START, each production of ≥ 2 terminals that begins as a
///      demonstration begins and ends as one ends (Frames::episode_shaped: a whole turn from
///      home to home), or that shares neither end with another production of the rule, gets
///      its own rule: X → t1 … tn | Y Z becomes X → T | Y Z, T → t1 … tn.
/// An existing rule whose only production is U (or r, a y b, the run) is reused. Every
/// derivation maps to one of the result with the same probability (the new rules have a single
/// production).
InductionGrammar readable(const InductionGrammar& grammar, const Frames& frames);

}  // namespace mpg::induce
