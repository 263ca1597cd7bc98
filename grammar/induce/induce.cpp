// SPDX-License-Identifier: Apache-2.0
// Metropolis-Hastings grammar search (grammar/, Sec. 7.3): proposals from the operator mixture
// (Eq. 16), acceptance by Eq. 21 with the reverse move, posteriors memoised by canonical hash,
// K chains in parallel with TBB, each seeded from (seed, chain) only.
#include "grammar/induce/induce.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>

#include "grammar/induce/induce_polish.hpp"
#include "grammar/induce/induce_report.hpp"
#include "grammar/induce/readable.hpp"
#include "grammar/induce/recursion_support.hpp"
#include "grammar/induce/regular_candidates.hpp"
#include "grammar/induce/run_folding.hpp"
#include "grammar/inside_outside.hpp"

namespace mpg::induce {

namespace {

struct Entry {
  Score score;
  Domains domains;
  std::size_t bytes = 0;  ///< approximate footprint, heap included (PosteriorCache's budget)
};

/// Approximate bytes of an entry: its vectors' capacities plus a malloc header per allocation.
std::size_t entry_bytes(const Entry& e) {
  constexpr std::size_t kHeader = 16;
  auto vec = [](const auto& v) { return v.capacity() * sizeof(v[0]) + kHeader; };
  const Domains& d = e.domains;
  return sizeof(Entry) + vec(e.score.log_probs) + vec(e.score.usage) + vec(d.split) + vec(d.merge) +
         d.chunk.bytes() + vec(d.chunk_prob) + vec(d.insert);
}

/// The posterior cache of one chain: (score, Ω_op) by canonical hash, bounded by bytes, least
/// recently used first out. Entries are shared, so the chain's current state outlives eviction.
class PosteriorCache {
 public:
  explicit PosteriorCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  /// The entry of `hash`, most recently used now; null when absent.
  std::shared_ptr<const Entry> find(std::uint64_t hash) {
    const auto it = index_.find(hash);
    if (it == index_.end()) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->second;
  }

  /// Adds an entry (absent before) and evicts the least recently used beyond the budget,
  /// never the newest.
  void insert(std::uint64_t hash, std::shared_ptr<const Entry> entry) {
    bytes_ += entry->bytes;
    lru_.emplace_front(hash, std::move(entry));
    index_.emplace(hash, lru_.begin());
    while (bytes_ > max_bytes_ && lru_.size() > 1) {
      bytes_ -= lru_.back().second->bytes;
      index_.erase(lru_.back().first);
      lru_.pop_back();
    }
  }

