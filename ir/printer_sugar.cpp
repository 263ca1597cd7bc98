// SPDX-License-Identifier: Apache-2.0
// Printing rules as written with repetition, options and groups (ir/). The front end desugars
// `X?`, `X+`, `X*` and groups into plain rules (frontend/desugar.cpp) and records how they were
// written (Program::sugar); this checks that the record still matches the rules and writes each
// written alternative back with the probabilities the rules now hold.
#include "ir/printer_sugar.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>

#include "ir/names.hpp"
#include "ir/printer.hpp"

namespace mpg::ir {

namespace {

/// Probabilities recovered from a fit may differ from the sugar's by rounding, no more.
constexpr double kTolerance = 1e-6;

bool is_optional(const SugarItem& item) {
  return item.op == RepeatOp::Optional || item.op == RepeatOp::Star;
}

/// ln of the product of p (there) and 1 - p (left out) of expansion `absent`, summed in item
/// order as the front end does, so that a compiled program matches exactly.
double log_factor(const std::vector<double>& present, std::uint32_t absent) {
  double f = 0.0;
  for (std::size_t i = 0; i < present.size(); ++i)
    f += std::log(((absent >> i) & 1U) != 0 ? complement_probability(present[i]) : present[i]);
  return f;
}

/// The right-hand side of expansion `absent` of a written alternative.
std::vector<SymbolId> expansion(const SugarAlternative& a, std::uint32_t absent) {
  std::vector<SymbolId> rhs;
  std::size_t k = 0;
  for (const SugarItem& item : a.items) {
    if (is_optional(item) && ((absent >> k++) & 1U) != 0) continue;
    rhs.push_back(item.op == RepeatOp::Plus || item.op == RepeatOp::Star ? item.repeat
                                                                         : item.symbol);
  }
  return rhs;
}

const char* op_text(RepeatOp op) {
  switch (op) {
    case RepeatOp::Optional:
      return "?";
    case RepeatOp::Plus:
      return "+";
    case RepeatOp::Star:
      return "*";
    case RepeatOp::None:
      break;
  }
  return "";
}

}  // namespace

double complement_probability(double p) {
  return std::strtod(fmt::format("{:.15g}", 1.0 - p).c_str(), nullptr);
}

std::vector<double> rounded_rule_log_probs(std::span<const double> log_probs, int digits) {
  const std::size_t n = log_probs.size();
  int d = digits;
  while (d < 15 && static_cast<double>(n) > std::pow(10.0, d)) ++d;
  const auto units = static_cast<std::int64_t>(std::llround(std::pow(10.0, d)));
  // Floors, at least one unit each; then the missing units to the largest remainders (or the
  // surplus of the one-unit minimums from the largest shares).
  std::vector<std::int64_t> a(n);
  std::vector<double> rest(n);
  std::int64_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = std::exp(log_probs[i]) * static_cast<double>(units);
    a[i] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(x)));
    rest[i] = x - static_cast<double>(a[i]);
    total += a[i];
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return rest[x] > rest[y]; });
  for (std::size_t j = 0; n > 0 && total < units; j = (j + 1) % n, ++total) ++a[order[j]];
  while (total > units) {
    const auto big = std::max_element(a.begin(), a.end());
    --*big;
    --total;
  }
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::log(static_cast<double>(a[i]) / static_cast<double>(units));
  return out;
}

namespace {

/// Each rule's written numbers rounded (the view is active), the expansions recomputed.
void round_written_probabilities(Program& program, const SugarView& view, int digits) {
  std::vector<Rule>& rules = program.grammar.rules;
  std::vector<std::size_t> rule_of(program.symbols.size(), SIZE_MAX);
  for (std::size_t r = 0; r < rules.size(); ++r) rule_of[rules[r].lhs] = r;
  const double units = std::pow(10.0, digits);
  for (SugarRule& sugar : program.sugar) {
    const std::size_t r = rule_of[sugar.lhs];
    const std::vector<SugarView::Resolved>& resolved = view.resolved(r);
    std::vector<double> rho(resolved.size());
    for (std::size_t k = 0; k < resolved.size(); ++k) rho[k] = resolved[k].log_rho;
    const std::vector<double> rounded = rounded_rule_log_probs(rho, digits);
    for (std::size_t k = 0; k < sugar.alternatives.size(); ++k) {
      SugarAlternative& a = sugar.alternatives[k];
      a.log_probability = rounded[k];
      std::size_t i = 0;
      for (SugarItem& item : a.items) {
        if (!is_optional(item)) continue;
        const double u = std::clamp(std::round(resolved[k].present[i++] * units), 1.0, units - 1);
        item.probability = u / units;
      }
    }
  }
  for (const SugarRule& sugar : program.sugar) {
    Rule& rule = rules[rule_of[sugar.lhs]];
    for (const SugarAlternative& a : sugar.alternatives) {
      std::vector<double> present;
      for (const SugarItem& item : a.items)
        if (is_optional(item)) present.push_back(item.probability);
      for (std::uint32_t k = 0; k < a.count; ++k)
        rule.productions[a.first + k].log_prob = a.log_probability + log_factor(present, k);
    }
  }
}

}  // namespace

