// SPDX-License-Identifier: Apache-2.0
// The grammar inducer (grammar/, Sec. 7): scores grammars by p(D|G)p(G) (Eq. 9-15, parameters
// re-estimated by inside-outside) and searches them by Metropolis-Hastings over the operators
// of operators.hpp (Eq. 16-21), K seeded chains in parallel. The driver is `mpgc induce`.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "grammar/induce/connectivity_relation.hpp"
#include "grammar/induce/induce_grammar.hpp"
#include "grammar/induce/operators.hpp"
#include "grammar/induce/prior.hpp"

namespace mpg::induce {

/// What to induce from: the terminal alphabet A, the demonstrations over it (terminal t is
/// alphabet index t) and the connectivity relation.
struct InductionProblem {
  std::vector<std::string> alphabet;
  grammar::Corpus corpus;
  ConnectivityRelation relation;  ///< ConnectivityRelation::everything() without a library
  /// Where every chain starts: empty for Table 3's initial grammar, else a grammar that
  /// generates the corpus (`--from`: extend_grammar of extend.hpp).
  InductionGrammar initial;
  /// When set, a grammar it rejects scores as invalid (`--from`: the productions that carry
  /// hand-written attribute blocks must survive; extend.hpp keeps_productions).
  std::function<bool(const InductionGrammar&)> admissible;
  /// When set, a grammar under which some demonstration has more than one parse tree is never a
  /// result: the chains may pass through it, but it is no chain's best, no polish step and no
  /// output (rules a person keeps; InduceOptions::unambiguous sets it in induce()).
  bool unambiguous = false;
  /// When set, a grammar with a recursion that the demonstrations do not show going round
  /// (recursion_support.hpp) is never a result, in the same places as `unambiguous`
  /// (InduceOptions::demonstrated_recursion sets it in induce()).
  bool demonstrated_recursion = false;
};

/// Whether `grammar` may be a result of `problem` by its recursions: always unless
/// InductionProblem::demonstrated_recursion; then recursions_demonstrated (recursion_support.hpp)
/// over the demonstrations' parse trees (a parse only when the grammar has a recursion).
bool recursion_admissible(const InductionProblem& problem, const InductionGrammar& grammar);

/// The score of one grammar state.
struct Score {
  bool valid = false;                 ///< structurally valid and generates every demonstration
  double log_likelihood = -INFINITY;  ///< ln p(D|G), Eq. 10 (nats)
  std::array<double, kPriorCount> log_priors{};  ///< ln p(G) per PriorKind (nats)
  std::vector<double> log_probs;                 ///< ln ρ of the deduplicated grammar, rule-major
  std::vector<double> usage;  ///< expected uses in D of each state production (multiset order)
  bool ambiguous = false;     ///< some demonstration has more than one parse tree
  [[nodiscard]] double log_posterior(PriorKind kind) const {
    return log_likelihood + log_priors[static_cast<std::size_t>(kind)];
  }
};

/// Scores grammars of one problem. Not thread-safe: keep one per chain.
class Scorer {
 public:
  Scorer(const InductionProblem& problem, const PriorParams& params);
  /// Scores `grammar` (duplicates are merged first). With `fit`, ρ is re-estimated by EM from
  /// uniform starting values; otherwise `log_probs` (deduplicated, rule-major) are used as given.
  Score score(const InductionGrammar& grammar, bool fit = true,
              std::span<const double> log_probs = {});
  /// score(grammar) for a caller that has no use for an ambiguous grammar (the polish under the
  /// one-parse rule): when the first E-step finds a demonstration with more than one parse tree,
  /// EM stops there and the result is only {valid = false, ambiguous = true}. An unambiguous
  /// grammar's EM takes one E-step anyway, so its score is score(grammar)'s, bit for bit.
  Score score_unambiguous(const InductionGrammar& grammar);