 private:
  using List = std::list<std::pair<std::uint64_t, std::shared_ptr<const Entry>>>;
  std::size_t max_bytes_;
  std::size_t bytes_ = 0;
  List lru_;
  std::unordered_map<std::uint64_t, List::iterator> index_;
};

}  // namespace

Scorer::Scorer(const InductionProblem& problem, const PriorParams& params)
    : problem_(&problem), params_(params) {
  for (const std::string& t : problem.alphabet) symbols_.intern(t, ir::SymbolKind::Terminal);
}

Score Scorer::score(const InductionGrammar& grammar, bool fit, std::span<const double> log_probs) {
  return score_impl(grammar, fit, log_probs, false);
}

Score Scorer::score_unambiguous(const InductionGrammar& grammar) {
  return score_impl(grammar, true, {}, true);
}

Score Scorer::score_impl(const InductionGrammar& grammar, bool fit,
                         std::span<const double> log_probs, bool stop_if_ambiguous) {
  Score s;
  const Deduplicated d = dedup(grammar);
  if (problem_->admissible && !problem_->admissible(d.grammar)) return s;
  while (nonterminal_ids_.size() < d.grammar.rules.size()) {
    std::string name = std::to_string(nonterminal_ids_.size());
    name.insert(name.begin(), 'N');
    nonterminal_ids_.push_back(symbols_.intern(name, ir::SymbolKind::NonTerminal));
  }
  const ir::Grammar irg =
      to_ir(d.grammar, nonterminal_ids_, fit ? std::span<const double>{} : log_probs);
  auto compiled = grammar::CompiledGrammar::compile(symbols_, irg);
  if (!compiled) return s;
  std::vector<double> counts;
  double ll = 0.0;
  if (fit) {
    grammar::EmOptions em_options;
    em_options.parallel = false;
    // The first E-step tells an unambiguous grammar (EM ends there) from an ambiguous one.
    if (stop_if_ambiguous) em_options.max_iterations = 1;
    em_options.stop_if_ambiguous = stop_if_ambiguous;
    auto em = grammar::reestimate(*compiled, problem_->corpus, em_options);
    if (!em) return s;
    s.ambiguous = !em->unambiguous;
    if (stop_if_ambiguous && s.ambiguous) return s;
    if (!em->counts.empty()) {  // the counts and ln p(D|G) at the estimate, without a parse
      counts = std::move(em->counts);
      ll = em->log_likelihood;
    }
  }
  if (counts.empty()) {
    counts.assign(compiled->production_count(), 0.0);
    grammar::ParseWorkspace& ws = grammar::thread_workspace();
    const grammar::Corpus& corpus = problem_->corpus;
    for (std::size_t i = 0; i < corpus.sequences.size(); ++i) {
      const grammar::ParseResult r = grammar::expected_counts(
          *compiled, corpus.sequences[i], ws, static_cast<double>(corpus.counts[i]), counts);
      if (!r.ok) return s;
      s.ambiguous = s.ambiguous || r.parse_count != 1;
      ll += static_cast<double>(corpus.counts[i]) * r.log_prob;
    }
  }
  s.valid = true;
  s.log_likelihood = ll;
  s.log_probs = compiled->log_probs();
  s.log_priors = log_priors(d.grammar, s.log_probs, problem_->alphabet.size(), params_, counts);
  s.usage.resize(d.production_map.size());
  for (std::size_t i = 0; i < s.usage.size(); ++i)
    s.usage[i] = counts[d.production_map[i]] / static_cast<double>(d.multiplicity[i]);
  return s;
}

double Schedule::at(int i, int n) const {
  if (kind == Kind::Decay) return t0 * std::pow(decay, static_cast<double>(i));
  if (kind == Kind::Constant || n <= 1) return t0;
  const double f = static_cast<double>(i) / static_cast<double>(n - 1);
  if (kind == Kind::Linear) return t0 + (t_end - t0) * f;
  return t0 * std::pow(t_end / t0, f);
}

InduceOptions paper_options() {
  InduceOptions o;
  o.prior = PriorKind::GrammarPoisson;
  o.proposal.chunk = ChunkProposal::Uniform;
  o.mode = ProposalMode::Paper;
  // The paper says only "a decaying temperature" (Sec. 7.3): T_i = 0.99^i from T_0 = 1 is the
  // choice that reproduces Table 4 (docs/induction.md, "The paper's schedule").
  o.schedule = Schedule{Schedule::Kind::Decay, 1.0, 0.1, 0.99};
  o.chains = 1;
  o.polish = false;
  o.generalise = false;
  o.readable = false;
  o.tie = TieBreak::First;
  o.unambiguous = false;
  o.demonstrated_recursion = false;
  o.eta_R_grid.clear();  // the paper's fixed η
  return o;
}

std::uint64_t chain_seed(std::uint64_t seed, int chain) {
  std::uint64_t state = seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(chain) + 1;
  grammar::splitmix64(state);
  return grammar::splitmix64(state);
}

ProposalProbs proposal_probs(ProposalMode mode, const OpWeights& w, const CanonicalGrammar& cur,
                             const Domains& cur_domains, const Move& m, const CanonicalGrammar& nxt,
                             const Domains& nxt_domains) {
  const Op rop = complement(m.op);
  const auto old_n = static_cast<std::uint32_t>(cur.grammar.rules.size());
  double lq_f = log_op_prob(cur_domains, w, m.op);
  double lq_r = log_op_prob(nxt_domains, w, rop);
  if (mode == ProposalMode::Exact) {
    const std::uint32_t hint = m.op == Op::Merge ? nxt.relabel[std::min(m.a, m.b)] : UINT32_MAX;
    lq_f += exact_log_move_prob(cur.grammar, cur_domains, m.op, nxt.hash, m.a);
    lq_r += exact_log_move_prob(nxt.grammar, nxt_domains, rop, cur.hash, hint);
    return {lq_f, lq_r};
  }
  const bool paper = mode == ProposalMode::Paper;
  lq_f += log_move_prob(cur.grammar, cur_domains, m);
  const Domains& nd = nxt_domains;
  switch (m.op) {
    case Op::Merge: {  // reverse: split the merged non-terminal (Eq. 17)
      const std::uint32_t mm = nxt.relabel[std::min(m.a, m.b)];
      const bool in = std::find(nd.split.begin(), nd.split.end(), mm) != nd.split.end();
      lq_r +=
          (in || paper) && nd.split.size() > 0
              ? -std::log(static_cast<double>(nd.split.size())) +
                    log_split_assignment(nxt.grammar.rules[mm].size(), occurrences(nxt.grammar, mm))
              : kNegInf;
      break;
    }
    case Op::Split: {  // reverse: merge A_j and A_k (Eq. 18), if they are compatible
      std::uint32_t j = nxt.relabel[m.a], k = nxt.relabel[old_n];
      if (j > k) std::swap(j, k);
      const bool in =
          std::find(nd.merge.begin(), nd.merge.end(), std::make_pair(j, k)) != nd.merge.end();
      lq_r += (in || paper) && nd.merge.size() > 0 ? -std::log(static_cast<double>(nd.merge.size()))
                                                   : kNegInf;
      break;
    }
    case Op::Chunk: {  // reverse: insert the new non-terminal (Eq. 20)
      const std::uint32_t c = nxt.relabel[old_n];
      const bool in = std::find(nd.insert.begin(), nd.insert.end(), c) != nd.insert.end();
      lq_r += (in || paper) && nd.insert.size() > 0
                  ? -std::log(static_cast<double>(nd.insert.size()))
                  : kNegInf;
      break;
    }
    case Op::Insert: {  // reverse: chunk the inserted production (Eq. 19)
      Rhs r = cur.grammar.rules[m.a][0];
      for (Sym& s : r)
        if (is_nonterminal_sym(s)) {
          std::uint32_t k = nonterminal_index(s);
          if (k > m.a) --k;
          s = nonterminal_sym(nxt.relabel[k]);
        }
      const std::size_t idx = nd.find_chunk(r);
      if (paper) {
        lq_r += nd.chunk.empty()
                    ? kNegInf
                    : (idx == SIZE_MAX ? -std::log(static_cast<double>(nd.chunk.size()))
                                       : std::log(nd.chunk_prob[idx]));
      } else {
        const bool back =
            idx != SIZE_MAX && canonicalize(apply_chunk(nxt.grammar, r)).hash == cur.hash;
        lq_r += back ? std::log(nd.chunk_prob[idx]) : kNegInf;
      }
      break;
    }
  }
  return {lq_f, lq_r};
}

PriorParams chain_eta(const InduceOptions& options, int chain) {
  PriorParams eta = options.eta;
  if (!options.eta_R_grid.empty())
    eta.eta_R = options.eta_R_grid[static_cast<std::size_t>(chain) % options.eta_R_grid.size()];
  return eta;
}

std::vector<double> default_eta_R_grid() {
  return InduceOptions{}.eta_R_grid;
}

std::pair<double, double> log_prior_eta_R_integrated(double log_prior, std::size_t rules,
                                                     PriorKind kind, const PriorParams& eta,
                                                     std::span<const double> grid) {
  const bool uses = kind == PriorKind::GrammarPoisson || kind == PriorKind::GeometricPoisson ||
                    kind == PriorKind::Marginal;
  if (!uses || grid.empty() || !std::isfinite(log_prior)) return {log_prior, eta.eta_R};
  const double k = static_cast<double>(rules);
  const double rest = log_prior - log_poisson(k, eta.eta_R);
  std::pair<double, double> best{kNegInf, eta.eta_R};
  double mass = kNegInf;   // ln Σ_η p(G|η)
  for (double e : grid) {  // Eq. E1: η_R integrated out under the uniform hyperprior on the grid
    const double lp = rest + log_poisson(k, e);
    mass = mass == kNegInf ? lp : std::max(mass, lp) + std::log1p(std::exp(-std::abs(mass - lp)));
    if (lp > best.first) best = {lp, e};
  }
  best.first = mass - std::log(static_cast<double>(grid.size()));
  return best;
}

namespace {

// The polish from one generalised candidate (regular_candidates.hpp), its unused productions
// removed first, under `scorer`'s η; nothing when the candidate or its polish is invalid.
std::optional<PolishResult> polish_candidate(const InductionProblem& problem,
                                             const InduceOptions& options, Scorer& scorer,
                                             const Frames& frames,
                                             const InductionGrammar& candidate) {
  const Score fitted = scorer.score(candidate);
  if (!fitted.valid) return std::nullopt;
  const CanonicalGrammar start = canonicalize(without_unused(candidate, fitted.usage));
  PolishResult p = polish(problem, scorer, options.prior, start, options.tie, frames);
  if (!p.score.valid) return std::nullopt;
  return p;
}

// The polish from every generalised candidate, in order.
std::vector<PolishResult> polish_candidates(const InductionProblem& problem,
                                            const InduceOptions& options, Scorer& scorer,
                                            const Frames& frames) {
  std::vector<PolishResult> out;
  for (const InductionGrammar& candidate :
       regular_candidates(problem.corpus, problem.alphabet.size()))
    if (auto p = polish_candidate(problem, options, scorer, frames, candidate))
      out.push_back(std::move(*p));
  return out;
}

}  // namespace

std::string_view phase_name(TracePhase phase) {
  switch (phase) {
    case TracePhase::Mcmc:
      return "mcmc";
    case TracePhase::Polish:
      return "polish";
    case TracePhase::Candidate:
      return "candidate";
    case TracePhase::Result:
      return "result";
  }
  return "mcmc";
}

namespace {

// A trace row of `chain` after its MCMC (TracePhase): `score` is the row's grammar's, `best`
// and `best_score` the chain's best after the step.
void trace_step(ChainResult& chain, const InduceOptions& options, TracePhase phase,
                const Score& score, bool accepted, const CanonicalGrammar& best,
                const Score& best_score) {
  if (!options.trace || chain.trace.empty()) return;
  TraceRow row;
  row.chain = chain.trace.front().chain;
  row.iteration = chain.trace.back().iteration + 1;
  row.phase = phase;
  row.valid = score.valid;
  row.accepted = accepted;
  row.temperature = std::numeric_limits<double>::quiet_NaN();
  row.log_likelihood = score.log_likelihood;
  row.log_priors = score.log_priors;
  row.log_posterior = score.valid ? score.log_posterior(options.prior) : kNegInf;
  row.current_log_posterior = best_score.valid ? best_score.log_posterior(options.prior) : kNegInf;
  row.current_hash = best.hash;
  chain.trace.push_back(row);
}

// The chain keeps a polished candidate that beats its own result by `better`. A candidate
// polished under another scorer (shared by the chains, as the prior ignores η) is scored again
// under the chain's own η when it wins, so every chain reports what polishing it alone gives.
void keep_better_candidates(const InductionProblem& problem, const InduceOptions& options,
                            Scorer& scorer, const Frames& frames,
                            std::span<const PolishResult> polished, bool shared,
                            ChainResult& result) {
  double best_lp =
      result.best_score.valid ? result.best_score.log_posterior(options.prior) : kNegInf;
  TieKey best_key =
      tie_key(result.best.grammar, result.best_score, problem.relation, frames, options.tie);
  for (const PolishResult& p : polished) {
    const double lp = p.score.log_posterior(options.prior);
    const TieKey key = tie_key(p.grammar.grammar, p.score, problem.relation, frames, options.tie);
    if (!better(lp, key, best_lp, best_key, options.tie)) {
      trace_step(result, options, TracePhase::Candidate, p.score, false, result.best,
                 result.best_score);
      continue;
    }
    best_lp = lp;
    best_key = key;
    result.polish_steps = p.steps;
    result.polish_budget_exhausted = p.budget_exhausted;
    result.best = p.grammar;
    result.best_score = shared ? scorer.score(p.grammar.grammar) : p.score;
    trace_step(result, options, TracePhase::Candidate, result.best_score, true, result.best,
               result.best_score);
  }
}

// Whether the prior's value depends on η (PriorParams): all but the description prior (Eq. D1).
bool prior_uses_eta(PriorKind prior) {
  return prior != PriorKind::Description;
}

// Whether some rule reaches itself: the language is infinite.
bool has_recursion(const InductionGrammar& g) {
  return !recursive_rules(g).empty();
}

// Repetition from few counts (InduceOptions::repetition_log_odds): when the demonstrations show a
// unit in consecutive counts, the grammar polished from their folded runs (of a unit, or of a
// choice of units: the better of the two) is the result unless the search's best is more
// probable by more than the prior odds of the repetition.
void prefer_folded_runs(const InductionProblem& problem, const InduceOptions& options,
                        const Frames& frames, InduceResult& out) {
  if (options.repetition_log_odds <= 0.0 || !options.polish || !options.generalise ||
      !problem.initial.rules.empty() || options.prior != PriorKind::Description ||
      !out.best_score.valid)
    return;
  Scorer scorer(problem, options.eta);
  std::optional<PolishResult> p;  // the better of the two foldings' polished grammars
  for (const std::optional<RunFolding>& f :
       {fold_runs(problem.corpus), fold_choice_runs(problem.corpus)}) {
    if (!f || !f->consecutive_counts() || !is_valid(f->grammar, problem.alphabet.size())) continue;
    std::optional<PolishResult> q =
        polish_candidate(problem, options, scorer, frames, canonicalize(f->grammar).grammar);
    if (!q || (problem.unambiguous && q->score.ambiguous) || !has_recursion(q->grammar.grammar) ||
        !recursion_admissible(problem, q->grammar.grammar))
      continue;
    if (!p || q->score.log_posterior(options.prior) > p->score.log_posterior(options.prior))
      p = std::move(q);
  }
  if (!p) return;
  const double best = out.best_score.log_posterior(options.prior);
  if (p->score.log_posterior(options.prior) + options.repetition_log_odds <= best) return;
  if (p->grammar.hash == out.best.hash) return;
  out.best = p->grammar;
  out.best_score = p->score;
}

/// One chain of the search (run_chain): its RNG, scorer, posterior cache, current state and
/// best so far.
class Chain {
 public:
  Chain(const InductionProblem& problem, const InduceOptions& options, int chain)
      : problem_(problem),
        options_(options),
        chain_(chain),
        rng_(chain_seed(options.seed, chain)),
        scorer_(problem, chain_eta(options, chain)),
        alphabet_(problem.alphabet.size()),
        frames_(frequent_frames(problem.corpus, alphabet_)),
        cache_(options.cache_bytes) {}