void round_probabilities(Program& program, int digits) {
  const SugarView view(program);
  if (view.active()) {
    round_written_probabilities(program, view, digits);
    return;
  }
  for (Rule& rule : program.grammar.rules) {
    std::vector<double> log_probs;
    for (const Production& p : rule.productions) log_probs.push_back(p.log_prob);
    const std::vector<double> rounded = rounded_rule_log_probs(log_probs, digits);
    for (std::size_t k = 0; k < rule.productions.size(); ++k)
      rule.productions[k].log_prob = rounded[k];
  }
}

SugarView::SugarView(const Program& program) : p_(program) {
  const std::vector<Rule>& rules = p_.grammar.rules;
  if (p_.sugar.empty() || p_.sugar.size() != rules.size()) return;
  rule_of_.assign(p_.symbols.size(), SIZE_MAX);
  for (std::size_t r = 0; r < rules.size(); ++r)
    if (rules[r].lhs < rule_of_.size()) rule_of_[rules[r].lhs] = r;
  sugar_.assign(rules.size(), nullptr);
  for (const SugarRule& s : p_.sugar) {
    if (s.lhs >= rule_of_.size() || rule_of_[s.lhs] == SIZE_MAX) return;
    if (sugar_[rule_of_[s.lhs]] != nullptr) return;
    sugar_[rule_of_[s.lhs]] = &s;
  }
  resolved_.resize(rules.size());
  std::vector<bool> used(rules.size(), false);  // generated rules some item refers to
  for (std::size_t r = 0; r < rules.size(); ++r) {
    if (!match(r)) return;
    for (const SugarAlternative& a : sugar_[r]->alternatives)
      for (const SugarItem& item : a.items) {
        for (SymbolId s : {item.group ? item.symbol : kNoSymbol, item.repeat}) {
          if (s == kNoSymbol) continue;
          if (s >= rule_of_.size() || rule_of_[s] == SIZE_MAX) return;
          if (!sugar_[rule_of_[s]]->generated || rule_of_[s] == r) return;
          used[rule_of_[s]] = true;
        }
      }
  }
  for (std::size_t r = 0; r < rules.size(); ++r)
    if (sugar_[r]->generated && !used[r]) return;
  active_ = true;
}

bool SugarView::hidden(std::size_t r) const {
  return active_ && sugar_[r]->generated;
}

bool SugarView::match(std::size_t r) {
  const Rule& rule = p_.grammar.rules[r];
  std::uint32_t next = 0;
  for (const SugarAlternative& a : sugar_[r]->alternatives) {
    if (a.first != next) return false;
    next += a.count;
    if (next > rule.productions.size()) return false;
    Resolved out;
    if (!match_alternative(rule, a, out)) return false;
    resolved_[r].push_back(std::move(out));
  }
  return next == rule.productions.size();
}

bool SugarView::match_alternative(const Rule& rule, const SugarAlternative& a,
                                  Resolved& out) const {
  std::vector<double> stored;
  for (const SugarItem& item : a.items)
    if (is_optional(item)) stored.push_back(item.probability);
  if (stored.size() >= 31 || a.count != (1U << stored.size())) return false;
  bool as_compiled = true;
  double rho = 0.0;
  for (std::uint32_t k = 0; k < a.count; ++k) {
    const Production& pr = rule.productions[a.first + k];
    if (pr.rhs != expansion(a, k)) return false;
    as_compiled =
        as_compiled && std::abs(pr.log_prob - (a.log_probability + log_factor(stored, k))) <= 1e-12;
    rho += std::exp(pr.log_prob);
  }
  if (as_compiled) {
    out = {a.log_probability, stored};
  } else {
    // Re-estimated: ρ is the expansions' sum, each item's p the share of those that keep it.
    out.log_rho = std::log(rho);
    out.present.assign(stored.size(), 0.0);
    for (std::uint32_t k = 0; k < a.count; ++k)
      for (std::size_t i = 0; i < stored.size(); ++i)
        if (((k >> i) & 1U) == 0)
          out.present[i] += std::exp(rule.productions[a.first + k].log_prob) / rho;
    for (double p : out.present)
      if (!(p > 0.0 && p < 1.0)) return false;
    for (std::uint32_t k = 0; k < a.count; ++k)
      if (std::abs(rule.productions[a.first + k].log_prob - out.log_rho -
                   log_factor(out.present, k)) > kTolerance)
        return false;
  }
  std::size_t i = 0;
  for (const SugarItem& item : a.items) {
    double present = is_optional(item) ? out.present[i++] : 1.0;
    if (item.repeat != kNoSymbol && !match_repeat(item, present)) return false;
  }
  return true;
}

