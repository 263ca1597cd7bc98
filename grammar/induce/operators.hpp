// SPDX-License-Identifier: Apache-2.0
// The four operators of Sec. 7.2 (merge, split, chunk, insert), their domains Ω_op, sampling a
// move from the proposal mixture of Eq. 16, and the move probabilities of Eq. 17-20 (by formula,
// or exactly by enumerating every choice that gives the same grammar). grammar/, inducer.
#pragma once

#include <limits>

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "grammar/induce/chunk_table.hpp"
#include "grammar/induce/connectivity_relation.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/sampler.hpp"

namespace mpg::induce {

/// ln 0 (nats), shared by the operators and the chains (one definition for unity builds).
inline constexpr double kNegInf = -std::numeric_limits<double>::infinity();

/// The operators O = {merge, split, chunk, insert}.
enum class Op : std::uint8_t { Merge = 0, Split = 1, Chunk = 2, Insert = 3 };
inline constexpr std::array<Op, 4> kOps = {Op::Merge, Op::Split, Op::Chunk, Op::Insert};
/// "merge", "split", "chunk", "insert".
std::string_view op_name(Op op);
/// The complementary operator of Eq. 21: split ↔ merge, chunk ↔ insert.
Op complement(Op op);

/// η_op of Eq. 16.
struct OpWeights {
  std::array<double, 4> eta{1.0, 1.0, 1.0, 1.0};  ///< indexed by Op
  [[nodiscard]] double operator[](Op op) const { return eta[static_cast<int>(op)]; }
};

/// How a chunk r ∈ Ω_chunk is chosen.
enum class ChunkProposal : std::uint8_t {
  Uniform,         ///< Eq. 19: 1/|Ω_chunk|
  MaximalRepeats,  ///< (1-ε)·w(r)/Σw + ε/|Ω_chunk|, w = usage × (|r|-1) on maximal repeats
                   ///< (and repeated complete actions and frame instances)
};

struct ProposalOptions {
  OpWeights weights;
  ChunkProposal chunk = ChunkProposal::MaximalRepeats;
  double chunk_uniform_mix = 0.1;  ///< ε: the uniform share of the maximal-repeat proposal
  bool frames = true;  ///< MaximalRepeats also weights repeated frame instances (Frames)
};

/// Frequent frames of the demonstrations (Mintz 2003, "frequent frames"): pairs (a, b) of
/// terminals such that `a x b` occurs for at least two distinct terminals x. A frame marks where
/// demonstrations vary between two fixed neighbours (`close _ open` with place_left and
/// place_right); docs/induction.md, "Frames".
struct Frames {
  std::size_t alphabet = 0;
  std::vector<char> frequent;  ///< frequent[a · alphabet + b]
  /// The demonstrations' own frame: begins[t] when terminal t begins some demonstration, ends[t]
  /// when it ends one (each of size `alphabet`).
  std::vector<char> begins, ends;
  [[nodiscard]] bool has(Sym a, Sym b) const;
  /// Whether y begins with a terminal that begins a demonstration and ends with one that ends a
  /// demonstration: a unit shaped like a whole task (a turn from home to home).
  [[nodiscard]] bool episode_shaped(std::span<const Sym> y) const;
};
Frames frequent_frames(const grammar::Corpus& corpus, std::size_t alphabet_size);
/// Whether r = a y b with a, b terminals forming a frequent frame (y any symbol).
bool is_frame_instance(std::span<const Sym> r, const Frames& frames);

/// The domains Ω_op of one grammar (Sec. 7.2), with the chunk distribution q_chunk(r).
struct Domains {
  std::vector<std::uint32_t> split;  ///< non-terminals (not START) with |R_A| ≥ 2 and N_A ≥ 2
  std::vector<std::pair<std::uint32_t, std::uint32_t>> merge;  ///< compatible pairs j < k
  ChunkTable chunk;                   ///< distinct subsequences (|r| ≥ 2) of all productions
  std::vector<double> chunk_prob;     ///< q_chunk(r) per entry of `chunk`, sums to 1
  std::vector<std::uint32_t> insert;  ///< non-terminals (not START) with one production, |r| ≥ 2