  ChainResult run() {
    cur_ = canonicalize(problem_.initial.rules.empty() ? initial_grammar(problem_.corpus)
                                                       : problem_.initial);
    ce_ = lookup(cur_);
    result_.best = cur_;
    result_.best_score = ce_->score;
    if (!ce_->score.valid) return std::move(result_);
    cur_lp_ = ce_->score.log_posterior(options_.prior);
    best_lp_ = cur_lp_;
    best_key_ = tie_key(cur_.grammar, ce_->score, problem_.relation, frames_, options_.tie);
    if (options_.trace) trace_initial();
    const int n = options_.iterations;
    for (int i = 0; i < n && !options_.cancelled(); ++i)
      if (!iterate(i, n)) break;
    result_.chain_log_posterior = best_lp_;
    polish_best();
    return std::move(result_);
  }

 private:
  // The cached score and move domains of a state, computed on a miss.
  std::shared_ptr<const Entry> lookup(const CanonicalGrammar& c) {
    if (auto hit = cache_.find(c.hash)) return hit;
    auto entry = std::make_shared<Entry>();
    entry->score = scorer_.score(c.grammar);
    if (entry->score.valid)
      entry->domains =
          compute_domains(c.grammar, problem_.relation, options_.proposal, entry->score.usage,
                          options_.proposal.frames ? &frames_ : nullptr);
    entry->bytes = entry_bytes(*entry);
    cache_.insert(c.hash, entry);
    return entry;
  }