// X_PLUS -> X X_PLUS (p) | X (1 - p); for `X*` the item's p must be that p too.
bool SugarView::match_repeat(const SugarItem& item, double present) const {
  if (item.repeat >= rule_of_.size() || rule_of_[item.repeat] == SIZE_MAX) return false;
  const Rule& rule = p_.grammar.rules[rule_of_[item.repeat]];
  if (rule.productions.size() != 2) return false;
  if (rule.productions[0].rhs != std::vector<SymbolId>{item.symbol, item.repeat}) return false;
  if (rule.productions[1].rhs != std::vector<SymbolId>{item.symbol}) return false;
  const double more = std::exp(rule.productions[0].log_prob);
  if (std::abs(more + std::exp(rule.productions[1].log_prob) - 1.0) > kTolerance) return false;
  return item.op != RepeatOp::Star || std::abs(more - present) <= kTolerance;
}

std::string SugarView::items(std::size_t r, std::size_t a) const {
  const SugarAlternative& alt = sugar_[r]->alternatives[a];
  std::string s;
  std::size_t optional = 0;
  for (const SugarItem& item : alt.items) {
    if (!s.empty()) s += ' ';
    if (item.group) {
      std::size_t g = rule_of_[item.symbol];
      s += '(';
      for (std::size_t k = 0; k < sugar_[g]->alternatives.size(); ++k)
        s += fmt::format("{}{} ({})", k ? " | " : "", items(g, k),
                         format_probability(resolved_[g][k].log_rho));
      s += ')';
    } else {
      s += format_name(p_.symbols.name(item.symbol));
    }
    if (item.op == RepeatOp::None) continue;
    double log_p = item.op == RepeatOp::Plus
                       ? p_.grammar.rules[rule_of_[item.repeat]].productions[0].log_prob
                       : std::log(resolved_[r][a].present[optional]);
    if (is_optional(item)) ++optional;
    s += fmt::format("{}[{}]", op_text(item.op), format_probability(log_p));
  }
  return s;
}

std::vector<SugarView::Line> SugarView::lines(std::size_t r) const {
  std::vector<Line> out;
  for (std::size_t a = 0; a < sugar_[r]->alternatives.size(); ++a)
    out.push_back(
        {sugar_[r]->alternatives[a].first,
         fmt::format("{} ({})", items(r, a), format_probability(resolved_[r][a].log_rho))});
  return out;
}

namespace {

/// The symbol X when rule `r` is a repetition X_PLUS -> X X_PLUS | X without written statements
/// (in either order; the recursive production is moved first), else kNoSymbol.
SymbolId repeated_symbol(const Program& program, Rule& r) {
  if (r.lhs == program.grammar.start || r.productions.size() != 2) return kNoSymbol;
  auto plain = [&](const Production& p) {
    return p.block == kNoBlock || program.blocks[p.block].written.empty();
  };
  auto is_repetition = [&](const Production& more, const Production& last) {
    return more.rhs.size() == 2 && more.rhs[1] == r.lhs && more.rhs[0] != r.lhs &&
           last.rhs == std::vector<SymbolId>{more.rhs[0]} && plain(more) && plain(last);
  };
  if (is_repetition(r.productions[1], r.productions[0]))
    std::swap(r.productions[0], r.productions[1]);
  return is_repetition(r.productions[0], r.productions[1]) ? r.productions[0].rhs[0] : kNoSymbol;
}

}  // namespace

void sugar_repetitions(Program& program) {
  std::vector<Rule>& rules = program.grammar.rules;
  std::vector<SymbolId> repeated(program.symbols.size(), kNoSymbol);
  bool any = false;
  for (Rule& r : rules) {
    if (r.lhs >= repeated.size()) return;
    repeated[r.lhs] = repeated_symbol(program, r);
    any = any || repeated[r.lhs] != kNoSymbol;
  }
  if (!any || !program.sugar.empty()) return;
  for (const Rule& r : rules) {
    SugarRule out;
    out.lhs = r.lhs;
    out.generated = repeated[r.lhs] != kNoSymbol;
    for (std::uint32_t k = 0; k < r.productions.size(); ++k) {
      SugarAlternative a;
      a.first = k;
      a.log_probability = r.productions[k].log_prob;
      for (SymbolId s : r.productions[k].rhs) {
        SugarItem item;
        item.symbol = s;
        if (!out.generated && s < repeated.size() && repeated[s] != kNoSymbol) {
          item.symbol = repeated[s];
          item.op = RepeatOp::Plus;
          item.repeat = s;
        }
        a.items.push_back(item);
      }
      out.alternatives.push_back(std::move(a));
    }
    program.sugar.push_back(std::move(out));
  }
  // A repetition that only other repetitions use (or none) cannot be written as `X+`.
  if (!SugarView(program).active()) program.sugar.clear();
}

}  // namespace mpg::ir
