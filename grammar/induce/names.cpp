// SPDX-License-Identifier: Apache-2.0
// Names a person keeps for the induced non-terminals (docs/induction.md, "Names"): at most three
// words and 24 characters, whole words only, no numeric suffixes; a repetition is the plural of
// its unit, a choice is named for what its alternatives share or for the slot it fills, a
// sequence for its first distinctive primitive.
#include <algorithm>
#include <array>
#include <cctype>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "grammar/induce/induce_report.hpp"

namespace mpg::induce {

namespace {

using Words = std::vector<std::string>;

constexpr std::size_t kMaxWords = 3;
constexpr std::size_t kMaxChars = 24;
/// Qualifiers that tell apart two non-terminals whose content gives the same name.
constexpr const char* kOrdinals[] = {"OTHER",   "THIRD",  "FOURTH", "FIFTH", "SIXTH",
                                     "SEVENTH", "EIGHTH", "NINTH",  "TENTH"};

/// The words of a terminal as a name: upper case, split at every byte that cannot be in an
/// identifier ('_', '-', '.', UTF-8), so that names never need quotes.
Words terminal_words(const std::string& terminal) {
  Words out;
  std::string w;
  for (char c : terminal) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) && u < 128) {
      w += static_cast<char>(std::toupper(u));
    } else if (!w.empty()) {
      out.push_back(std::move(w));
      w.clear();
    }
  }
  if (!w.empty()) out.push_back(std::move(w));
  if (out.empty()) out.push_back("PRIMITIVE");
  if (std::isdigit(static_cast<unsigned char>(out[0][0]))) out[0] = "N" + out[0];
  return out;
}

std::string join_words(const Words& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : "_") + w;
  return out;
}

/// The longest prefix of `words` with at most three words and 24 characters (at least one
/// word, never cut).
Words fit(const Words& words) {
  Words out;
  std::size_t chars = 0;
  for (const std::string& w : words) {
    const std::size_t more = chars + w.size() + (out.empty() ? 0 : 1);
    if (!out.empty() && (out.size() == kMaxWords || more > kMaxChars)) break;
    out.push_back(w);
    chars = more;
  }
  return out;
}

/// The plural of a unit's name: its last word gets "S" ("ES" after S or X); leading words are
/// dropped while the result is longer than three words or 24 characters (GRASP_MILK → GRASP_MILKS).
Words plural(Words words) {
  if (words.empty()) return words;
  std::string& last = words.back();
  last += last.ends_with("S") || last.ends_with("X") ? "ES" : "S";
  while (words.size() > 1 && (words.size() > kMaxWords || join_words(words).size() > kMaxChars))
    words.erase(words.begin());
  return words;
}

Words concat(Words a, const Words& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// One word for each of two primitives that tells them apart: their last words when those
/// differ and `last` is set (grasp_milk, add_sugar → MILK, SUGAR), else the first word of each
/// that the other lacks (grasp_milk, pour_milk → GRASP, POUR).
std::pair<std::string, std::string> telling_words(const Words& a, const Words& b, bool last) {
  if (last && a.back() != b.back()) return {a.back(), b.back()};
  auto own = [](const Words& x, const Words& y) {
    for (const std::string& w : x)
      if (std::find(y.begin(), y.end(), w) == y.end()) return w;
    return x.back();
  };
  return {own(a, b), own(b, a)};
}

/// What the names need to know about the grammar: a short yield per non-terminal, the
/// non-terminals each reaches, where each terminal is written, and each non-terminal's first use.
struct NameFacts {
  std::vector<Rhs> yield;                      ///< a shortest terminal string of each rule
  std::vector<std::vector<bool>> reaches;      ///< reaches[k][j]: j is derivable from k (or k)
  std::vector<std::vector<std::uint32_t>> at;  ///< at[t]: the rules that write terminal t
  /// uses[k]: (rule, production, position) of every occurrence of k outside its own rule, in
  /// rule order.
  std::vector<std::vector<std::array<std::size_t, 3>>> uses;
};

NameFacts name_facts(const InductionGrammar& g, std::size_t alphabet) {
  const std::size_t n = g.rules.size();
  NameFacts f;
  f.yield.assign(n, Rhs{});
  std::vector<bool> known(n, false);
  for (bool changed = true; changed;) {  // shortest yields, a least fixpoint
    changed = false;
    for (std::size_t k = 0; k < n; ++k)
      for (const Rhs& p : g.rules[k]) {
        Rhs y;
        bool ok = true;
        for (Sym s : p) {
          if (!is_nonterminal_sym(s)) {
            y.push_back(s);
          } else if (known[nonterminal_index(s)]) {
            const Rhs& sub = f.yield[nonterminal_index(s)];
            y.insert(y.end(), sub.begin(), sub.end());
          } else {
            ok = false;
            break;
          }
        }
        if (ok && (!known[k] || y.size() < f.yield[k].size())) {
          f.yield[k] = std::move(y);
          known[k] = true;
          changed = true;
        }
      }
  }
  f.reaches.assign(n, std::vector<bool>(n, false));
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(k)};
    f.reaches[k][k] = true;
    while (!stack.empty()) {
      const std::uint32_t j = stack.back();
      stack.pop_back();
      for (const Rhs& p : g.rules[j])
        for (Sym s : p)
          if (is_nonterminal_sym(s) && !f.reaches[k][nonterminal_index(s)]) {
            f.reaches[k][nonterminal_index(s)] = true;
            stack.push_back(nonterminal_index(s));
          }
    }
  }
  f.at.assign(alphabet, {});
  f.uses.assign(n, {});
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t a = 0; a < g.rules[r].size(); ++a)
      for (std::size_t i = 0; i < g.rules[r][a].size(); ++i) {
        const Sym s = g.rules[r][a][i];
        if (!is_nonterminal_sym(s)) {
          if (s < alphabet && (f.at[s].empty() || f.at[s].back() != r))
            f.at[s].push_back(static_cast<std::uint32_t>(r));
        } else if (const std::uint32_t k = nonterminal_index(s); k != r) {
          f.uses[k].push_back({r, a, i});
        }
      }
  return f;
}