  // Row 0 of the trace: the initial grammar (index 0 of Fig. 8).
  void trace_initial() {
    TraceRow row;
    row.chain = chain_;
    row.valid = row.accepted = true;
    row.temperature = options_.schedule.at(0, options_.iterations);
    row.log_likelihood = ce_->score.log_likelihood;
    row.log_priors = ce_->score.log_priors;
    row.log_posterior = row.current_log_posterior = cur_lp_;
    row.current_hash = cur_.hash;
    result_.trace.push_back(row);
  }

  // Iteration i of n: a move proposed and accepted or rejected (Metropolis-Hastings, Sec. 7.2).
  // False when no move has a domain.
  bool iterate(int i, int n) {
    ++result_.iterations;
    TraceRow row;
    row.chain = chain_;
    row.iteration = i + 1;
    row.temperature = options_.schedule.at(i, n);
    row.log_likelihood = row.log_posterior = std::numeric_limits<double>::quiet_NaN();
    row.log_priors.fill(std::numeric_limits<double>::quiet_NaN());
    bool any = false;
    for (Op o : kOps) any |= ce_->domains.size(o) > 0 && options_.proposal.weights[o] > 0.0;
    if (!any) return false;
    const Move m = sample_move(cur_.grammar, ce_->domains, options_.proposal, rng_);
    row.op = m.op;
    const double u = rng_.uniform();
    const InductionGrammar raw = apply_move(cur_.grammar, m);
    bool accept = false;
    if (is_valid(raw, alphabet_)) {
      CanonicalGrammar nxt = canonicalize(raw);
      const std::shared_ptr<const Entry> next_entry = lookup(nxt);
      const Entry& ne = *next_entry;
      if (ne.score.valid) {
        row.valid = true;
        row.log_likelihood = ne.score.log_likelihood;
        row.log_priors = ne.score.log_priors;
        const double lp = ne.score.log_posterior(options_.prior);
        row.log_posterior = lp;
        const ProposalProbs q = proposal_probs(options_.mode, options_.proposal.weights, cur_,
                                               ce_->domains, m, nxt, ne.domains);
        const double lq_f = q.log_forward, lq_r = q.log_reverse;
        double log_alpha = (lp - cur_lp_) / row.temperature;
        if (options_.hastings) log_alpha += lq_r - lq_f;
        if (lq_r == kNegInf && options_.hastings) log_alpha = kNegInf;
        accept = std::log(u) < log_alpha;
        if (accept) {
          cur_ = std::move(nxt);
          ce_ = next_entry;
          cur_lp_ = lp;
          ++result_.accepted;
          const TieKey key =
              options_.tie == TieBreak::First
                  ? TieKey{}
                  : tie_key(cur_.grammar, ce_->score, problem_.relation, frames_, options_.tie);
          const bool may_win = !(problem_.unambiguous && ce_->score.ambiguous);
          if (may_win && better(lp, key, best_lp_, best_key_, options_.tie) &&
              recursion_admissible(problem_, cur_.grammar)) {
            best_lp_ = lp;
            best_key_ = key;
            result_.best = cur_;
            result_.best_score = ce_->score;
            result_.best_iteration = i + 1;
          }
        }
      }
    }
    row.accepted = accept;
    row.current_log_posterior = cur_lp_;
    row.current_hash = cur_.hash;
    if (options_.trace) result_.trace.push_back(row);
    if (options_.progress && chain_ == 0 && ((i + 1) % 10 == 0 || i + 1 == n))
      options_.progress(i + 1, result_.accepted, best_lp_);
    return true;
  }

