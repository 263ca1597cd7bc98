// SPDX-License-Identifier: Apache-2.0
// Rules of their own for repeated units and optional runs (grammar/induce/readable.hpp).
#include "grammar/induce/readable.hpp"

#include <algorithm>

namespace mpg::induce {

namespace {

// The non-terminal of a rule (other than START) whose only production is `rhs`; a new one when
// there is none.
Sym rule_for(InductionGrammar& g, const Rhs& rhs) {
  for (std::size_t k = 1; k < g.rules.size(); ++k)
    if (g.rules[k].size() == 1 && g.rules[k][0] == rhs)
      return nonterminal_sym(static_cast<std::uint32_t>(k));
  g.rules.push_back({rhs});
  return nonterminal_sym(static_cast<std::uint32_t>(g.rules.size() - 1));
}

// Rewrite 1 on rule k: X → U X | U (or X U | U) with |U| ≥ 2 becomes X → W X | W, W → U.
void name_repeated_unit(InductionGrammar& g, std::uint32_t k) {
  if (g.rules[k].size() != 2) return;
  const Sym self = nonterminal_sym(k);
  for (int once = 0; once < 2; ++once) {
    const Rhs base = g.rules[k][static_cast<std::size_t>(once)];
    const Rhs step = g.rules[k][static_cast<std::size_t>(1 - once)];
    if (base.size() < 2 || std::find(base.begin(), base.end(), self) != base.end() ||
        step.size() != base.size() + 1)
      continue;
    const bool right = step.back() == self && std::equal(base.begin(), base.end(), step.begin());
    const bool left =
        step.front() == self && std::equal(base.begin(), base.end(), step.begin() + 1);
    if (!right && !left) continue;
    const Sym w = rule_for(g, base);
    g.rules[k] = {right ? Rhs{w, self} : Rhs{self, w}, Rhs{w}};
    return;
  }
}

// Rewrite 2 on rule k: of productions u r v and u v (|r| ≥ 2), the first becomes u R v.
void name_optional_runs(InductionGrammar& g, std::uint32_t k) {
  for (std::size_t i = 0; i < g.rules[k].size(); ++i)
    for (std::size_t j = 0; j < g.rules[k].size(); ++j) {
      const Rhs& p = g.rules[k][i];
      const Rhs& q = g.rules[k][j];
      if (i == j || p.size() < q.size() + 2) continue;
      std::size_t pre = 0;
      while (pre < q.size() && p[pre] == q[pre]) ++pre;
      std::size_t suf = 0;
      while (pre + suf < q.size() && p[p.size() - 1 - suf] == q[q.size() - 1 - suf]) ++suf;
      if (pre + suf != q.size()) continue;
      const Rhs run(p.begin() + static_cast<std::ptrdiff_t>(pre),
                    p.end() - static_cast<std::ptrdiff_t>(suf));
      Rhs out(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(pre));
      const Sym r = rule_for(g, run);  // may grow g.rules: p and q are not used after this
      out.push_back(r);
      const Rhs& q2 = g.rules[k][j];
      out.insert(out.end(), q2.end() - static_cast<std::ptrdiff_t>(suf), q2.end());
      g.rules[k][i] = std::move(out);
    }
}

// Whether [s, s + 3) of p cuts a run of two or more symbols that p holds twice without overlap
// (a unit done twice, such as a sub-task shared between two places): it overlaps one
// occurrence of the run without containing it.
bool cuts_repeated_run(const Rhs& p, std::size_t s) {
  const auto at = [&](std::size_t i, std::size_t j, std::size_t len) {
    return std::equal(p.begin() + static_cast<std::ptrdiff_t>(i),
                      p.begin() + static_cast<std::ptrdiff_t>(i + len),
                      p.begin() + static_cast<std::ptrdiff_t>(j));
  };
  for (std::size_t len = 2; 2 * len <= p.size(); ++len)
    for (std::size_t i = 0; i + len <= p.size(); ++i) {
      bool repeated = false;
      for (std::size_t j = 0; j + len <= p.size() && !repeated; ++j)
        repeated = (j + len <= i || i + len <= j) && at(i, j, len);
      const bool overlaps = i < s + 3 && s < i + len;
      const bool contains = s <= i && i + len <= s + 3;
      const bool inside = i <= s && s + 3 <= i + len;
      if (repeated && overlaps && !contains && !inside) return true;
    }
  return false;
}

// Rewrite 3 on rule k: an instance a y b of a frequent frame inside a production of ≥ 4 symbols
// becomes F, F → a y b, when no other instance in that production shares one of its symbols
// and it cuts no run that the production holds twice.
void name_frame_instances(InductionGrammar& g, std::uint32_t k, const Frames& frames) {
  for (std::size_t i = 0; i < g.rules[k].size(); ++i) {
    const Rhs p = g.rules[k][i];
    if (p.size() < 4) continue;
    auto instance_at = [&](std::size_t s) {
      return s + 3 <= p.size() &&
             is_frame_instance(std::span<const Sym>(p).subspan(s, 3), frames) &&
             !cuts_repeated_run(p, s);
    };
    Rhs out;
    for (std::size_t s = 0; s < p.size();) {
      const bool overlapped = (s >= 2 && instance_at(s - 2)) || (s >= 1 && instance_at(s - 1)) ||
                              instance_at(s + 1) || instance_at(s + 2);
      if (instance_at(s) && !overlapped) {
        out.push_back(rule_for(g, Rhs(p.begin() + static_cast<std::ptrdiff_t>(s),
                                      p.begin() + static_cast<std::ptrdiff_t>(s + 3))));
        s += 3;
      } else {
        out.push_back(p[s++]);
      }
    }
    g.rules[k][i] = std::move(out);
  }
}

// Rewrite 4 on rule k (not START, whose alternatives are whole demonstrations): in a choice, a
// production of ≥ 2 terminals becomes a non-terminal of its own when it is shaped like a whole
// task (Frames::episode_shaped) or shares neither its first nor its last symbol with another
// production of the rule (a shared end reads better factored out, as `pick_x close`).
void name_unit_alternatives(InductionGrammar& g, std::uint32_t k, const Frames& frames) {
  const std::vector<Rhs> rule = g.rules[k];
  if (rule.size() < 2) return;
  auto own_ends = [&](std::size_t i) {
    for (std::size_t j = 0; j < rule.size(); ++j)
      if (j != i && (rule[j].front() == rule[i].front() || rule[j].back() == rule[i].back()))
        return false;
    return true;
  };
  for (std::size_t i = 0; i < rule.size(); ++i) {
    const Rhs& p = rule[i];
    if (p.size() < 2 || std::any_of(p.begin(), p.end(), is_nonterminal_sym)) continue;
    if (!frames.episode_shaped(p) && !own_ends(i)) continue;
    g.rules[k][i] = Rhs{rule_for(g, p)};
  }
}

}  // namespace

InductionGrammar readable(const InductionGrammar& grammar, const Frames& frames) {
  InductionGrammar g = grammar;
  const auto original = static_cast<std::uint32_t>(g.rules.size());
  for (std::uint32_t k = 1; k < original; ++k) name_repeated_unit(g, k);
  for (std::uint32_t k = 0; k < original; ++k) name_optional_runs(g, k);
  const auto named = static_cast<std::uint32_t>(g.rules.size());
  for (std::uint32_t k = 0; k < named; ++k) name_frame_instances(g, k, frames);
  for (std::uint32_t k = 1; k < named; ++k) name_unit_alternatives(g, k, frames);
  return canonicalize(g).grammar;
}

}  // namespace mpg::induce