/// Whether every rule that writes terminal t is derivable from k: t belongs to k alone.
bool distinctive(const NameFacts& f, std::uint32_t k, Sym t) {
  return std::all_of(f.at[t].begin(), f.at[t].end(),
                     [&](std::uint32_t r) { return f.reaches[k][r]; });
}

/// The terminals of a string of symbols (non-terminals by their shortest yields).
Rhs yield_of(const NameFacts& f, const Rhs& p) {
  Rhs y;
  for (Sym s : p) {
    if (!is_nonterminal_sym(s)) {
      y.push_back(s);
    } else {
      const Rhs& sub = f.yield[nonterminal_index(s)];
      y.insert(y.end(), sub.begin(), sub.end());
    }
  }
  return y;
}

/// The distinctive primitives of k in the order of `y`, each once; all of y's primitives when
/// none is distinctive.
Rhs distinctive_run(const NameFacts& f, std::uint32_t k, const Rhs& y) {
  Rhs out;
  for (Sym t : y)
    if (distinctive(f, k, t) && std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  if (out.empty())
    for (Sym t : y)
      if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  return out;
}

/// For `X → U X | U` or `X → X U | U`: U (a symbol or a string); empty otherwise.
Rhs repeated_unit(const std::vector<Rhs>& rule, std::uint32_t k) {
  if (rule.size() != 2) return {};
  const Sym self = nonterminal_sym(k);
  for (int once = 0; once < 2; ++once) {
    const Rhs& base = rule[static_cast<std::size_t>(once)];
    const Rhs& step = rule[static_cast<std::size_t>(1 - once)];
    if (base.empty() || std::find(base.begin(), base.end(), self) != base.end() ||
        step.size() != base.size() + 1)
      continue;
    const bool right = step.back() == self && std::equal(base.begin(), base.end(), step.begin());
    const bool left =
        step.front() == self && std::equal(base.begin(), base.end(), step.begin() + 1);
    if (right || left) return base;
  }
  return {};
}

/// For a repetition of a choice, `X → u_1 X | u_1 | … | u_n X | u_n` (right or left): the units
/// u_i in order of their first production; empty otherwise.
std::vector<Rhs> repeated_choice(const std::vector<Rhs>& rule, std::uint32_t k) {
  if (rule.size() < 4 || rule.size() % 2 != 0) return {};
  const Sym self = nonterminal_sym(k);
  std::vector<Rhs> bases;
  for (const Rhs& p : rule)
    if (std::find(p.begin(), p.end(), self) == p.end()) bases.push_back(p);
  if (bases.size() * 2 != rule.size()) return {};
  for (const Rhs& u : bases) {
    Rhs right = u, left = u;
    right.push_back(self);
    left.insert(left.begin(), self);
    const bool has = std::any_of(rule.begin(), rule.end(),
                                 [&](const Rhs& p) { return p == right || p == left; });
    if (!has) return {};
  }
  return bases;
}

/// A word that every alternative's yield carries, preferring one carried by different
/// primitives (the word of the slot that varies: pick_far | pick_near → PICK).
std::optional<std::string> shared_word(const NameFacts& f, const std::vector<Rhs>& rule,
                                       const std::vector<std::string>& alphabet) {
  std::vector<std::vector<std::pair<std::string, Sym>>> per;  // (word, primitive) per alternative
  for (const Rhs& p : rule) {
    std::vector<std::pair<std::string, Sym>> ws;
    for (Sym t : yield_of(f, p))
      for (const std::string& w : terminal_words(alphabet[t])) ws.emplace_back(w, t);
    per.push_back(std::move(ws));
  }
  std::optional<std::string> any;
  for (const auto& first : per[0]) {
    const std::string& w = first.first;
    const Sym t0 = first.second;
    bool everywhere = true, varies = false;
    for (std::size_t a = 1; a < per.size() && everywhere; ++a) {
      const auto hit =
          std::find_if(per[a].begin(), per[a].end(), [&](const auto& e) { return e.first == w; });
      everywhere = hit != per[a].end();
      if (everywhere) {
        const bool same_primitive = std::any_of(per[a].begin(), per[a].end(), [&](const auto& e) {
          return e.first == w && e.second == t0;
        });
        varies = varies || !same_primitive;
      }
    }
    if (!everywhere) continue;
    if (varies) return w;
    if (!any) any = w;
  }
  return any;
}

/// The naming of one grammar's non-terminals (nonterminal_names): each rule named after its
/// parts, depth first, with the names taken so far.
class Namer {
 public:
  Namer(const InductionGrammar& grammar, const std::vector<std::string>& alphabet)
      : grammar_(grammar),
        alphabet_(alphabet),
        f_(name_facts(grammar, alphabet.size())),
        names_(grammar.rules.size()),
        words_(grammar.rules.size()),
        state_(grammar.rules.size(), 0),
        taken_(alphabet.begin(), alphabet.end()) {}

  std::vector<std::string> run() {
    std::string start = "START";
    for (const char* alt : {"START_RULE", "MAIN_START", "TASK_START"})
      if (taken_.count(start)) start = alt;
    for (const char* q : kOrdinals)
      if (taken_.count(start)) start = std::string(q) + "_START";
    taken_.insert(start);
    if (!names_.empty()) names_[0] = start;
    for (std::uint32_t k = 1; k < names_.size(); ++k) name(k);
    return std::move(names_);
  }

 private:
  Words primitive(Sym t) const { return terminal_words(alphabet_[t]); }

  // A sequence's candidates: its first distinctive primitive, then more of them.
  std::vector<Words> sequence_candidates(std::uint32_t k, const Rhs& y) const {
    const Rhs run = distinctive_run(f_, k, y);
    std::vector<Words> c{fit(primitive(run[0]))};
    if (run.size() >= 2) {
      const auto [w0, w1] = telling_words(primitive(run[0]), primitive(run[1]), false);
      const auto [v0, vn] = telling_words(primitive(run[0]), primitive(run.back()), false);
      c.push_back(fit({w0, w1}));
      c.push_back(fit({v0, "TO", vn}));
      c.push_back(fit(concat(primitive(run[0]), primitive(run[1]))));
    }
    return c;
  }

  // The slot k fills: a primitive written right before it (AFTER_x) or right after it
  // (BEFORE_y) in one of its uses, those first; then the primitives its neighbours begin or end
  // with in its first use.
  std::vector<Words> slot_candidates(std::uint32_t k) const {
    std::vector<Words> c;
    for (const auto& [r, a, i] : f_.uses[k]) {
      const Rhs& p = grammar_.rules[r][a];
      if (i > 0 && !is_nonterminal_sym(p[i - 1]))
        c.push_back(fit(concat({"AFTER"}, primitive(p[i - 1]))));
      if (i + 1 < p.size() && !is_nonterminal_sym(p[i + 1]))
        c.push_back(fit(concat({"BEFORE"}, primitive(p[i + 1]))));
    }
    if (f_.uses[k].empty()) return c;
    const auto [r, a, i] = f_.uses[k].front();
    const Rhs& p = grammar_.rules[r][a];
    if (i > 0) {
      const Rhs before = yield_of(f_, Rhs{p[i - 1]});
      if (!before.empty()) c.push_back(fit(concat({"AFTER"}, primitive(before.back()))));
    }
    if (i + 1 < p.size()) {
      const Rhs after = yield_of(f_, Rhs{p[i + 1]});
      if (!after.empty()) c.push_back(fit(concat({"BEFORE"}, primitive(after.front()))));
    }
    return c;
  }

  // The first candidate not taken yet; else an ordinal or a letter tag before the first.
  Words choose(const std::vector<Words>& candidates) const {
    for (const Words& c : candidates)
      if (!c.empty() && !taken_.count(join_words(c))) return c;
    const Words base = candidates.empty() ? Words{"RULE"} : candidates[0];
    for (const char* q : kOrdinals) {
      Words w = fit(concat({q}, base));
      if (!taken_.count(join_words(w))) return w;
    }
    // Beyond the ordinals, letters: ALT_A, ALT_B, …, ALT_AA, … (never a digit).
    for (std::size_t i = 0;; ++i) {
      std::string tag;
      for (std::size_t x = i + 1; x > 0; x = (x - 1) / 26)
        tag.insert(tag.begin(), static_cast<char>('A' + (x - 1) % 26));
      Words w = fit({"ALT", tag, base[0]});
      if (!taken_.count(join_words(w))) return w;
    }
  }

  // Names k after its parts (named first, so that a plural sees its unit's final name).
  void name(std::uint32_t k) {
    if (k == 0 || state_[k] != 0) return;
    state_[k] = 1;
    const auto& rule = grammar_.rules[k];
    for (const Rhs& p : rule)  // the parts first, so that a plural sees its unit's final name
      for (Sym s : p)
        if (is_nonterminal_sym(s)) name(nonterminal_index(s));
    const std::vector<Words> candidates = candidates_for(k);
    words_[k] = choose(candidates);
    names_[k] = join_words(words_[k]);
    taken_.insert(names_[k]);
    state_[k] = 2;
  }

  // The names k may take, best first: a repetition's plural, a choice's shared word or slot, a
  // sequence's distinctive primitives.
  std::vector<Words> candidates_for(std::uint32_t k) const {
    const auto& rule = grammar_.rules[k];
    std::vector<Words> candidates;
    if (const Rhs unit = repeated_unit(rule, k); !unit.empty()) {
      const bool named_unit = unit.size() == 1 && is_nonterminal_sym(unit[0]) &&
                              state_[nonterminal_index(unit[0])] == 2;
      const Words u = named_unit ? words_[nonterminal_index(unit[0])]
                                 : sequence_candidates(k, yield_of(f_, unit))[0];
      candidates.push_back(plural(u));
      for (const Words& s : slot_candidates(k)) candidates.push_back(fit(concat(plural(u), s)));
    } else if (const std::vector<Rhs> units = repeated_choice(rule, k); !units.empty()) {
      // (u_1 | … | u_n)+: the plural of the choice's name, by a shared word or by the units.
      if (const auto w = shared_word(f_, units, alphabet_)) candidates.push_back(plural({*w}));
      if (units.size() == 2) {
        const Rhs a = distinctive_run(f_, k, yield_of(f_, units[0]));
        const Rhs b = distinctive_run(f_, k, yield_of(f_, units[1]));
        const auto [wa, wb] = telling_words(primitive(a[0]), primitive(b[0]), true);
        candidates.push_back(plural({wa, "OR", wb}));
      }
      for (const Words& s : slot_candidates(k)) candidates.push_back(s);
    } else if (rule.size() >= 2) {
      if (const auto w = shared_word(f_, rule, alphabet_)) candidates.push_back({*w});
      for (const Words& s : slot_candidates(k)) candidates.push_back(s);
      if (rule.size() == 2) {
        const Rhs a = distinctive_run(f_, k, yield_of(f_, rule[0]));
        const Rhs b = distinctive_run(f_, k, yield_of(f_, rule[1]));
        const auto [wa, wb] = telling_words(primitive(a[0]), primitive(b[0]), true);
        candidates.push_back(fit({wa, "OR", wb}));
      }
    } else if (const Rhs& p = rule[0];
               p.size() >= 2 && is_nonterminal_sym(p[0]) && state_[nonterminal_index(p[0])] == 2 &&
               std::all_of(p.begin(), p.end(), [&](Sym s) { return s == p[0]; })) {
      // Y Y …: a repetition written out, the plural of Y.
      candidates.push_back(plural(words_[nonterminal_index(p[0])]));
      for (const Words& s : slot_candidates(k))
        candidates.push_back(fit(concat(plural(words_[nonterminal_index(p[0])]), s)));
      const auto more = sequence_candidates(k, yield_of(f_, p));
      candidates.insert(candidates.end(), more.begin(), more.end());
    } else {
      candidates = sequence_candidates(k, yield_of(f_, rule[0]));
    }
    return candidates;
  }

  const InductionGrammar& grammar_;
  const std::vector<std::string>& alphabet_;
  const NameFacts f_;
  std::vector<std::string> names_;
  std::vector<Words> words_;
  std::vector<int> state_;  ///< per non-terminal: 0 new, 1 in progress, 2 named
  std::set<std::string> taken_;
};

}  // namespace

std::vector<std::string> nonterminal_names(const InductionGrammar& grammar,
                                           const std::vector<std::string>& alphabet) {
  return Namer(grammar, alphabet).run();
}

}  // namespace mpg::induce