 private:
  Score score_impl(const InductionGrammar& grammar, bool fit, std::span<const double> log_probs,
                   bool stop_if_ambiguous);
  const InductionProblem* problem_;
  PriorParams params_;
  ir::SymbolTable symbols_;
  std::vector<ir::SymbolId> nonterminal_ids_;
};

/// The three ways of computing the proposal probabilities q(G'|G) and q(G|G') of Eq. 21.
enum class ProposalMode : std::uint8_t {
  Paper,    ///< Eq. 16-20 as printed, reverse by formula without checking it maps back
  Formula,  ///< Eq. 16-20 by formula; a reverse move that does not give G back counts as 0
  Exact,    ///< every choice that gives the same grammar, enumerated (small grammars only)
};

/// ln q(G', op'|G) and ln q(G, op̄'|G') of Eq. 21 (each including p(op|·) of Eq. 16).
struct ProposalProbs {
  double log_forward = 0.0;
  double log_reverse = 0.0;
};
/// The proposal probabilities of move `m` from `cur` to `nxt` (= canonicalize(apply_move(cur, m)),
/// whose relabel maps the raw indices of apply_move).
ProposalProbs proposal_probs(ProposalMode mode, const OpWeights& weights,
                             const CanonicalGrammar& cur, const Domains& cur_domains, const Move& m,
                             const CanonicalGrammar& nxt, const Domains& nxt_domains);

/// How grammars of equal posterior are ordered (the key is in induce_polish.hpp).
enum class TieBreak : std::uint8_t {
  Structure,  ///< default: complete actions (with a library), then frame instances
  Actions,    ///< complete actions only
  First,      ///< the first one found (the paper)
};

/// Temperature schedule T_i, i = 0 … n−1 (T of Eq. 21, dimensionless: it divides nats).
/// Geometric: T_0 (T_end/T_0)^{i/(n−1)}; Linear: from T_0 to T_end; Constant: T_0;
/// Decay: T_0 · decay^i, a fixed factor per iteration whatever n (the paper's method).
struct Schedule {
  enum class Kind : std::uint8_t { Geometric, Linear, Constant, Decay } kind = Kind::Geometric;
  double t0 = 0.3;      ///< T_0
  double t_end = 0.03;  ///< T_{n−1} (Geometric, Linear)
  double decay = 0.99;  ///< factor per iteration (Decay), in (0, 1]
  [[nodiscard]] double at(int i, int n) const;
};

/// Which step of the search a trace row records.
enum class TracePhase : std::uint8_t {
  Mcmc,       ///< an MCMC iteration (iteration 0: the initial grammar)
  Polish,     ///< the greedy polish of the chain's best grammar (one row: its result)
  Candidate,  ///< one polished merged-automaton candidate (regular_candidates.hpp)
  Result,     ///< the reported grammar (after the readable rewrite), in the chosen chain
};
/// "mcmc", "polish", "candidate" or "result".
std::string_view phase_name(TracePhase phase);

/// One trace row: one MCMC iteration of one chain, or one step after the chain (`phase`). The
/// rows after the MCMC continue its iteration count, have no operator and a NaN temperature;
/// `accepted` says that the row's grammar became the chain's best (Result: always).
struct TraceRow {
  int chain = 0;
  int iteration = 0;
  TracePhase phase = TracePhase::Mcmc;
  Op op = Op::Merge;
  bool valid = false;  ///< the proposal was a valid grammar generating D
  bool accepted = false;
  double temperature = 1.0;
  /// Of the proposal (valid) or NaN: ln p(D|G'), ln p(G') per prior, ln posterior (search prior).
  double log_likelihood = 0.0;
  std::array<double, kPriorCount> log_priors{};
  double log_posterior = 0.0;
  /// Of the current state after the step.
  double current_log_posterior = 0.0;
  std::uint64_t current_hash = 0;  ///< canonical hash of the current state after the step
};

struct InduceOptions {
  PriorKind prior = PriorKind::Description;  ///< the prior the chain targets
  PriorParams eta;
  /// η_R from the data (docs/induction.md, "η from the data"): when not empty, η_R has the
  /// uniform hyperprior on these values; chain c searches conditional on η_R = grid[c mod size]
  /// (η_RA, η_r from `eta`), and the result is the chains' grammar of the highest posterior with
  /// η_R integrated out, p(D|G) Σ_η p(G|η)/|grid| (Eq. E1).
  /// The default grid: 3, 4, …, 18 (default_eta_R_grid()); empty = η_R fixed at eta.eta_R.
  std::vector<double> eta_R_grid = {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  ProposalOptions proposal;
  ProposalMode mode = ProposalMode::Formula;
  bool hastings = true;  ///< include q(G|G')/q(G'|G) in Eq. 21
  /// Bytes (approximate, heap included) of each chain's posterior cache, the memo of score and
  /// Ω_op by canonical hash; the least recently used entries go first. Eviction changes the
  /// time only, never the result (the memoised function is pure). The current state is kept
  /// whatever its size.
  std::size_t cache_bytes = std::size_t{64} << 20;
  Schedule schedule;
  int iterations = 400;
  std::uint64_t seed = 1;
  int chains = 16;
  /// Greedy polish of each chain's best grammar (induce_polish.hpp); off in the paper's method.
  bool polish = true;
  /// Also polish from the generalised grammars of regular_candidates.hpp (merged automata of the
  /// demonstrations) and keep the chain's better result; needs `polish`, not used with
  /// InductionProblem::initial (`--from`).
  bool generalise = true;
  /// The result rewritten for the reader (readable.hpp: repeated units and optional runs get
  /// rules of their own; language and parse probabilities unchanged, the prior a few nats lower).
  /// Not used with InductionProblem::initial (`--from`).
  bool readable = true;
  /// ln of the prior odds (nats) of a repetition for a unit that the demonstrations show in
  /// consecutive counts (run_folding.hpp): the grammar polished from the folded runs replaces
  /// the search's best unless the best's posterior exceeds it by more than this; 3 nats is
  /// Kass & Raftery's "strong" evidence. Description prior only; 0 turns it off
  /// (docs/induction.md, "Repetition from few counts").
  double repetition_log_odds = 3.0;
  /// Only grammars under which every demonstration has exactly one parse tree are candidates
  /// (docs/induction.md, "One parse per demonstration"); off in paper_options(). Ignored with
  /// `--from` when the extended grammar is itself ambiguous on the demonstrations.
  bool unambiguous = true;
  /// Only grammars whose every recursion the demonstrations show going round are candidates
  /// (recursion_support.hpp; docs/induction.md, "Demonstrated recursion"): a loop whose unit no
  /// demonstration repeats, or whose units they show in one fixed order only, is never a result.
  /// Description prior only; off in paper_options() and with `--from`.
  bool demonstrated_recursion = true;
  /// How grammars of equal posterior are ordered (induce_polish.hpp); the paper: First.
  TieBreak tie = TieBreak::Structure;
  bool trace = true;  ///< keep every TraceRow
  /// Called now and then from chain 0 with (iteration, accepted so far, best posterior).
  std::function<void(int, int, double)> progress;
  /// When set and true (Ctrl-C in Python), every chain stops at its next iteration and skips
  /// the polish: the result is incomplete, for the caller to discard.
  const std::atomic<bool>* cancel = nullptr;
  [[nodiscard]] bool cancelled() const {
    return cancel != nullptr && cancel->load(std::memory_order_relaxed);
  }
};

/// The paper's method as printed (--mode paper): Grammar Poisson prior, uniform chunk domain,
/// Eq. 16-21 by formula, T_i = 0.99^i (Schedule::Kind::Decay from T_0 = 1), one chain.
InduceOptions paper_options();

struct ChainResult {
  CanonicalGrammar best;
  Score best_score;
  int best_iteration = 0;                ///< 0 = the initial grammar
  double chain_log_posterior = 0.0;      ///< of the chain's best before the polish
  int polish_steps = 0;                  ///< greedy moves of the polish
  bool polish_budget_exhausted = false;  ///< the polish stopped at PolishOptions::max_parses
  int accepted = 0;
  int iterations = 0;
  std::vector<TraceRow> trace;
};

struct InduceResult {
  CanonicalGrammar best;    ///< the state with the highest posterior seen over all chains
  Deduplicated best_dedup;  ///< its printed form: duplicates merged
  Score best_score;
  /// The search's best before the readable rewrite (readable.hpp), deduplicated: the same
  /// language and parse probabilities as `best`, with the posterior the search maximised.
  InductionGrammar search_best;
  int best_chain = 0, best_iteration = 0;
  /// η_R of the result: with a grid, the value of the largest term of Eq. E1 (best_score is
  /// under it), else options.eta's.
  double eta_R = 0.0;
  int iterations = 0, accepted = 0;  ///< summed over chains
  std::vector<ChainResult> chains;
};

/// One chain from the initial grammar, seeded by (options.seed, chain). With options.polish and
/// options.generalise it also polishes the merged-automaton candidates and keeps the better.
ChainResult run_chain(const InductionProblem& problem, const InduceOptions& options, int chain);

/// options.chains chains in parallel (TBB); the result depends only on the seed and the chain
/// count. Ties on the posterior go to the lower chain index.
InduceResult induce(const InductionProblem& problem, const InduceOptions& options);

/// The η of chain `chain`: options.eta with η_R from the grid when there is one.
PriorParams chain_eta(const InduceOptions& options, int chain);

/// The η_R grid of the default (Eq. E1): 3, 4, …, 18 (a uniform hyperprior over it).
std::vector<double> default_eta_R_grid();

/// ln Σ_{η_R ∈ grid} p(G|η)/|grid| (Eq. E1) from ln p(G|eta) of a grammar with |R| rules: only
/// Pois(|R|; η_R) depends on η_R (Eq. 13 and its variants), so the sum is over that factor.
/// Second: the η_R of the largest term. Priors without η_R (and an empty grid) pass through.
std::pair<double, double> log_prior_eta_R_integrated(double log_prior, std::size_t rules,
                                                     PriorKind kind, const PriorParams& eta,
                                                     std::span<const double> grid);

/// The per-chain seed: splitmix64 of (seed, chain).
std::uint64_t chain_seed(std::uint64_t seed, int chain);

}  // namespace mpg::induce
