// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): declarations, symbols, rules and probabilities, grammar
// well-formedness (reachable, productive), then one block per production via BlockBuilder.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <map>

#include "frontend/checker.hpp"
#include "frontend/parser.hpp"
#include "util/files.hpp"
#include "util/memory.hpp"

namespace mpg::frontend {

namespace {

/// Expressions and statements in a statement list and everything nested in it.
struct NodeCount {
  std::size_t exprs = 0;
  std::size_t stmts = 0;
};

std::size_t count_exprs(const ast::Expr* e) {
  if (e == nullptr) return 0;
  std::size_t n = 1;
  for (const ast::Expr* a : e->args) n += count_exprs(a);
  return n;
}

void count_nodes(const std::vector<ast::Stmt>& stmts, NodeCount& count) {
  for (const ast::Stmt& s : stmts) {
    ++count.stmts;
    count.exprs += count_exprs(s.target) + count_exprs(s.value);
    count_nodes(s.body, count);
  }
}

class Checker {
 public:
  Checker(const ParsedProgram& parsed, const CompileOptions& options, Diagnostics& diagnostics)
      : parsed_(parsed),
        options_(options),
        diagnostics_(diagnostics),
        lowering_(program_, diagnostics) {}

  std::optional<ir::Program> run();

 private:
  void add_intrinsics();
  void declare_terminals(const ast::File& f, ir::ModuleId origin);
  void declare_rules(const ast::File& f);
  void declare_attributes(const ast::File& f, ir::ModuleId origin);
  void layout_attributes();
  void terminal_values(const ast::File& f, ir::ModuleId origin);
  void declare_externs(const ast::File& f, ir::ModuleId origin);
  void declare_schemes(const ast::File& f, ir::ModuleId origin);
  void declare_start();
  void lower_rules();
  void lower_rule(std::size_t r, BlockBuilder& builder);
  /// Resolves the symbols of `x` into `p`; an undefined one is reported, left out of `p`, and
  /// its did-you-mean candidate, if it has one, added to `guesses`.
  bool resolve_expansion(const ast::Expansion& x, ir::Production& p, BlockInput& input,
                         std::vector<ir::SymbolId>& guesses);
  void resolve_probabilities(ir::Rule& rule, const ast::Rule& src, double given, int missing,
                             const std::vector<double>& factor, std::vector<double>& log_rho);
  void record_sugar();
  void lower_start();
  void check_grammar();
  void reserve_arenas();
  /// A module the program does not use that declares terminal attribute `attribute`, or "".
  std::string module_declaring(const std::string& attribute) const;
  std::vector<ir::Param> lower_params(const std::vector<ast::Param>& params, bool builtin);
  template <typename F>
  void each_file(F&& f) {
    for (std::size_t i = 0; i < parsed_.modules.size(); ++i)
      f(parsed_.modules[i], static_cast<ir::ModuleId>(i + 1));
    f(parsed_.main, ir::kMainModule);
  }
  std::vector<std::string> symbol_names(ir::SymbolKind kind) const {
    std::vector<std::string> out;
    for (ir::SymbolId i = 0; i < program_.symbols.size(); ++i)
      if (program_.symbols[i].kind == kind) out.push_back(program_.symbols[i].name);
    return out;
  }

