// SPDX-License-Identifier: Apache-2.0
// Names, languages and structure checks of the inducer (grammar/induce/).
#include "grammar/induce/induce_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace mpg::grammar {

namespace {

/// A terminal's word as part of a non-terminal's name: upper case, and every byte that cannot be
/// in an identifier ('-', '.', UTF-8) replaced by '_', so that names never need quotes.
std::string upper(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    c = std::isalnum(u) ? static_cast<char>(std::toupper(u)) : '_';
  }
  return out;
}

constexpr std::size_t kMaxName = 28;

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += sep;
    out += parts[i];
  }
  return out;
}

/// The '_'-separated words of a terminal's name.
std::vector<std::string> words_of(const std::string& terminal) {
  std::vector<std::string> out;
  std::istringstream in(terminal);
  std::string w;
  while (std::getline(in, w, '_'))
    if (!w.empty()) out.push_back(w);
  return out;
}

/// A choice named by its common part: the strings of `lang` all have one length n ≤ 3 and differ
/// at exactly one position, whose terminals share a word (the first such word of the first
/// terminal): that position is named by the word. {pick_far, pick_near} → PICK,
/// {place_left open home, place_right open home} → PLACE_OPEN_HOME. "" when it does not apply.
std::string common_part_name(const std::set<Rhs>& lang, const std::vector<std::string>& alphabet) {
  if (lang.size() < 2) return "";
  const Rhs& first = *lang.begin();
  const std::size_t n = first.size();
  if (n > 3) return "";
  std::size_t diff = n;
  for (const Rhs& y : lang) {
    if (y.size() != n) return "";
    for (std::size_t i = 0; i < n; ++i)
      if (y[i] != first[i]) {
        if (diff != n && diff != i) return "";
        diff = i;
      }
  }
  if (diff == n) return "";
  std::string common;
  for (const std::string& w : words_of(alphabet[first[diff]])) {
    const bool everywhere = std::all_of(lang.begin(), lang.end(), [&](const Rhs& y) {
      const auto ws = words_of(alphabet[y[diff]]);
      return std::find(ws.begin(), ws.end(), w) != ws.end();
    });
    if (everywhere) {
      common = w;
      break;
    }
  }
  if (common.empty()) return "";
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < n; ++i)
    parts.push_back(upper(i == diff ? common : alphabet[first[i]]));
  return join(parts, "_");
}

/// The name of one terminal string: its ≤ 3 terminals joined (CLOSE_PLACE_LEFT_OPEN), or the
/// word most of its terminals share (take_board … open_board home → BOARD); "" otherwise.
std::string one_string_name(const Rhs& y, const std::vector<std::string>& alphabet) {
  if (y.size() <= 3) {
    std::vector<std::string> parts;
    for (Sym t : y) parts.push_back(upper(alphabet[t]));
    return join(parts, "_");
  }
  std::map<std::string, int> words;
  for (Sym t : y) {
    std::set<std::string> seen;
    std::istringstream in(alphabet[t]);
    std::string w;
    while (std::getline(in, w, '_'))
      if (!w.empty() && seen.insert(w).second) ++words[w];
  }
  int best = 0;
  std::string name;
  for (const auto& [w, c] : words)
    if (c > best) {
      best = c;
      name = upper(w);
    }
  return 2 * best <= static_cast<int>(y.size()) ? "" : name;
}

/// The forms of a rule with a finite language that its name tells apart.
struct RuleShape {
  bool sequence_of_units = false;  ///< one production of 2-3 non-terminals (BOARD_SCREW)
  /// 2-3 productions, each one symbol or starting with a non-terminal (BOARD_OR_SCREW)
  bool choice = false;
  bool repeated_unit = false;  ///< one production repeating one non-terminal (BOARD_OR_SCREWS)
};

RuleShape rule_shape(const std::vector<Rhs>& rule) {
  RuleShape shape;
  if (rule.size() == 1) {
    const Rhs& p = rule[0];
    shape.sequence_of_units =
        p.size() >= 2 && p.size() <= 3 && std::all_of(p.begin(), p.end(), is_nonterminal_sym);
    shape.repeated_unit = p.size() >= 2 && std::all_of(p.begin(), p.end(), [&](Sym s) {
                            return s == p[0] && is_nonterminal_sym(s);
                          });
  }
  shape.choice = rule.size() >= 2 && rule.size() <= 3 &&
                 std::all_of(rule.begin(), rule.end(), [](const Rhs& p) {
                   return p.size() == 1 || (!p.empty() && is_nonterminal_sym(p[0]));
                 });
  return shape;
}

