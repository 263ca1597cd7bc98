// SPDX-License-Identifier: Apache-2.0
// Polish and tie-break of the inducer (grammar/): boundary shifts, the structural tie key and the
// deterministic greedy ascent run on every chain's best grammar (docs/induction.md).
#include "grammar/induce/induce_polish.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "grammar/induce/generalise.hpp"
#include "grammar/induce/induce_report.hpp"

namespace mpg::induce {

std::optional<InductionGrammar> apply_shift(const InductionGrammar& grammar, const Shift& sh) {
  const std::uint32_t k = sh.k;
  if (k == 0 || k >= grammar.rules.size() || grammar.rules[k].empty()) return std::nullopt;
  const Sym sk = nonterminal_sym(k);
  InductionGrammar g = grammar;
  if (sh.extend) {
    // The common neighbour x of every occurrence of k.
    std::optional<Sym> x;
    for (const auto& rule : g.rules)
      for (const Rhs& p : rule)
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (p[i] != sk) continue;
          if (sh.right ? i + 1 == p.size() : i == 0) return std::nullopt;
          const Sym n = sh.right ? p[i + 1] : p[i - 1];
          if (n == sk || (x && *x != n)) return std::nullopt;
          x = n;
        }
    if (!x) return std::nullopt;
    // Every occurrence has x on that side (checked above, x ≠ k): drop those x.
    for (auto& rule : g.rules)
      for (Rhs& p : rule) {
        Rhs out;
        out.reserve(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) {
          out.push_back(p[i]);
          if (sh.right && p[i] == sk) ++i;
          if (!sh.right && i + 1 < p.size() && p[i + 1] == sk) out.pop_back();
        }
        p = std::move(out);
      }
    for (Rhs& p : g.rules[k]) {
      if (sh.right)
        p.push_back(*x);
      else
        p.insert(p.begin(), *x);
    }
    return g;
  }
  // Shrink: the common end symbol x of every production of k.
  std::optional<Sym> x;
  for (const Rhs& p : g.rules[k]) {
    if (p.size() < 2) return std::nullopt;
    const Sym e = sh.right ? p.back() : p.front();
    if (e == sk || (x && *x != e)) return std::nullopt;
    x = e;
  }
  for (Rhs& p : g.rules[k]) {
    if (sh.right)
      p.pop_back();
    else
      p.erase(p.begin());
  }
  for (auto& rule : g.rules)
    for (Rhs& p : rule) {
      if (std::find(p.begin(), p.end(), sk) == p.end()) continue;
      Rhs out;
      out.reserve(p.size() + 2);
      for (Sym s : p) {
        if (s == sk && !sh.right) out.push_back(*x);
        out.push_back(s);
        if (s == sk && sh.right) out.push_back(*x);
      }
      p = std::move(out);
    }
  return g;
}

TieKey tie_key(const InductionGrammar& grammar, const Score& score,
               const ConnectivityRelation& relation, const Frames& frames, TieBreak tie) {
  TieKey key;
  if (tie == TieBreak::First || !score.valid) return key;
  const Deduplicated d = dedup(grammar);
  if (!relation.category_names.empty()) key.actions = complete_actions(d.grammar, relation);
  if (tie == TieBreak::Actions) return key;
  const auto langs = finite_languages(d.grammar, 64, 64);
  for (std::size_t k = 1; k < langs.size(); ++k) {
    if (!langs[k] || langs[k]->empty()) continue;
    bool all_frames = true, all_episodes = true;
    for (const Rhs& y : *langs[k]) {
      all_frames = all_frames && is_frame_instance(y, frames);
      all_episodes = all_episodes && frames.episode_shaped(y);
    }
    key.frames += all_frames ? 1 : 0;
    key.episodes += all_episodes ? 1 : 0;
  }
  return key;
}

bool better(double lp, const TieKey& key, double best_lp, const TieKey& best_key, TieBreak tie) {
  const double tol = kTieTolerance * std::max(1.0, std::abs(best_lp));
  if (lp > best_lp + tol) return true;
  if (lp < best_lp - tol || tie == TieBreak::First) return false;
  if (key.actions != best_key.actions) return key.actions > best_key.actions;
  if (key.frames != best_key.frames) return key.frames > best_key.frames;
  return key.episodes > best_key.episodes;
}