  const ParsedProgram& parsed_;
  const CompileOptions& options_;
  Diagnostics& diagnostics_;
  ir::Program program_;
  StatementLowering lowering_;
  std::vector<const ast::Scheme*> schemes_;
  std::vector<const ast::Rule*> rule_ast_;             // parallel to program_.grammar.rules
  std::optional<std::vector<std::string>> all_names_;  // "did you mean" candidates
  std::vector<std::vector<double>> log_rho_;  // per rule, ln ρ of each written alternative
  std::vector<BrokenProduction> broken_;      // productions dropped for an undefined symbol
};

void Checker::add_intrinsics() {
  for (const char* name :
       {"producible", "empty", "len", "point", "min", "max", "range", "append", "remove"}) {
    ir::Function f;
    f.name = name;
    f.intrinsic = true;
    // The pure builtins' results follow from their arguments (lower_builtins.cpp); what is
    // recorded here is their most general form.
    std::string_view n = name;
    f.result = n == "len"                       ? ir::kIntType
               : n == "point"                   ? ir::kPointType
               : n == "min" || n == "max"       ? ir::kNumberType
               : n == "range"                   ? program_.types.list_of(ir::kIntType)
               : n == "append" || n == "remove" ? ir::kEmptyListType
                                                : ir::kBoolType;
    program_.functions.push_back(std::move(f));
  }
}

void Checker::declare_terminals(const ast::File& f, ir::ModuleId origin) {
  for (const ast::TerminalDecl& d : f.terminals) {
    ir::TerminalDecl out;
    out.range = d.range;
    out.origin = origin;
    for (const ast::Name& n : d.symbols) {
      if (auto existing = program_.symbols.find(n.text)) {
        auto& e = diagnostics_.error(n.range, fmt::format("duplicate terminal '{}'", n.text));
        e.notes.push_back({program_.symbols[*existing].range, "previously declared here"});
        continue;
      }
      out.symbols.push_back(program_.symbols.intern(n.text, ir::SymbolKind::Terminal, n.range));
    }
    program_.terminal_decls.push_back(std::move(out));
  }
}

void Checker::declare_rules(const ast::File& f) {
  if (f.is_module && !f.rules.empty())
    diagnostics_.error(f.rules.front().range, "modules cannot define rules");
  for (const ast::Rule& r : f.rules) {
    if (f.is_module) break;
    if (auto existing = program_.symbols.find(r.lhs.text)) {
      const ir::Symbol& s = program_.symbols[*existing];
      auto& e = diagnostics_.error(
          r.lhs.range,
          s.kind == ir::SymbolKind::Terminal
              ? fmt::format("'{}' is a terminal and cannot have a rule", r.lhs.text)
              : fmt::format("duplicate rule for '{}'; add alternatives with '|'", r.lhs.text));
      e.notes.push_back({s.range, s.kind == ir::SymbolKind::Terminal ? "declared as a terminal here"
                                                                     : "first defined here"});
      continue;
    }
    ir::Rule rule;
    rule.lhs = program_.symbols.intern(r.lhs.text, ir::SymbolKind::NonTerminal, r.lhs.range);
    rule.range = r.lhs.range;
    program_.grammar.rules.push_back(std::move(rule));
    rule_ast_.push_back(&r);
  }
}

void Checker::declare_attributes(const ast::File& f, ir::ModuleId origin) {
  for (const ast::Attributes& block : f.attributes) {
    ir::AttrGroup group;
    group.scope = block.scope;
    group.range = block.range;
    group.origin = origin;
    for (const ast::Name& n : block.symbols) {
      auto id = program_.symbols.find(n.text);
      if (!id) {
        diagnostics_.error(n.range, fmt::format("attributes for unknown symbol '{}'", n.text));
        continue;
      }
      group.symbols.push_back(*id);
    }
    for (const ast::AttrDecl& a : block.attrs) {
      ir::AttrDecl decl;
      decl.name = a.name.text;
      decl.kind = a.kind;
      decl.host = a.host;
      decl.type = lowering_.resolve_type(a.type, false);
      decl.range = a.name.range;
      decl.origin = origin;
      if (a.host && a.kind != ir::AttrKind::Synthesized)
        diagnostics_.error(a.range,
                           "an extern attribute is computed by the runtime, so it must "
                           "be synthesized");
      if (a.default_value)
        decl.default_value = lowering_.lower_constant(*a.default_value, decl.type);
      program_.attributes.push_back(std::move(decl));
      group.attributes.push_back(static_cast<ir::AttrId>(program_.attributes.size() - 1));
    }
    program_.attr_groups.push_back(std::move(group));
  }
}

void Checker::layout_attributes() {
  program_.symbol_attributes.assign(program_.symbols.size(), {});
  auto add = [&](ir::SymbolId s, ir::AttrId a) {
    auto& list = program_.symbol_attributes[s];
    for (ir::AttrId other : list) {
      if (program_.attributes[other].name != program_.attributes[a].name) continue;
      auto& e =
          diagnostics_.error(program_.attributes[a].range,
                             fmt::format("duplicate attribute '{}' for '{}'",
                                         program_.attributes[a].name, program_.symbols.name(s)));
      e.notes.push_back({program_.attributes[other].range, "previously declared here"});
      return;
    }
    list.push_back(a);
  };
  for (int pass = 0; pass < 2; ++pass)
    for (const ir::AttrGroup& g : program_.attr_groups) {
      if ((pass == 0) == (g.scope == ir::AttrScope::Symbols)) continue;
      for (ir::AttrId a : g.attributes) {
        if (g.scope == ir::AttrScope::Symbols) {
          for (ir::SymbolId s : g.symbols) add(s, a);
          continue;
        }
        auto kind = g.scope == ir::AttrScope::AllTerminals ? ir::SymbolKind::Terminal
                                                           : ir::SymbolKind::NonTerminal;
        for (ir::SymbolId s = 0; s < program_.symbols.size(); ++s)
          if (program_.symbols[s].kind == kind) add(s, a);
      }
    }
}

void Checker::terminal_values(const ast::File& f, ir::ModuleId origin) {
  std::size_t index = 0;
  for (ir::TerminalDecl& decl : program_.terminal_decls) {
    if (decl.origin != origin) continue;
    const ast::TerminalDecl& d = f.terminals[index++];
    for (const auto& [name, value] : d.values) {
      std::optional<ir::AttrId> found;
      bool all = !decl.symbols.empty();
      for (ir::SymbolId s : decl.symbols) {
        int i = -1;
        for (std::size_t k = 0; k < program_.symbol_attributes[s].size(); ++k)
          if (program_.attributes[program_.symbol_attributes[s][k]].name == name.text)
            i = static_cast<int>(k);
        if (i < 0)
          all = false;
        else
          found = program_.symbol_attributes[s][static_cast<std::size_t>(i)];
      }
      if (!found || !all) {
        auto& e = diagnostics_.error(
            name.range, fmt::format("unknown attribute '{}' for terminal{} {}", name.text,
                                    decl.symbols.size() == 1 ? "" : "s",
                                    d.symbols.empty() ? "" : "'" + d.symbols[0].text + "'"));
        if (std::string m = module_declaring(name.text); !m.empty())
          e.notes.push_back({{},
                             fmt::format("module '{}' declares '{}' for terminals: add "
                                         "'use {}'",
                                         m, name.text, m)});
        continue;
      }
      const ir::AttrDecl& a = program_.attributes[*found];
      if (a.kind != ir::AttrKind::Inherited || a.host) {
        diagnostics_.error(name.range, fmt::format("only inherited attributes can be given in a "
                                                   "terminal declaration; '{}' is not",
                                                   name.text));
        continue;
      }
      decl.values.emplace_back(*found, lowering_.lower_constant(*value, a.type));
    }
  }
}

std::string Checker::module_declaring(const std::string& attribute) const {
  if (!options_.resolve_module) return {};
  for (const std::string& m : options_.module_names) {
    if (std::any_of(program_.uses.begin(), program_.uses.end(),
                    [&](const ir::ModuleUse& u) { return u.name == m; }))
      continue;
    auto text = options_.resolve_module(m);
    if (!text) continue;
    SourceManager sources;
    Diagnostics scratch;
    FileId id = sources.add(m + ".mpg", std::move(*text));
    auto file = parse(sources, id, scratch, options_.max_nesting);
    if (!file) continue;
    for (const ast::Attributes& block : file->attributes)
      if (block.scope == ir::AttrScope::AllTerminals)
        for (const ast::AttrDecl& a : block.attrs)
          if (a.name.text == attribute) return m;
  }
  return {};
}

std::vector<ir::Param> Checker::lower_params(const std::vector<ast::Param>& params, bool builtin) {
  std::vector<ir::Param> out;
  for (const ast::Param& p : params) {
    ir::Param q;
    q.name = p.name.text;
    q.type = lowering_.resolve_type(p.type, builtin);
    q.inout = p.inout;
    q.range = p.range;
    if (p.inout && !builtin) diagnostics_.error(p.range, "only builtin parameters can be inout");
    if (p.default_value) q.default_value = lowering_.lower_constant(*p.default_value, q.type);
    for (const ir::Param& other : out)
      if (other.name == q.name)
        diagnostics_.error(p.name.range, fmt::format("duplicate parameter '{}'", q.name));
    out.push_back(std::move(q));
  }
  return out;
}

void Checker::declare_externs(const ast::File& f, ir::ModuleId origin) {
  for (const ast::Extern& e : f.externs) {
    if (auto existing = program_.find_function(e.name.text)) {
      auto& d =
          diagnostics_.error(e.name.range, fmt::format("duplicate builtin '{}'", e.name.text));
      if (program_.functions[*existing].intrinsic)
        d.notes.push_back({{}, "it is built in"});
      else
        d.notes.push_back({program_.functions[*existing].range, "previously declared here"});
      continue;
    }
    ir::Function fn;
    fn.name = e.name.text;
    fn.params = lower_params(e.params, true);
    fn.result = e.result ? lowering_.resolve_type(*e.result, false) : ir::kVoidType;
    fn.range = e.name.range;
    fn.origin = origin;
    program_.functions.push_back(std::move(fn));
  }
}

void Checker::declare_schemes(const ast::File& f, ir::ModuleId origin) {
  for (const ast::Scheme& s : f.schemes) {
    ir::Scheme out;
    out.kind = s.kind;
    out.symbol_var = s.symbol_var.text;
    out.lhs_var = s.lhs_var.text;
    out.range = s.range;
    out.origin = origin;
    if (s.kind == ir::SchemeKind::Start) {
      out.params = lower_params(s.params, false);
      if (s.kind == ir::SchemeKind::Start)
        for (const ir::Param& p : out.params) program_.start_params.push_back(p);
    } else if (s.symbol_var.text == s.lhs_var.text) {
      diagnostics_.error(s.lhs_var.range, "the scheme's two variables need different names");
    }
    // Keep the template for the printer; it is type-checked per symbol when applied.
    Diagnostics scratch;
    StatementLowering templ(program_, scratch);
    Scope scope;
    scope.occurrences = {ir::kNoSymbol, ir::kNoSymbol};
    scope.attr_offset = {0, 0};
    scope.scheme = &s;
    scope.scheme_target = 1;
    scope.start_block = s.kind == ir::SchemeKind::Start;
    scope.params = &out.params;
    scope.template_mode = true;
    out.body = templ.lower_block(s.body, scope);
    program_.schemes.push_back(std::move(out));
    schemes_.push_back(&s);
  }
}

void Checker::declare_start() {
  const auto& starts = parsed_.main.starts;
  for (std::size_t i = 1; i < starts.size(); ++i) {
    auto& e = diagnostics_.error(starts[i].range, "duplicate start declaration");
    e.notes.push_back({starts[0].range, "the start symbol is declared here"});
  }
  std::string name = starts.empty() ? "START" : starts[0].symbol.text;
  SourceRange where = starts.empty() ? parsed_.main.name.range : starts[0].symbol.range;
  auto id = program_.symbols.find(name);
  if (!id) {
    auto& e = diagnostics_.error(
        where, starts.empty() ? "no start symbol: declare one with 'start NAME' "
                                "or define a rule for START"
                              : fmt::format("start symbol '{}' has no rule{}", name, [&] {
                                  std::string c =
                                      closest_name(name, symbol_names(ir::SymbolKind::NonTerminal));
                                  return c.empty() ? std::string() : "; did you mean '" + c + "'?";
                                }()));
    (void)e;
    return;
  }
  if (program_.symbols.is_terminal(*id)) {
    diagnostics_.error(where, fmt::format("the start symbol '{}' is a terminal", name));
    return;
  }
  program_.grammar.start = *id;
  program_.start_range = where;
  if (!starts.empty()) {
    std::vector<ir::Param> user = lower_params(starts[0].params, false);
    program_.user_start_param_count = static_cast<std::uint32_t>(user.size());
    for (const ir::Param& scheme_param : program_.start_params)
      for (const ir::Param& p : user)
        if (p.name == scheme_param.name)
          diagnostics_.error(p.range, fmt::format("start parameter '{}' is already a parameter "
                                                  "of the start scheme",
                                                  p.name));
    user.insert(user.end(), program_.start_params.begin(), program_.start_params.end());
    program_.start_params = std::move(user);
    program_.start_has_written_block = starts[0].has_block;
  }
}

// Sizes the expression and statement arenas once, from what the parser made: each AST node
// lowers to at most one node, each right-hand occurrence adds an Eval statement and the
// instances of the schemes that apply to it. Tight bounds, so lowering never reallocates and
// never reserves much memory that it leaves untouched.
void Checker::reserve_arenas() {
  std::size_t exprs = 0, stmts = 0;
  each_file([&](const ast::File& f, ir::ModuleId) {
    exprs += f.expr_count;
    stmts += f.stmt_count;
  });
  NodeCount per_kind[3];  // scheme bodies by ir::SchemeKind
  for (const ast::Scheme* scheme : schemes_)
    count_nodes(scheme->body, per_kind[static_cast<std::size_t>(scheme->kind)]);
  auto add_instance = [&](ir::SchemeKind kind) {
    exprs += per_kind[static_cast<std::size_t>(kind)].exprs;
    stmts += per_kind[static_cast<std::size_t>(kind)].stmts;
  };
  for (const ast::Rule* rule : rule_ast_)
    for (const ast::Alternative& alt : rule->alternatives) {
      if (alt.expansions.size() > 1) {  // its statements are lowered once per expansion
        NodeCount block;
        count_nodes(alt.block, block);
        exprs += block.exprs * (alt.expansions.size() - 1);
        stmts += block.stmts * (alt.expansions.size() - 1);
      }
      for (const ast::Expansion& x : alt.expansions) {
        stmts += x.symbols.size();  // the Eval points
        if (schemes_.empty()) continue;
        for (const ast::Name& n : x.symbols)
          if (auto id = program_.symbols.find(n.text))
            add_instance(program_.symbols.is_terminal(*id) ? ir::SchemeKind::Terminal
                                                           : ir::SchemeKind::NonTerminal);
      }
    }
  stmts += 1;  // the start block's Eval
  add_instance(ir::SchemeKind::Start);
  program_.exprs.reserve(program_.exprs.size() + exprs);
  program_.stmts.reserve(program_.stmts.size() + stmts);
  advise_huge_pages(program_.exprs.data(), program_.exprs.capacity() * sizeof(ir::Expr));
  advise_huge_pages(program_.stmts.data(), program_.stmts.capacity() * sizeof(ir::Stmt));
}

/// How messages name a rule: `'S'`, or "the group" for one desugar() made of `( … )`.
std::string rule_title(const ast::Rule& r) {
  return r.origin == ast::RuleOrigin::Group ? std::string("the group") : "'" + r.lhs.text + "'";
}

void Checker::lower_rules() {
  BlockBuilder builder(program_, diagnostics_, schemes_);
  log_rho_.resize(program_.grammar.rules.size());
  for (std::size_t r = 0; r < program_.grammar.rules.size(); ++r) lower_rule(r, builder);
  if (parsed_.sugar) record_sugar();
}

// What the printer needs to write the rules back as written (ir::SugarRule).
void Checker::record_sugar() {
  auto id_of = [&](const std::string& name) {
    return program_.symbols.find(name).value_or(ir::kNoSymbol);
  };
  for (std::size_t r = 0; r < program_.grammar.rules.size(); ++r) {
    const ast::Rule& src = *rule_ast_[r];
    ir::SugarRule out;
    out.lhs = program_.grammar.rules[r].lhs;
    out.generated = src.origin != ast::RuleOrigin::Written;
    std::uint32_t first = 0;
    for (std::size_t a = 0; a < src.alternatives.size(); ++a) {
      const ast::Alternative& alt = src.alternatives[a];
      ir::SugarAlternative written;
      written.first = first;
      written.count = static_cast<std::uint32_t>(alt.expansions.size());
      written.log_probability = log_rho_[r][a];
      first += written.count;
      for (const ast::Item& item : alt.items) {
        ir::SugarItem i;
        i.group = !item.group_rule.empty();
        i.symbol = id_of(i.group ? item.group_rule : item.symbol.text);
        i.op = item.repeat;
        if (!item.repeat_rule.empty()) i.repeat = id_of(item.repeat_rule);
        i.probability = item.repeat_probability.value_or(i.probability);
        written.items.push_back(i);
      }
      out.alternatives.push_back(std::move(written));
    }
    program_.sugar.push_back(std::move(out));
  }
}

bool Checker::resolve_expansion(const ast::Expansion& x, ir::Production& p, BlockInput& input,
                                std::vector<ir::SymbolId>& guesses) {
  bool ok = true;
  for (const ast::Name& n : x.symbols) {
    auto id = program_.symbols.find(n.text);
    input.occurrence_ranges.push_back(n.range);
    if (!id) {
      // The "did you mean" candidates, gathered once at the first undefined symbol (not per
      // error: 20,000 undefined symbols in a 20,000-rule file would copy 4e8 names).
      if (!all_names_) {
        all_names_ = symbol_names(ir::SymbolKind::NonTerminal);
        for (auto& t : symbol_names(ir::SymbolKind::Terminal)) all_names_->push_back(t);
      }
      std::string c = closest_name(n.text, *all_names_);
      auto& e =
          diagnostics_.error(n.range, fmt::format("undefined symbol '{}'{}", n.text,
                                                  c.empty() ? "" : "; did you mean '" + c + "'?"));
      if (auto guess = program_.symbols.find(c)) guesses.push_back(*guess);
      if (c.empty())
        e.notes.push_back({{},
                           "declare terminals with 'terminal NAME'; non-terminals need a "
                           "rule 'NAME -> …'"});
      ok = false;
      input.occurrences.push_back(ir::kNoSymbol);
      continue;
    }
    p.rhs.push_back(*id);
    input.occurrences.push_back(*id);
  }
  return ok;
}

// One production per expansion of each alternative (docs/language.md, "Repetition, options and
// groups"): ln ρ of the alternative plus the expansion's factor.
void Checker::lower_rule(std::size_t r, BlockBuilder& builder) {
  ir::Rule& rule = program_.grammar.rules[r];
  const ast::Rule& src = *rule_ast_[r];
  double given = 0.0;
  int missing = 0;
  bool bad = false;
  std::map<std::vector<ir::SymbolId>, std::size_t> seen;  // right-hand side ↦ production
  std::vector<double> factor;                             // per production
  std::vector<bool> optional;  // per production: its alternative has `?` or `*` items
  for (const ast::Alternative& alt : src.alternatives) {
    std::optional<double> log_rho;
    log_rho_[r].push_back(std::nan(""));
    if (alt.probability) {
      double rho = *alt.probability;
      if (!(rho > 0.0 && rho <= 1.0)) {
        diagnostics_.error(alt.probability_range,
                           fmt::format("probability {:.10g} is outside (0, 1]", rho));
        bad = true;
      } else {
        given += rho;
        log_rho = std::log(rho);
        log_rho_[r].back() = *log_rho;
      }
    } else {
      ++missing;
    }
    for (const ast::Expansion& x : alt.expansions) {
      ir::Production p;
      p.range = alt.range;
      BlockInput input;
      input.occurrences = {rule.lhs};
      input.occurrence_ranges = {src.lhs.range};
      const std::size_t first_error = diagnostics_.all().size();
      std::vector<ir::SymbolId> guesses;
      bool ok = resolve_expansion(x, p, input, guesses);
      bad = bad || !ok;
      if (!ok)
        broken_.push_back(
            {r, rule.productions.size(), std::move(guesses),
             first_error < diagnostics_.all().size() ? first_error : std::string::npos});
      p.log_prob = log_rho ? *log_rho + x.log_factor : std::nan("");
      factor.push_back(x.log_factor);
      optional.push_back(alt.expansions.size() > 1);
      if (ok) {
        auto [it, fresh] = seen.emplace(p.rhs, rule.productions.size());
        if (!fresh) {
          auto& e = diagnostics_.error(
              alt.range, fmt::format("duplicate alternative for {}", rule_title(src)));
          e.notes.push_back({rule.productions[it->second].range, "the same alternative is here"});
          if (alt.expansions.size() > 1 || optional[it->second])
            e.notes.push_back({{},
                               "an alternative with '?' or '*' stands for every choice of its "
                               "optional items, with and without each"});
        }
        input.written = &alt.block;
        program_.blocks.push_back(builder.build(input));
        p.block = static_cast<ir::BlockId>(program_.blocks.size() - 1);
      }
      rule.productions.push_back(std::move(p));
    }
  }
  if (!bad) resolve_probabilities(rule, src, given, missing, factor, log_rho_[r]);
}

void Checker::resolve_probabilities(ir::Rule& rule, const ast::Rule& src, double given, int missing,
                                    const std::vector<double>& factor,
                                    std::vector<double>& log_rho) {
  // Alternatives without a probability share what the others leave.
  if (missing > 0) {
    double rest = 1.0 - given;
    if (rest <= options_.probability_tolerance) {
      diagnostics_.error(src.lhs.range,
                         fmt::format("the probabilities of {} already sum to {}, leaving "
                                     "nothing for its {} alternative{} without one",
                                     rule_title(src), given, missing, missing == 1 ? "" : "s"));
      return;
    }
    const double share = std::log(rest / missing);
    for (std::size_t k = 0; k < rule.productions.size(); ++k)
      if (std::isnan(rule.productions[k].log_prob))
        rule.productions[k].log_prob = share + factor[k];
    for (double& l : log_rho)
      if (std::isnan(l)) l = share;
    given = 1.0;
  }
  if (std::abs(given - 1.0) <= options_.probability_tolerance) return;
  if (options_.renormalize) {
    for (ir::Production& p : rule.productions) p.log_prob -= std::log(given);
    for (double& l : log_rho) l -= std::log(given);
    diagnostics_.warning(Warning::Renormalized, src.lhs.range,
                         fmt::format("the probabilities of {} summed to {:.10g}; rescaled to 1",
                                     rule_title(src), given));
  } else {
    auto& e = diagnostics_.error(
        src.lhs.range,
        fmt::format("the probabilities of {} sum to {:.10g}, not 1", rule_title(src), given));
    e.notes.push_back({{}, "use --renormalize to rescale them"});
  }
}

void Checker::lower_start() {
  if (program_.grammar.start == ir::kNoSymbol) return;
  BlockBuilder builder(program_, diagnostics_, schemes_);
  BlockInput input;
  input.occurrences = {ir::kNoSymbol, program_.grammar.start};
  input.occurrence_ranges = {program_.start_range, program_.start_range};
  input.start_block = true;
  input.params = &program_.start_params;
  const auto& starts = parsed_.main.starts;
  if (!starts.empty()) input.written = &starts[0].block;
  program_.blocks.push_back(builder.build(input));
  program_.start_block = static_cast<ir::BlockId>(program_.blocks.size() - 1);
}

void Checker::check_grammar() {
  std::vector<bool> written(program_.grammar.rules.size());
  for (std::size_t i = 0; i < written.size(); ++i)
    written[i] = rule_ast_[i]->origin == ast::RuleOrigin::Written;
  check_reachable_productive(program_, written, broken_, diagnostics_);
}

std::optional<ir::Program> Checker::run() {
  const ast::File& main = parsed_.main;
  if (main.is_module && !options_.accept_module) {
    diagnostics_.error(main.name.range,
                       "this is a module; compile a file that starts with "
                       "'grammar NAME'");
    return std::nullopt;
  }
  program_.is_module = main.is_module;
  program_.name = main.name.text;
  program_.name_range = main.name.range;
  for (const ast::Use& u : main.uses) program_.uses.push_back({u.module.text, u.range});
  for (const ast::File& m : parsed_.modules) program_.modules.push_back(m.name.text);
  program_.library = main.library;
  program_.library_range = main.library_range;
  add_intrinsics();
  each_file([&](const ast::File& f, ir::ModuleId o) { declare_terminals(f, o); });
  each_file([&](const ast::File& f, ir::ModuleId) { declare_rules(f); });
  each_file([&](const ast::File& f, ir::ModuleId o) { declare_attributes(f, o); });
  layout_attributes();
  each_file([&](const ast::File& f, ir::ModuleId o) { terminal_values(f, o); });
  each_file([&](const ast::File& f, ir::ModuleId o) { declare_externs(f, o); });
  each_file([&](const ast::File& f, ir::ModuleId o) { declare_schemes(f, o); });
  each_file([&](const ast::File& f, ir::ModuleId) {
    if (!f.is_module) return;
    if (!f.starts.empty())
      diagnostics_.error(f.starts.front().range, "modules cannot declare a start symbol");
    if (f.library) diagnostics_.error(f.library_range, "modules cannot name a library");
  });
  // A module checked on its own (CompileOptions::accept_module) has declarations only: no
  // start, rules or grammar to check. Its schemes' bodies are typed where a grammar applies them.
  if (!main.is_module) {
    declare_start();
    reserve_arenas();
    lower_rules();
    lower_start();
    check_grammar();
    if (!diagnostics_.has_errors()) check_definite_assignment(program_, diagnostics_);
    if (!diagnostics_.has_errors()) check_threaded_flow(program_, diagnostics_);
  }
  program_.comments = main.comments;
  if (diagnostics_.has_errors()) return std::nullopt;
  return std::move(program_);
}

}  // namespace

std::optional<ir::Program> check(const ParsedProgram& parsed, const CompileOptions& options,
                                 Diagnostics& diagnostics) {
  Checker checker(parsed, options, diagnostics);
  return checker.run();
}

}  // namespace mpg::frontend