  [[nodiscard]] std::size_t size(Op op) const;
  /// Index of r in `chunk`, or SIZE_MAX.
  [[nodiscard]] std::size_t find_chunk(std::span<const Sym> r) const { return chunk.find(r); }
};

/// Computes every Ω_op of `grammar`. `usage` holds the expected number of uses of each production
/// (rule-major, the multiset order of `grammar`) in the demonstrations; it weights maximal
/// repeats and may be empty for ChunkProposal::Uniform. With `frames`, repeated frame instances
/// get the weight of a maximal repeat as well.
Domains compute_domains(const InductionGrammar& grammar, const ConnectivityRelation& relation,
                        const ProposalOptions& options, std::span<const double> usage,
                        const Frames* frames = nullptr);

/// One application of an operator.
struct Move {
  Op op = Op::Merge;
  std::uint32_t a = 0, b = 0;  ///< merge (a, b); split / insert a
  Rhs chunk;                   ///< chunk r
  /// split: side (0 → A_j = a, 1 → A_k = new) of each production of R_a, and of each occurrence
  /// of a in rule-major, left-to-right order.
  std::vector<char> production_side, occurrence_side;
};

/// Applies a move. The result is not canonical; for merge the merged non-terminal keeps index
/// min(a, b), for split A_k is appended, for chunk the new non-terminal is appended, and insert
/// removes a. Indices above a removed non-terminal shift down by one.
InductionGrammar apply_move(const InductionGrammar& grammar, const Move& move);
InductionGrammar apply_merge(const InductionGrammar& grammar, std::uint32_t a, std::uint32_t b);
InductionGrammar apply_split(const InductionGrammar& grammar, std::uint32_t a,
                             std::span<const char> production_side,
                             std::span<const char> occurrence_side);
InductionGrammar apply_chunk(const InductionGrammar& grammar, std::span<const Sym> r);
InductionGrammar apply_insert(const InductionGrammar& grammar, std::uint32_t a);
/// `grammar` with every name (name_rules) inserted where it is used: the form Eq. D1 codes,
/// and the one the polish compares (a name costs nothing there, so it is not a step).
InductionGrammar inline_names(InductionGrammar grammar);

/// ln p(op | G, η) of Eq. 16 (−∞ when Ω_op is empty or all weights vanish).
double log_op_prob(const Domains& domains, const OpWeights& weights, Op op);
/// ln of the split factor of Eq. 17 without 1/|Ω_split|: ln 2 − ln(2^R − 2) − ln(2^N − 2).
double log_split_assignment(std::size_t productions, std::size_t occurrences);

/// Draws op' by Eq. 16, then an element of Ω_op' (chunk by q_chunk, the rest uniformly) and, for
/// split, a uniform assignment with both sides non-empty. Requires some non-empty domain.
Move sample_move(const InductionGrammar& grammar, const Domains& domains,
                 const ProposalOptions& options, grammar::Rng& rng);

/// ln q_op(G'|G) of Eq. 17-20 for this very move (without p(op|G)), by formula.
double log_move_prob(const InductionGrammar& grammar, const Domains& domains, const Move& move);

/// Exact ln Σ_choices P(choice) [apply(G, choice) ≅ target] over every choice of `op` in Ω_op
/// (without p(op|G)), by applying and canonicalising each. Splits are enumerated completely when
/// |R_A| + N_A ≤ max_split_bits; larger ones use Eq. 17 for `split_hint` only.
double exact_log_move_prob(const InductionGrammar& grammar, const Domains& domains, Op op,
                           std::uint64_t target_hash, std::uint32_t split_hint = UINT32_MAX,
                           std::size_t max_split_bits = 16);

}  // namespace mpg::induce
