// SPDX-License-Identifier: Apache-2.0
// Desugaring of repetitions, options and groups (frontend/): a group becomes a rule of its own, a
// repetition `X+` the right-recursive `X_PLUS -> X X_PLUS (p) | X (1 - p)`, and an alternative
// with `?` or `*` items the 2^n plain alternatives it stands for, each weighted by the product of
// p (the item is there) and 1 - p (it is left out). `X*` is `X_PLUS` left out with 1 - p.
#include "frontend/desugar.hpp"

#include <fmt/format.h>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "ir/printer_sugar.hpp"

namespace mpg::frontend {

namespace {

constexpr double kDefaultRepeatProbability = 0.5;

/// One unit of an alternative after its groups and repetitions are named: a symbol, perhaps
/// optional with probability p of being there.
struct Unit {
  ast::Name name;
  bool optional = false;
  double p = 1.0;
};

const char* op_text(ast::Repeat r) {
  return r == ast::Repeat::Optional ? "?" : r == ast::Repeat::Plus ? "+" : "*";
}

class Desugarer {
 public:
  Desugarer(ParsedProgram& parsed, Diagnostics& diagnostics)
      : parsed_(parsed), diagnostics_(diagnostics) {}

  bool run();

 private:
  void take_names();
  std::string fresh(const std::string& base);
  void expand(ast::Alternative& alt, const std::string& top, int& groups);
  Unit unit_of(ast::Item& item, const std::string& top, int& groups);
  std::string group_rule(ast::Item& item, const std::string& top, int& groups);
  std::string repeat_rule(const ast::Name& base, double p, SourceRange where);
  double probability_of(ast::Item& item);