namespace {

// The splits of every splittable non-terminal a of g into two: each assignment of its
// productions and of its occurrences to the two sides (production 0 stays on side 0, so an
// assignment and its mirror image are not both tried). False once `visit` returned false.
template <class Visit>
bool visit_splits(const InductionGrammar& g, const Domains& d, const PolishOptions& options,
                  Visit& visit) {
  for (std::uint32_t a : d.split) {
    const std::size_t r = g.rules[a].size(), nocc = occurrences(g, a);
    if (r + nocc > options.max_split_bits) continue;
    std::vector<char> ps(r), os(nocc);
    for (std::uint64_t pm = 2; pm + 1 < (std::uint64_t{1} << r); pm += 2) {
      for (std::size_t i = 0; i < r; ++i) ps[i] = static_cast<char>((pm >> i) & 1);
      for (std::uint64_t om = 1; om + 1 < (std::uint64_t{1} << nocc); ++om) {
        for (std::size_t i = 0; i < nocc; ++i) os[i] = static_cast<char>((om >> i) & 1);
        if (!visit(apply_split(g, a, ps, os))) return false;
      }
    }
  }
  return true;
}

// Every neighbour of g under the polish's moves, in a fixed order, passed to `visit` as soon
// as it is built (the neighbourhood is never held in memory: a grammar of n non-terminals has
// O(n²) merges). Stops when `visit` returns false. `affixes` adds drop, prefix and optional
// (generalise.hpp), the moves that write optional runs as a chain of rules (Eq. D1 only).
template <class Visit>
void visit_neighbours(const InductionProblem& problem, const InductionGrammar& g,
                      const Frames& frames, const PolishOptions& options, bool affixes,
                      Visit& visit) {
  ProposalOptions all;
  all.chunk = ChunkProposal::Uniform;
  const Domains d = compute_domains(g, problem.relation, all, {});
  for (const auto& [j, k] : d.merge) {
    const InductionGrammar merged = apply_merge(g, j, k);
    if (!visit(merged)) return;
    // Two repetitions merged: `… P P …` beside `… P …` is ambiguous, the absorbed grammar not.
    const auto absorbed = absorb_repetitions(merged);
    if (absorbed && !visit(*absorbed)) return;
    // … and, under Eq. D1, their loop over one choice of the units (demonstrated by any two
    // iterations in a row, where the units as the loop's alternatives must follow each other
    // both ways: recursion_support.hpp).
    const InductionGrammar& m = absorbed ? *absorbed : merged;
    for (std::uint32_t r = 1; affixes && r < m.rules.size(); ++r)
      if (auto u = apply_unit_choice(m, r); u && !visit(*u)) return;
  }
  if (!visit_splits(g, d, options, visit)) return;
  for (std::size_t i = 0; i < d.chunk.size(); ++i)
    if (!visit(apply_chunk(g, d.chunk[i]))) return;
  ProposalOptions repeats;
  repeats.chunk_uniform_mix = 0.0;
  for (std::uint32_t a : d.insert) {
    const InductionGrammar gi = apply_insert(g, a);
    if (!visit(gi)) return;
    // insert ∘ chunk: re-chunk the inserted material along a maximal repeat, frame instance
    // or complete action (the chunks the proposal weights), skipping the intermediate grammar.
    const std::vector<double> ones(gi.production_count(), 1.0);
    const Domains di = compute_domains(gi, problem.relation, repeats, ones, &frames);
    for (std::size_t i = 0; i < di.chunk.size(); ++i)
      if (di.chunk_prob[i] > 0.0 && di.chunk_prob.size() > 1 &&
          !visit(apply_chunk(gi, di.chunk[i])))
        return;
  }
  for (std::uint32_t k = 1; k < g.rules.size(); ++k)
    for (bool right : {false, true})
      for (bool extend : {false, true})
        if (auto sh = apply_shift(g, Shift{k, right, extend}); sh && !visit(*sh)) return;
  // The generalising moves (generalise.hpp): recursion and factoring.
  for (Sym x : repeat_domain(g))
    for (bool all_runs : {false, true})
      if (auto r = apply_repeat(g, x, all_runs); r && !visit(*r)) return;
  for (std::uint32_t k = 0; k < g.rules.size(); ++k)
    if (auto f = apply_factor(g, k); f && !visit(*f)) return;
  if (affixes)
    for (std::uint32_t k = 0; k < g.rules.size(); ++k) {
      for (std::size_t i = 0; g.rules[k].size() > 1 && i < g.rules[k].size(); ++i)
        if (auto dr = apply_drop(g, k, i); dr && !visit(*dr)) return;
      for (bool right : {false, true})
        for (const Rhs& u : affix_domain(g, k, right)) {
          if (auto f = apply_prefix(g, k, u, right); f && !visit(*f)) return;
          const auto o = apply_optional(g, k, u, right);
          if (!o) continue;
          if (!visit(*o)) return;
          // optional ∘ drop: V₁ ∪ V₂ may hold v beside a generalisation of it (`i j k` beside
          // `I j k`, I → i I | i), two parses of v's demonstrations; without it, one.
          const auto y = static_cast<std::uint32_t>(o->rules.size() - 1);
          for (std::size_t i = 0; i < o->rules[y].size(); ++i)
            if (auto od = apply_drop(*o, y, i); od && !visit(*od)) return;
        }
    }
  // A non-terminal generalised into a repetition whose language may hold its own.
  for (std::uint32_t b : subsume_targets(g))
    for (std::uint32_t a = 1; a < g.rules.size(); ++a)
      if (auto sub = apply_subsume(g, a, b); sub && !visit(*sub)) return;
}

}  // namespace