/// A repeated unit named as a plural: `X → U X | U` or `X → X U | U` (U one symbol or a string
/// of them, named by `unit` or `string`) gives its name + "S" (BLOCK → BLOCKS, d e f → D_E_FS).
/// "" when the rule is not of that form or the unit has no name.
std::string plural_name(const std::vector<Rhs>& rule, std::uint32_t k,
                        const std::function<std::string(Sym)>& unit,
                        const std::function<std::string(const Rhs&)>& string) {
  if (rule.size() != 2) return "";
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
    if (!right && !left) continue;
    const std::string u = base.size() == 1 ? unit(base[0]) : string(base);
    if (u.empty()) return "";
    return u.ends_with("S") ? u + "ES" : u + "S";
  }
  return "";
}

}  // namespace

std::vector<std::string> nonterminal_names(const InductionGrammar& grammar,
                                           const std::vector<std::string>& alphabet) {
  const std::size_t n = grammar.rules.size();
  std::vector<std::string> base(n);
  std::vector<int> state(n, 0);  // 0 new, 1 in progress, 2 done
  // Describes a symbol: a terminal by its upper-cased name, a non-terminal by its name.
  std::function<std::string(std::uint32_t)> name_of;
  auto part = [&](Sym s) {
    return is_nonterminal_sym(s) ? name_of(nonterminal_index(s)) : upper(alphabet[s]);
  };
  const auto langs = finite_languages(grammar, 64, 64);
  // A repeated unit of several symbols: a terminal string by one_string_name, else its parts.
  auto unit_string = [&](const Rhs& u) {
    const bool terminals = std::none_of(u.begin(), u.end(), is_nonterminal_sym);
    if (terminals) return one_string_name(u, alphabet);
    if (u.size() > 3) return std::string();
    std::vector<std::string> parts;
    for (Sym s : u) parts.push_back(part(s));
    return join(parts, "_");
  };
  name_of = [&](std::uint32_t k) -> std::string {
    if (k == 0) return "START";
    if (state[k] == 2) return base[k];
    if (state[k] == 1) return "REC";  // a recursive reference: named by its caller
    state[k] = 1;
    const auto& rule = grammar.rules[k];
    std::string name;
    if (langs[k] && !langs[k]->empty()) {
      // A finite language: named by the terminals it produces.
      const auto& lang = *langs[k];
      std::vector<std::string> firsts, lasts;
      for (const Rhs& y : lang) {
        const std::string f = upper(alphabet[y.front()]), l = upper(alphabet[y.back()]);
        if (std::find(firsts.begin(), firsts.end(), f) == firsts.end()) firsts.push_back(f);
        if (std::find(lasts.begin(), lasts.end(), l) == lasts.end()) lasts.push_back(l);
      }
      const RuleShape shape = rule_shape(rule);
      name = common_part_name(lang, alphabet);
      if (!name.empty()) {
      } else if (shape.repeated_unit) {
        // Y Y … of a named unit: its plural (BOARD_OR_SCREWS).
        const std::string u = part(rule[0][0]);
        name = u.ends_with("S") ? u + "ES" : u + "S";
        if (name.size() > kMaxName) name.clear();
      } else if (shape.choice) {
        // A choice between named units (BOARD_OR_SCREW), or between sequences that start with
        // one (BOARD_OR_PICK_OR_SCREW for BOARD | PICK CLOSE_PLACE_OPEN | SCREW).
        std::vector<std::string> parts;
        for (const Rhs& p : rule) parts.push_back(part(p[0]));
        name = join(parts, "_OR_");
        const bool distinct =
            std::set<std::string>(parts.begin(), parts.end()).size() == parts.size();
        if (name.size() > kMaxName || !distinct) name.clear();
      }
      if (!name.empty()) {
        // NOLINTNEXTLINE(bugprone-branch-clone): a short single string before parts, a long after
      } else if (lang.size() == 1 && lang.begin()->size() <= 3) {
        name = one_string_name(*lang.begin(), alphabet);
      } else if (shape.sequence_of_units) {
        // A sequence of named parts: BOARD_SCREW.
        std::vector<std::string> parts;
        for (Sym s : rule[0]) parts.push_back(part(s));
        name = join(parts, "_");
        if (name.size() > kMaxName) name.clear();
      } else if (lang.size() == 1) {
        name = one_string_name(*lang.begin(), alphabet);
      }
      if (!name.empty()) {
      } else {
        const std::string head = firsts.size() <= 2 ? join(firsts, "_OR_") : firsts[0] + "_ETC";
        const std::string tail = lasts.size() <= 2 ? join(lasts, "_OR_") : lasts[0] + "_ETC";
        const bool single_terminal = lang.begin()->size() == 1 && lang.size() == firsts.size();
        name = single_terminal ? head : head + "_TO_" + tail;
        if (name.size() > kMaxName) name = head;
      }
    } else if (name = plural_name(rule, k, part, unit_string); !name.empty()) {
    } else if (rule.size() == 1) {
      std::vector<std::string> parts;
      for (Sym s : rule[0]) parts.push_back(part(s));
      name = join(parts, "_");
      if (name.size() > kMaxName && parts.size() >= 2) name = parts.front() + "_TO_" + parts.back();
    } else {
      std::vector<std::string> heads;
      for (const Rhs& p : rule) {
        const std::string h = part(p.front());
        if (std::find(heads.begin(), heads.end(), h) == heads.end()) heads.push_back(h);
      }
      name = heads.size() <= 2 ? join(heads, "_OR_") : heads[0] + "_ETC";
      name = "REPEAT_" + name;
    }
    if (name.size() > 40) name.resize(40);
    while (!name.empty() && name.back() == '_') name.pop_back();
    if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) name = "N_" + name;
    base[k] = name;
    state[k] = 2;
    return name;
  };
  std::vector<std::string> names(n);
  std::set<std::string> taken(alphabet.begin(), alphabet.end());
  // START, unless a demonstration word is START: then START_2 (the printer's `start` line says
  // which symbol starts).
  std::string start = "START";
  for (int i = 2; taken.count(start); ++i) start = "START_" + std::to_string(i);
  taken.insert(start);
  if (n > 0) names[0] = start;
  for (std::uint32_t k = 1; k < n; ++k) {
    std::string b = name_of(k);
    std::string cand = b;
    for (int i = 2; taken.count(cand); ++i) cand = b + "_" + std::to_string(i);
    taken.insert(cand);
    names[k] = cand;
  }
  return names;
}

