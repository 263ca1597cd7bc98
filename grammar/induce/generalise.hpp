// SPDX-License-Identifier: Apache-2.0
// Generalising moves of the inducer's polish (grammar/induce/, beyond Sec. 7.2): `repeat` folds
// runs of one symbol into a right-recursive non-terminal (UNITS -> UNIT UNITS | UNIT), `factor`
// replaces the productions of one rule by a product of per-position choices (START -> GRASP POUR
// PLACE). Both enlarge the language; the posterior (Eq. 9 with ρ integrated out, Eq. M2) decides
// whether the evidence supports it. docs/induction.md, "Generalisation".
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "grammar/induce/induce_grammar.hpp"

namespace mpg::induce {

/// repeat(x): a new non-terminal P -> x P | x (the language x⁺). Every maximal run x^k with
/// k ≥ 2 in a production is replaced by P; with `all_runs`, so is every run with k = 1 in the
/// productions of rules that have a run with k ≥ 2. nullopt when no production has a run x x.
std::optional<InductionGrammar> apply_repeat(const InductionGrammar& grammar, Sym x, bool all_runs);

/// factor(A): when the m ≥ 2 distinct productions of A all have one length n ≥ 2 and differ in
/// at least two positions, A -> Y_1 … Y_n with Y_i the common symbol at position i, or a new
/// non-terminal whose productions are the distinct symbols at i (the Cartesian product of the
/// choices). nullopt otherwise.
std::optional<InductionGrammar> apply_factor(const InductionGrammar& grammar, std::uint32_t a);

/// prefix(A, u): the productions u v_1, …, u v_m of A (m ≥ 2, every v_i non-empty) become one,
/// u Y, with a new non-terminal Y → v_1 | … | v_m; A's other productions stay. With `right`, the
/// mirror image: a common suffix, v_i u → Y u. The language is unchanged (START → l m n Y, Y →
/// the eight ways on from l m n). nullopt when fewer than two productions have u as a proper
/// prefix (suffix) or u is empty.
std::optional<InductionGrammar> apply_prefix(const InductionGrammar& grammar, std::uint32_t a,
                                             const Rhs& u, bool right);

/// optional(A, r): when A's productions are r v for v ∈ V₁ and v for v ∈ V₂ (no other), with V₁
/// and V₂ non-empty and sharing a v, A → r Y | Y and Y → V₁ ∪ V₂: the run r becomes optional
/// before everything A derives (`(a b)? (c d e)? …` written without ε as a chain of such rules).
/// The language grows by r V₂ \ r V₁ and V₁ \ V₂ (nothing when V₁ = V₂). With `right`, the mirror
/// image (v r and v: A → Y r | Y). nullopt otherwise.
std::optional<InductionGrammar> apply_optional(const InductionGrammar& grammar, std::uint32_t a,
                                               const Rhs& r, bool right);

/// drop(A, i): A without its production i (A keeps at least one), and without the rules that
/// START no longer reaches. The language shrinks; the demonstrations must still parse, so the
/// posterior decides (`N → i | N'` beside `N' → i N' | i`: the first i is redundant, and under
/// the one-parse rule its demonstrations had two parses). nullopt when A has one production.
std::optional<InductionGrammar> apply_drop(const InductionGrammar& grammar, std::uint32_t a,
                                           std::size_t i);

/// The candidate runs u of prefix and optional on rule A: every proper prefix (with `right`,
/// suffix) of a production of A, each once, in order of first appearance.
std::vector<Rhs> affix_domain(const InductionGrammar& grammar, std::uint32_t a, bool right);

/// absorb: for every rule P whose productions are exactly s P and s for each s of a set S (the
/// language S⁺), every P P, s P and P s (s ∈ S) in the other rules' productions becomes P (their
/// languages are in L(P)), duplicates merged. A merge of two repetitions (d⁺ and e⁺ into (d | e)⁺)
/// leaves `… P P …` beside `… P …`, two parses of every string of the second; the absorbed grammar
/// has one and the same language. nullopt when nothing changes.
std::optional<InductionGrammar> absorb_repetitions(const InductionGrammar& grammar);

/// subsume(A, B): every occurrence of A (outside A's own rule) becomes B, and A's rule is removed
/// with the rules that START no longer reaches (the others renumbered in order). When L(A) ⊆ L(B)
/// the language grows by L(B) \ L(A) in A's places: `N → b c | b c R | a⁺` beside the repetition `R
/// → (a | b c)⁺` becomes R itself, (a | b c)⁺, a step that no merge takes (the merged rule derives
/// `b c` twice, so it is ambiguous). The demonstrations must still parse, so the posterior decides.
/// nullopt when A is START, A = B, either is out of range or A occurs nowhere.
std::optional<InductionGrammar> apply_subsume(const InductionGrammar& grammar, std::uint32_t a,
                                              std::uint32_t b);

/// The non-terminals whose rule uses itself directly (`B → … B …`): the targets of subsume, the
/// repetitions into whose language another non-terminal may generalise.
std::vector<std::uint32_t> subsume_targets(const InductionGrammar& grammar);

/// unit_choice(P): when P's productions are exactly s P and s for every s of a set S of two or
/// more units (S⁺ written with the units as alternatives of the loop; with P first, the mirror
/// image), P → U P | U with a new choice U → S: the same language and parses, the loop now
/// over one unit, the choice (docs/induction.md, "Demonstrated recursion": a loop over a
/// choice is demonstrated by any two iterations in a row, a loop whose alternatives are its
/// units only by the units following each other both ways). nullopt otherwise.
std::optional<InductionGrammar> apply_unit_choice(const InductionGrammar& grammar, std::uint32_t k);

/// Every symbol that occurs twice in a row in some production (the domain of repeat).
std::vector<Sym> repeat_domain(const InductionGrammar& grammar);

}  // namespace mpg::induce