PolishResult polish(const InductionProblem& problem, Scorer& scorer, PriorKind prior,
                    const CanonicalGrammar& start, TieBreak tie, const Frames& frames,
                    const PolishOptions& options) {
  const std::size_t alphabet = problem.alphabet.size();
  struct Entry {
    bool valid = false;
    double lp = -std::numeric_limits<double>::infinity();
    TieKey key;
  };
  std::unordered_map<std::uint64_t, Entry> seen;
  // Under Eq. D1 a name (name_rules) costs nothing, so grammars are compared with their names
  // inlined and naming one is not a step; the other priors charge a name and keep it.
  const auto name_free = [prior](const InductionGrammar& g) {
    return prior == PriorKind::Description ? inline_names(g) : g;
  };
  PolishResult out;
  out.grammar = canonicalize(dedup(name_free(start.grammar)).grammar);
  out.score = scorer.score(out.grammar.grammar);
  if (!out.score.valid) return out;
  // An ambiguous start (a merged-automaton candidate) is left for its best unambiguous
  // neighbour, whatever its posterior; with no such neighbour the polish has no result.
  // So is a start with a recursion the demonstrations do not show going round.
  const bool ambiguous_start = (problem.unambiguous && out.score.ambiguous) ||
                               !recursion_admissible(problem, out.grammar.grammar);
  double lp =
      ambiguous_start ? -std::numeric_limits<double>::infinity() : out.score.log_posterior(prior);
  TieKey key = tie_key(out.grammar.grammar, out.score, problem.relation, frames, tie);
  seen[out.grammar.hash] = {true, lp, key};
  // Every scored neighbour costs one EM fit over the distinct demonstrations.
  const std::size_t cost = std::max<std::size_t>(1, problem.corpus.distinct());
  const std::size_t max_scored = std::max<std::size_t>(1, options.max_parses / cost);
  for (int step = 0; step < options.max_steps && !out.budget_exhausted; ++step) {
    const InductionGrammar& g = out.grammar.grammar;
    std::optional<CanonicalGrammar> best;
    Score best_score;
    double best_lp = lp;
    TieKey best_key = key;
    // Scores one neighbour as soon as it is built. False once the budget is spent.
    auto consider = [&](const InductionGrammar& raw) {
      if (out.budget_exhausted) return false;
      if (!is_valid(raw, alphabet)) return true;
      CanonicalGrammar c = canonicalize(dedup(name_free(raw)).grammar);
      if (!is_valid(c.grammar, alphabet)) return true;
      auto [it, fresh] = seen.try_emplace(c.hash);
      if (!fresh) return true;  // scored before: not better than a grammar already left behind
      if (out.scored == max_scored) {
        out.budget_exhausted = true;
        return false;
      }
      ++out.scored;
      // An ambiguous neighbour is never taken under the one-parse rule: its EM stops early.
      Score sc =
          problem.unambiguous ? scorer.score_unambiguous(c.grammar) : scorer.score(c.grammar);
      if (!sc.valid || (problem.unambiguous && sc.ambiguous)) return true;
      const double nlp = sc.log_posterior(prior);
      // The key decides only within the tie tolerance of the best (better()): a neighbour below
      // it needs none.
      const bool contender = !(nlp < best_lp - kTieTolerance * std::max(1.0, std::abs(best_lp)));
      it->second = {true, nlp,
                    contender ? tie_key(c.grammar, sc, problem.relation, frames, tie) : TieKey{}};
      if (contender && better(it->second.lp, it->second.key, best_lp, best_key, tie) &&
          recursion_admissible(problem, c.grammar)) {
        best_lp = it->second.lp;
        best_key = it->second.key;
        best = std::move(c);
        best_score = std::move(sc);
      }
      return true;
    };
    visit_neighbours(problem, g, frames, options, prior == PriorKind::Description, consider);
    // A step cut short by the budget still takes the best neighbour it saw.
    if (!best) break;
    out.grammar = std::move(*best);
    out.score = std::move(best_score);
    lp = best_lp;
    key = best_key;
    ++out.steps;
  }
  if (ambiguous_start && out.steps == 0) out.score.valid = false;
  return out;
}

}  // namespace mpg::induce