  ParsedProgram& parsed_;
  Diagnostics& diagnostics_;
  std::set<std::string> taken_;
  std::map<std::pair<std::string, double>, std::string> repeats_;  // (base, p) ↦ rule
  std::deque<ast::Rule> generated_;  // stable: groups are filled in after their slot is taken
};

/// Calls `f` on every expression of `stmts`, nested ones included.
template <typename F>
void each_expr(const std::vector<ast::Stmt>& stmts, F&& f) {
  auto walk = [&](auto&& self, const ast::Expr* e) -> void {
    if (e == nullptr) return;
    f(*e);
    for (const ast::Expr* a : e->args) self(self, a);
  };
  for (const ast::Stmt& st : stmts) {
    walk(walk, st.target);
    walk(walk, st.value);
    each_expr(st.body, f);
  }
}

/// The statements of an alternative may name only the symbols that every expansion has as an
/// occurrence: not an optional `B?`, not a symbol inside a repetition or a group. Reports each
/// such name and drops the statements, so the checker reports nothing more about them.
void check_statement_names(ast::Alternative& alt, const std::string& lhs,
                           Diagnostics& diagnostics) {
  if (alt.block.empty()) return;
  std::set<std::string> direct{lhs}, optional;
  for (const ast::Item& item : alt.items) {
    if (!item.group_rule.empty()) continue;
    if (item.repeat == ast::Repeat::None) direct.insert(item.symbol.text);
    if (item.repeat == ast::Repeat::Optional) optional.insert(item.symbol.text);
  }
  bool bad = false;
  each_expr(alt.block, [&](const ast::Expr& e) {
    if (e.kind != ast::ExprKind::Name) return;
    const std::string name(e.text);
    if (direct.count(name) > 0) return;
    const bool is_optional = optional.count(name) > 0;
    bool inside = false;
    for (const ast::Name& n : alt.symbols) inside = inside || n.text == name;
    if (!is_optional && !inside) return;
    bad = true;
    auto& d = diagnostics.error(
        e.text_range, is_optional ? fmt::format("'{}' may be left out here ('{}?'), so the "
                                                "statements cannot name it",
                                                name, name)
                                  : fmt::format("'{}' is inside a repetition or a group here, so "
                                                "the statements cannot name it",
                                                name));
    d.notes.push_back({{},
                       "statements name the symbols that every expansion of the alternative has "
                       "(docs/language.md, \"Repetition, options and groups\")"});
  });
  if (bad) alt.block.clear();
}

bool uses_sugar(const ast::Alternative& alt) {
  for (const ast::Item& item : alt.items)
    if (!item.group.empty() || item.repeat != ast::Repeat::None) return true;
  return false;
}

void Desugarer::take_names() {
  auto take_file = [&](const ast::File& f) {
    for (const ast::TerminalDecl& t : f.terminals)
      for (const ast::Name& n : t.symbols) taken_.insert(n.text);
    for (const ast::Rule& r : f.rules) {
      taken_.insert(r.lhs.text);
      for (const ast::Alternative& a : r.alternatives)
        for (const ast::Name& n : a.symbols) taken_.insert(n.text);
    }
  };
  for (const ast::File& m : parsed_.modules) take_file(m);
  take_file(parsed_.main);
}

std::string Desugarer::fresh(const std::string& base) {
  std::string name = base;
  for (int k = 2; taken_.count(name) > 0; ++k) name = fmt::format("{}_{}", base, k);
  taken_.insert(name);
  return name;
}

double Desugarer::probability_of(ast::Item& item) {
  double p = item.repeat_probability.value_or(kDefaultRepeatProbability);
  if (!(p > 0.0 && p < 1.0)) {
    diagnostics_.error(
        item.repeat_probability_range,
        fmt::format(
            "probability {:.10g} of '{}' is outside (0, 1); it is the probability of {}", p,
            op_text(item.repeat),
            item.repeat == ast::Repeat::Optional ? "the item being there" : "one more repetition"));
    p = kDefaultRepeatProbability;
  }
  item.repeat_probability = p;
  return p;
}

std::string Desugarer::group_rule(ast::Item& item, const std::string& top, int& groups) {
  ast::Rule& rule = generated_.emplace_back();
  rule.origin = ast::RuleOrigin::Group;
  rule.lhs = {fresh(fmt::format("{}_G{}", top, ++groups)), item.symbol.range};
  rule.range = item.symbol.range;
  rule.alternatives = std::move(item.group);
  item.group.clear();
  for (ast::Alternative& alt : rule.alternatives) expand(alt, top, groups);
  item.group_rule = rule.lhs.text;
  return rule.lhs.text;
}

std::string Desugarer::repeat_rule(const ast::Name& base, double p, SourceRange where) {
  auto [it, fresh_key] = repeats_.emplace(std::make_pair(base.text, p), std::string());
  if (!fresh_key) return it->second;
  it->second = fresh(base.text + "_PLUS");
  ast::Rule& rule = generated_.emplace_back();
  rule.origin = ast::RuleOrigin::Repetition;
  rule.lhs = {it->second, where};
  rule.range = where;
  const ast::Name self{it->second, where};
  for (int more = 1; more >= 0; --more) {
    ast::Alternative& alt = rule.alternatives.emplace_back();
    alt.range = where;
    alt.probability = more ? p : ir::complement_probability(p);
    alt.probability_range = where;
    ast::Expansion& e = alt.expansions.emplace_back();
    e.symbols = {base};
    if (more) e.symbols.push_back(self);
    for (const ast::Name& n : e.symbols) {
      ast::Item& i = alt.items.emplace_back();
      i.symbol = n;
      i.range = n.range;
    }
    alt.symbols = e.symbols;
  }
  return it->second;
}

Unit Desugarer::unit_of(ast::Item& item, const std::string& top, int& groups) {
  Unit unit;
  unit.name = item.symbol;
  if (!item.group.empty()) unit.name.text = group_rule(item, top, groups);
  if (item.repeat == ast::Repeat::None) return unit;
  unit.p = probability_of(item);
  unit.optional = item.repeat != ast::Repeat::Plus;
  if (item.repeat == ast::Repeat::Optional) return unit;
  item.repeat_rule = repeat_rule(unit.name, unit.p, item.range);
  unit.name = {item.repeat_rule, item.range};
  return unit;
}

void Desugarer::expand(ast::Alternative& alt, const std::string& top, int& groups) {
  std::vector<Unit> units;
  for (ast::Item& item : alt.items) units.push_back(unit_of(item, top, groups));
  check_statement_names(alt, top, diagnostics_);
  std::vector<std::size_t> optional;
  for (std::size_t i = 0; i < units.size(); ++i)
    if (units[i].optional) optional.push_back(i);
  if (optional.size() > static_cast<std::size_t>(kMaxOptionalItems)) {
    diagnostics_.error(alt.range,
                       fmt::format("this alternative has {} optional items ('?' and '*'); at most "
                                   "{} are allowed, as it stands for 2^n alternatives",
                                   optional.size(), kMaxOptionalItems));
    // One expansion with every item, so that nothing else is reported for it.
    ast::Expansion& all = alt.expansions.emplace_back();
    for (const Unit& u : units) all.symbols.push_back(u.name);
    return;
  }
  const std::uint32_t combinations = 1U << optional.size();
  for (std::uint32_t absent = 0; absent < combinations; ++absent) {
    ast::Expansion e;
    e.absent = absent;
    for (std::size_t i = 0, k = 0; i < units.size(); ++i) {
      if (!units[i].optional) {
        e.symbols.push_back(units[i].name);
        continue;
      }
      bool out = ((absent >> k++) & 1U) != 0;
      e.log_factor += std::log(out ? ir::complement_probability(units[i].p) : units[i].p);
      if (!out) e.symbols.push_back(units[i].name);
    }
    if (e.symbols.empty()) {
      auto& d = diagnostics_.error(alt.range,
                                   "this alternative can be empty: every item is "
                                   "optional ('?' or '*')");
      d.notes.push_back({{}, "there are no empty productions; make one item required"});
      continue;
    }
    alt.expansions.push_back(std::move(e));
  }
}

bool Desugarer::run() {
  ast::File& main = parsed_.main;
  bool sugar = false;
  for (const ast::Rule& r : main.rules)
    for (const ast::Alternative& a : r.alternatives) sugar = sugar || uses_sugar(a);
  if (!sugar) {
    // The common case: every alternative is its one plain expansion.
    for (ast::Rule& r : main.rules)
      for (ast::Alternative& a : r.alternatives) {
        a.expansions.resize(1);
        a.expansions[0].symbols = a.symbols;
      }
    return false;
  }
  take_names();
  for (ast::Rule& r : main.rules) {
    int groups = 0;
    for (ast::Alternative& a : r.alternatives) expand(a, r.lhs.text, groups);
  }
  for (ast::Rule& r : generated_) main.rules.push_back(std::move(r));
  return true;
}

}  // namespace

bool desugar(ParsedProgram& parsed, Diagnostics& diagnostics) {
  return Desugarer(parsed, diagnostics).run();
}

}  // namespace mpg::frontend