std::vector<std::optional<std::set<Rhs>>> finite_languages(const InductionGrammar& grammar,
                                                           std::size_t max_strings,
                                                           std::size_t max_length) {
  const std::size_t n = grammar.rules.size();
  std::vector<std::optional<std::set<Rhs>>> lang(n);
  std::vector<int> state(n, 0);
  std::function<const std::optional<std::set<Rhs>>&(std::uint32_t)> get =
      [&](std::uint32_t k) -> const std::optional<std::set<Rhs>>& {
    if (state[k] != 0) return lang[k];  // done, or recursive (stays nullopt: infinite)
    state[k] = 1;
    std::set<Rhs> out;
    bool ok = true;
    for (const Rhs& p : grammar.rules[k]) {
      std::set<Rhs> acc{Rhs{}};
      for (Sym s : p) {
        std::set<Rhs> next;
        if (!is_nonterminal_sym(s)) {
          for (Rhs r : acc) {
            r.push_back(s);
            next.insert(std::move(r));
          }
        } else {
          const auto& sub = get(nonterminal_index(s));
          if (!sub) {
            ok = false;
            break;
          }
          for (const Rhs& a : acc)
            for (const Rhs& b : *sub) {
              if (a.size() + b.size() > max_length || next.size() > max_strings) {
                ok = false;
                break;
              }
              Rhs r = a;
              r.insert(r.end(), b.begin(), b.end());
              next.insert(std::move(r));
            }
        }
        if (!ok || next.size() > max_strings) {
          ok = false;
          break;
        }
        acc = std::move(next);
      }
      if (!ok) break;
      out.insert(acc.begin(), acc.end());
      if (out.size() > max_strings) {
        ok = false;
        break;
      }
    }
    if (ok) lang[k] = std::move(out);
    state[k] = 2;
    return lang[k];
  };
  for (std::uint32_t k = 0; k < n; ++k) get(k);
  return lang;
}

bool has_nonterminal_for(const InductionGrammar& grammar, const std::set<Rhs>& language) {
  const auto langs = finite_languages(grammar);
  for (std::size_t k = 1; k < langs.size(); ++k)
    if (langs[k] && *langs[k] == language) return true;
  return false;
}

bool is_complete_action(std::span<const Sym> yield, const ConnectivityRelation& relation) {
  if (relation.category_names.empty() || yield.size() < 2) return false;
  const Sym first = yield.front(), last = yield.back();
  if (is_nonterminal_sym(first) || is_nonterminal_sym(last)) return false;
  if (!relation.connectible[last][first]) return false;
  for (std::uint32_t c : relation.categories[first]) {
    if (!relation.in_category(last, c)) continue;
    bool minimal = true;  // no interior primitive of c returns to the first one already
    for (std::size_t i = 1; i + 1 < yield.size() && minimal; ++i)
      if (relation.in_category(yield[i], c) && relation.connectible[yield[i]][first])
        minimal = false;
    if (minimal) return true;
  }
  return false;
}

int complete_actions(const InductionGrammar& grammar, const ConnectivityRelation& relation) {
  if (relation.category_names.empty()) return 0;
  const auto langs = finite_languages(grammar, 64, 256);
  int n = 0;
  for (std::size_t k = 1; k < langs.size(); ++k) {
    if (!langs[k] || langs[k]->empty()) continue;
    bool all = true;
    for (const Rhs& y : *langs[k]) all = all && is_complete_action(y, relation);
    n += all ? 1 : 0;
  }
  return n;
}

std::size_t longest_production(const InductionGrammar& grammar) {
  std::size_t m = 0;
  for (const auto& rule : grammar.rules)
    for (const Rhs& p : rule) m = std::max(m, p.size());
  return m;
}

}  // namespace mpg::grammar