  // The deterministic greedy ascent from the best, then the merged candidates.
  void polish_best() {
    if (!options_.polish || options_.cancelled()) return;
    PolishResult p = polish(problem_, scorer_, options_.prior, result_.best, options_.tie, frames_);
    result_.polish_budget_exhausted = p.budget_exhausted;
    if (p.score.valid) {
      result_.polish_steps = p.steps;
      result_.best = std::move(p.grammar);
      result_.best_score = std::move(p.score);
    }
    trace_step(result_, options_, TracePhase::Polish, result_.best_score, p.score.valid,
               result_.best, result_.best_score);
    if (options_.generalise && problem_.initial.rules.empty()) {
      const auto own = polish_candidates(problem_, options_, scorer_, frames_);
      keep_better_candidates(problem_, options_, scorer_, frames_, own, false, result_);
    }
  }

  const InductionProblem& problem_;
  const InduceOptions& options_;
  const int chain_;
  grammar::Rng rng_;
  Scorer scorer_;
  const std::size_t alphabet_;
  const Frames frames_;
  PosteriorCache cache_;
  ChainResult result_;
  CanonicalGrammar cur_;
  std::shared_ptr<const Entry> ce_;
  double cur_lp_ = 0.0, best_lp_ = 0.0;
  TieKey best_key_;
};

}  // namespace

ChainResult run_chain(const InductionProblem& problem, const InduceOptions& options, int chain) {
  return Chain(problem, options, chain).run();
}

InduceResult induce(const InductionProblem& given, const InduceOptions& options) {
  // One parse per demonstration, unless the grammar a --from run starts from has more already.
  InductionProblem problem = given;
  problem.unambiguous = options.unambiguous;
  if (problem.unambiguous && !problem.initial.rules.empty())
    problem.unambiguous = !Scorer(problem, options.eta).score(problem.initial).ambiguous;
  problem.demonstrated_recursion = options.demonstrated_recursion &&
                                   options.prior == PriorKind::Description &&
                                   problem.initial.rules.empty();
  InduceResult out;
  const int k = std::max(1, options.chains);
  out.chains.resize(static_cast<std::size_t>(k));
  out.eta_R = options.eta.eta_R;
  const Frames frames = frequent_frames(problem.corpus, problem.alphabet.size());
  // Under a prior that ignores η every chain would polish the same candidates to the same
  // grammars: polish them once, as tasks beside the chains, and let each chain compare after.
  if (options.polish && options.generalise && problem.initial.rules.empty() &&
      !prior_uses_eta(options.prior)) {
    const std::vector<InductionGrammar> candidates =
        regular_candidates(problem.corpus, problem.alphabet.size());
    const int nc = static_cast<int>(candidates.size());
    std::vector<std::optional<PolishResult>> polished(candidates.size());
    InduceOptions chain_options = options;
    chain_options.generalise = false;
    tbb::parallel_for(0, nc + k, [&](int t) {
      if (options.cancelled()) return;
      if (t < nc) {
        Scorer scorer(problem, options.eta);  // its results depend on the grammar alone
        polished[static_cast<std::size_t>(t)] =
            polish_candidate(problem, options, scorer, frames, candidates[t]);
      } else {
        out.chains[static_cast<std::size_t>(t - nc)] = run_chain(problem, chain_options, t - nc);
      }
    });
    std::vector<PolishResult> shared;
    for (auto& p : polished)
      if (p) shared.push_back(std::move(*p));
    tbb::parallel_for(0, options.cancelled() ? 0 : k, [&](int c) {
      Scorer scorer(problem, chain_eta(options, c));
      keep_better_candidates(problem, options, scorer, frames, shared, true,
                             out.chains[static_cast<std::size_t>(c)]);
    });
  } else {
    tbb::parallel_for(0, k, [&](int c) {
      out.chains[static_cast<std::size_t>(c)] = run_chain(problem, options, c);
    });
  }
  double best = kNegInf;
  TieKey best_key;
  for (int c = 0; c < k; ++c) {
    const ChainResult& r = out.chains[static_cast<std::size_t>(c)];
    out.iterations += r.iterations;
    out.accepted += r.accepted;
    const PriorParams eta = chain_eta(options, c);
    const auto [log_prior, eta_R] = log_prior_eta_R_integrated(
        r.best_score.log_priors[static_cast<std::size_t>(options.prior)],
        dedup(r.best.grammar).grammar.rules.size(), options.prior, eta, options.eta_R_grid);
    const double lp = r.best_score.valid ? r.best_score.log_likelihood + log_prior : kNegInf;
    const TieKey key = tie_key(r.best.grammar, r.best_score, problem.relation, frames, options.tie);
    if (c == 0 || better(lp, key, best, best_key, options.tie)) {
      best = lp;
      best_key = key;
      out.best = r.best;
      out.best_score = r.best_score;
      out.best_chain = c;
      out.best_iteration = r.best_iteration;
      out.eta_R = eta_R;
    }
  }
  prefer_folded_runs(problem, options, frames, out);
  PriorParams eta = options.eta;
  if (!options.eta_R_grid.empty()) eta.eta_R = out.eta_R;  // the joint MAP's own η_R
  Scorer scorer(problem, eta);
  out.search_best = dedup(out.best.grammar).grammar;
  if (options.readable && problem.initial.rules.empty() && out.best_score.valid) {
    // Under Eq. D1 the search's own names are free: they go first, so that the printed names
    // are the reader's (readable.hpp), not the chain's.
    const InductionGrammar searched = dedup(out.best.grammar).grammar;
    CanonicalGrammar r = canonicalize(readable(
        options.prior == PriorKind::Description ? inline_names(searched) : searched, frames));
    Score s = scorer.score(r.grammar);
    if (s.valid && !(problem.unambiguous && s.ambiguous) &&
        recursion_admissible(problem, r.grammar)) {
      out.best = std::move(r);
      out.best_score = std::move(s);
    }
  }
  out.best_dedup = dedup(out.best.grammar);
  if (!options.eta_R_grid.empty() && out.best_score.valid)
    out.best_score = scorer.score(out.best.grammar);
  if (!options.cancelled())  // the reported grammar, as a row of the chain that found it
    trace_step(out.chains[static_cast<std::size_t>(out.best_chain)], options, TracePhase::Result,
               out.best_score, true, out.best, out.best_score);
  return out;
}

}  // namespace mpg::induce
