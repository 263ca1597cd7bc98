// SPDX-License-Identifier: Apache-2.0
// The canonical .mpg printer (ir/): what `mpgc fmt` writes and the inducer emits. Items come in a
// fixed order, comments stay with the item, alternative or statement that follows them, and
// long terminal lists and productions wrap at 100 columns.
#include "ir/printer.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "ir/names.hpp"
#include "ir/printer_expr.hpp"
#include "ir/printer_sugar.hpp"

namespace mpg::ir {

std::string format_probability(double log_prob) {
  // Most log_probs near 0 are the log of no double at all (ln is far finer there than its
  // argument). Then the text is that of ln(exp(log_prob)), which is reached, so that printing
  // the parsed print gives the same text (found by tests/fuzz/fuzz_structured).
  for (int round = 0; round < 4; ++round) {
    const double rho = std::exp(log_prob);
    for (int digits = 1; digits <= 17; ++digits) {
      std::string s = fmt::format("{:.{}g}", rho, digits);
      if (std::log(std::strtod(s.c_str(), nullptr)) == log_prob) {
        if (s.find_first_of(".e") == std::string::npos) s += ".0";
        return s;
      }
    }
    log_prob = std::log(rho);
  }
  return fmt::format("{:.17g}", std::exp(log_prob));
}

namespace {

/// The occurrence namer of expressions outside productions (terminal values, defaults): none.
std::string no_occurrence(std::uint32_t) {
  return {};
}

/// The canonical style's line width (columns): a terminal list or a production longer than
/// this wraps at a space, continuing under its first name or symbol.
constexpr std::size_t kLineWidth = 100;

/// `text` wrapped at its spaces for a line that starts at `column`: a word that would end past
/// kLineWidth starts a new line at `indent` (a word is never split, so a word longer than the
/// width stands on a line of its own). `tail` (a block of values: never split) is one more word.
std::string wrap_words(std::string_view text, std::size_t column, const std::string& indent,
                       std::string_view tail = {}) {
  std::string out;
  std::size_t at = column;
  auto add = [&](std::string_view word) {
    if (!out.empty()) {
      if (at + 1 + word.size() > kLineWidth) {
        out += '\n' + indent;
        at = indent.size();
      } else {
        out += ' ';
        ++at;
      }
    }
    out += word;
    at += word.size();
  };
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t end = std::min(text.find(' ', i), text.size());
    if (end > i) add(text.substr(i, end - i));
    i = end + 1;
  }
  if (!tail.empty()) add(tail);
  return out;
}

const char* kind_name(AttrKind k) {
  switch (k) {
    case AttrKind::Inherited:
      return "inherited";
    case AttrKind::Synthesized:
      return "synthesized";
    case AttrKind::Threaded:
      return "threaded";
  }
  return "";
}

/// Assigns each comment to the node it precedes (leading) or ends the line of (trailing).
class CommentPlacer {
 public:
  CommentPlacer(const Program& p, bool enabled) : program_(p), enabled_(enabled) {}

  void add_anchor(SourceRange r) {
    if (r.valid() && r.file == 0) anchors_.push_back(r);
  }
  void place() {
    if (!enabled_) return;
    std::sort(anchors_.begin(), anchors_.end(),
              [](SourceRange a, SourceRange b) { return a.begin < b.begin; });
    for (std::size_t c = 0; c < program_.comments.size(); ++c) {
      const Comment& cm = program_.comments[c];
      if (!cm.own_line) {
        // Trailing: the innermost anchor that ends right before it.
        const SourceRange* best = nullptr;
        for (const SourceRange& a : anchors_)
          if (a.end <= cm.range.begin &&
              (!best || a.end > best->end || (a.end == best->end && a.begin > best->begin)))
            best = &a;
        if (best) {
          trailing_.emplace_back(*best, c);
          continue;
        }
      }
      auto it = std::find_if(anchors_.begin(), anchors_.end(),
                             [&](SourceRange a) { return a.begin >= cm.range.end; });
      if (it == anchors_.end())
        tail_.push_back(c);
      else
        leading_.emplace_back(*it, c);
    }
  }
  /// Emits the comments that precede `r`, each on its own line at `indent`.
  void leading(SourceRange r, const std::string& indent, std::string& out) const {
    for (const auto& [a, c] : leading_)
      if (a == r) out += indent + program_.comments[c].text + "\n";
  }
  /// The comment that ends `r`'s line, with its separating space, or "".
  std::string trailing(SourceRange r) const {
    std::string s;
    for (const auto& [a, c] : trailing_)
      if (a == r) s += " " + program_.comments[c].text;
    return s;
  }
  void tail(std::string& out) const {
    for (std::size_t c : tail_) out += program_.comments[c].text + "\n";
  }

 private:
  const Program& program_;
  bool enabled_;
  std::vector<SourceRange> anchors_;
  std::vector<std::pair<SourceRange, std::size_t>> leading_, trailing_;
  std::vector<std::size_t> tail_;
};

class Printer {
 public:
  Printer(const Program& p, const PrintOptions& o)
      : p_(p), o_(o), comments_(p, o.comments && !o.expand), sugar_(p) {}

  std::string run();

 private:
  bool shown(ModuleId origin) const { return o_.expand || origin == kMainModule; }
  std::string type(TypeId t) const { return p_.types.name(t); }
  std::string params(const std::vector<Param>& ps, std::size_t count) const;
  void stmts(const std::vector<StmtId>& list, const OccurrenceNamer& name,
             const std::string& indent);
  void stmt(StmtId id, const OccurrenceNamer& name, const std::string& indent);
  void block(const std::vector<StmtId>& list, const OccurrenceNamer& name,
             const std::string& indent, const std::string& close_indent);
  OccurrenceNamer production_namer(const FrameLayout& layout) const;
  const std::vector<StmtId>& block_stmts(BlockId b) const {
    static const std::vector<StmtId> kNone;
    if (b == kNoBlock) return kNone;
    return o_.expand ? p_.blocks[b].executed : p_.blocks[b].written;
  }
  bool has_visible_stmts(const std::vector<StmtId>& list) const {
    return std::any_of(list.begin(), list.end(),
                       [&](StmtId s) { return p_.stmts[s].kind != StmtKind::Eval; });
  }
  void section() {
    if (!out_.empty() && out_.back() == '\n' && out_.size() > 1 && out_[out_.size() - 2] != '\n')
      out_ += "\n";
  }
  void anchors();
  void header();
  void terminals();
  void attribute_groups();
  void functions();
  void start();
  void schemes();
  void rules();
  /// Whether rules are printed as written with repetition, options and groups.
  bool sugared() const { return !o_.expand && sugar_.active(); }

  const Program& p_;
  const PrintOptions& o_;
  CommentPlacer comments_;
  SugarView sugar_;
  std::string out_;
};

std::string Printer::params(const std::vector<Param>& ps, std::size_t count) const {
  std::string s;
  for (std::size_t i = 0; i < count && i < ps.size(); ++i) {
    const Param& q = ps[i];
    if (i) s += ", ";
    s += fmt::format("{}{}: {}", q.inout ? "inout " : "", q.name, type(q.type));
    if (q.default_value != kNoExpr)
      s += " = " + print_expr(p_, q.default_value, [](std::uint32_t) { return std::string(); });
  }
  return s;
}

OccurrenceNamer Printer::production_namer(const FrameLayout& layout) const {
  return [this, &layout](std::uint32_t occ) -> std::string {
    SymbolId sym = layout.occurrences[occ];
    if (sym == kNoSymbol) return "?";
    int count = 0, index = 0;
    for (std::uint32_t i = 0; i < layout.occurrences.size(); ++i) {
      if (layout.occurrences[i] != sym) continue;
      ++count;
      if (i == occ) index = count;
    }
    const std::string n = format_name(p_.symbols.name(sym));
    return count > 1 ? fmt::format("{}[{}]", n, index) : n;
  };
}

void Printer::stmt(StmtId id, const OccurrenceNamer& name, const std::string& indent) {
  const Stmt& s = p_.stmts[id];
  if (s.kind == StmtKind::Eval) return;
  comments_.leading(s.range, indent, out_);
  out_ += indent;
  switch (s.kind) {
    case StmtKind::Assign:
      out_ += print_expr(p_, s.target, name) + " = " + print_expr(p_, s.value, name);
      break;
    case StmtKind::Let:
      out_ += fmt::format("let {} = {}", s.name, print_expr(p_, s.value, name));
      break;
    case StmtKind::Assert:
      out_ += "assert " + print_expr(p_, s.value, name);
      break;
    case StmtKind::Expr:
      out_ += print_expr(p_, s.value, name);
      break;
    case StmtKind::For:
      out_ += fmt::format("for {} in {} {{{}\n", s.name, print_expr(p_, s.value, name),
                          comments_.trailing(s.range));
      stmts(s.body, name, indent + "  ");
      out_ += indent + "}\n";
      return;
    case StmtKind::Eval:
      return;
  }
  out_ += comments_.trailing(s.range) + "\n";
}

void Printer::stmts(const std::vector<StmtId>& list, const OccurrenceNamer& name,
                    const std::string& indent) {
  for (StmtId s : list) stmt(s, name, indent);
}

void Printer::block(const std::vector<StmtId>& list, const OccurrenceNamer& name,
                    const std::string& indent, const std::string& close_indent) {
  out_ += " {\n";
  stmts(list, name, indent);
  out_ += close_indent + "}";
}

void Printer::anchors() {
  auto add_stmts = [&](auto&& self, const std::vector<StmtId>& list) -> void {
    for (StmtId s : list) {
      comments_.add_anchor(p_.stmts[s].range);
      self(self, p_.stmts[s].body);
    }
  };
  comments_.add_anchor(p_.name_range);
  for (const ModuleUse& u : p_.uses) comments_.add_anchor(u.range);
  comments_.add_anchor(p_.library_range);
  for (const TerminalDecl& t : p_.terminal_decls) comments_.add_anchor(t.range);
  for (const AttrGroup& g : p_.attr_groups) {
    comments_.add_anchor(g.range);
    for (AttrId a : g.attributes) comments_.add_anchor(p_.attributes[a].range);
  }
  for (const Function& f : p_.functions) comments_.add_anchor(f.range);
  comments_.add_anchor(p_.start_range);
  if (p_.start_block != kNoBlock) add_stmts(add_stmts, p_.blocks[p_.start_block].written);
  for (const Scheme& s : p_.schemes) {
    comments_.add_anchor(s.range);
    add_stmts(add_stmts, s.body);
  }
  for (std::size_t i = 0; i < p_.grammar.rules.size(); ++i) {
    const Rule& r = p_.grammar.rules[i];
    if (sugared() && sugar_.hidden(i)) continue;
    comments_.add_anchor(r.range);
    for (const Production& pr : r.productions) {
      comments_.add_anchor(pr.range);
      if (pr.block != kNoBlock) add_stmts(add_stmts, p_.blocks[pr.block].written);
    }
  }
  comments_.place();
}

// Each rule's alternatives, continuation lines aligned under the first; as written (sugared)
// unless expanding, so a file with `X+` prints `X+` and not the rules it stands for.
void Printer::rules() {
  if (!p_.grammar.rules.empty()) section();
  for (std::size_t i = 0; i < p_.grammar.rules.size(); ++i) {
    const Rule& r = p_.grammar.rules[i];
    if (sugared() && sugar_.hidden(i)) continue;
    std::vector<SugarView::Line> lines;
    if (sugared()) {
      lines = sugar_.lines(i);
    } else {
      for (std::uint32_t k = 0; k < r.productions.size(); ++k) {
        const Production& pr = r.productions[k];
        std::string text;
        for (SymbolId s : pr.rhs) {
          if (!text.empty()) text += ' ';
          text += format_name(p_.symbols.name(s));
        }
        lines.push_back({k, fmt::format("{} ({})", text, format_probability(pr.log_prob))});
      }
    }
    comments_.leading(r.range, "", out_);
    const std::string lhs = format_name(p_.symbols.name(r.lhs));
    std::string column(lhs.size() + 4, ' ');
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const Production& pr = r.productions[lines[k].production];
      if (k > 0) {
        comments_.leading(pr.range, column, out_);
        out_ += std::string(lhs.size() + 2, ' ') + "| ";
      } else {
        out_ += lhs + " -> ";
      }
      out_ += wrap_words(lines[k].text, column.size(), column);
      const auto& list = block_stmts(pr.block);
      if (has_visible_stmts(list))
        block(list, production_namer(p_.blocks[pr.block].layout), column + "  ", column);
      out_ += comments_.trailing(pr.range) + "\n";
    }
  }
}

// `grammar NAME` (or `module NAME`), the `use` lines and the `library` line.
void Printer::header() {
  comments_.leading(p_.name_range, "", out_);
  out_ += fmt::format("{} {}{}\n", p_.is_module ? "module" : "grammar", p_.name,
                      comments_.trailing(p_.name_range));
  if (!o_.expand && !p_.uses.empty()) {
    section();
    for (const ModuleUse& u : p_.uses) {
      comments_.leading(u.range, "", out_);
      out_ += fmt::format("use {}{}\n", u.name, comments_.trailing(u.range));
    }
  }
  if (p_.library) {
    section();
    comments_.leading(p_.library_range, "", out_);
    out_ += fmt::format("library {}{}\n", quote(*p_.library), comments_.trailing(p_.library_range));
  }
}

// The `terminal` declarations, their names wrapped and their attribute values after them.
void Printer::terminals() {
  bool first = true;
  for (const TerminalDecl& t : p_.terminal_decls) {
    if (!shown(t.origin) || t.symbols.empty()) continue;
    if (first) section();
    first = false;
    comments_.leading(t.range, "", out_);
    std::string names;
    for (SymbolId s : t.symbols)
      names += (names.empty() ? "" : ", ") + format_name(p_.symbols.name(s));
    std::string values;
    if (!t.values.empty()) {
      values = "{";
      for (std::size_t i = 0; i < t.values.size(); ++i)
        values += fmt::format("{} {} = {}", i ? "," : "", p_.attributes[t.values[i].first].name,
                              print_expr(p_, t.values[i].second, no_occurrence));
      values += " }";
    }
    static const std::string kTerminalIndent(std::string_view("terminal ").size(), ' ');
    out_ += "terminal " + wrap_words(names, kTerminalIndent.size(), kTerminalIndent, values);
    out_ += comments_.trailing(t.range) + "\n";
  }
}

// The `attributes` groups.
void Printer::attribute_groups() {
  for (const AttrGroup& g : p_.attr_groups) {
    if (!shown(g.origin)) continue;
    section();
    comments_.leading(g.range, "", out_);
    std::string target = g.scope == AttrScope::AllTerminals      ? "terminal"
                         : g.scope == AttrScope::AllNonTerminals ? "nonterminal"
                                                                 : "";
    for (SymbolId s : g.symbols)
      target += (target.empty() ? "" : ", ") + format_name(p_.symbols.name(s));
    out_ += fmt::format("attributes {} {{\n", target);
    for (AttrId a : g.attributes) {
      const AttrDecl& d = p_.attributes[a];
      comments_.leading(d.range, "  ", out_);
      out_ += fmt::format("  {}{} {}: {}", d.host ? "extern " : "", kind_name(d.kind), d.name,
                          type(d.type));
      if (d.default_value != kNoExpr)
        out_ += " = " + print_expr(p_, d.default_value, no_occurrence);
      out_ += comments_.trailing(d.range) + "\n";
    }
    out_ += "}\n";
  }
}

// The `extern` functions the program declares (not the intrinsic ones).
void Printer::functions() {
  bool first = true;
  for (const Function& f : p_.functions) {
    if (f.intrinsic || !shown(f.origin)) continue;
    if (first) section();
    first = false;
    comments_.leading(f.range, "", out_);
    out_ += fmt::format("extern {}({})", f.name, params(f.params, f.params.size()));
    if (f.result != kVoidType) out_ += " -> " + type(f.result);
    out_ += comments_.trailing(f.range) + "\n";
  }
}

// The `start` line with its parameters and block.
void Printer::start() {
  if (p_.grammar.start != kNoSymbol) {
    section();
    // Without a `start` line the start range is the grammar's name, whose comments are printed
    // there already.
    const bool own_range = !(p_.start_range == p_.name_range);
    if (own_range) comments_.leading(p_.start_range, "", out_);
    std::size_t count = o_.expand ? p_.start_params.size() : p_.user_start_param_count;
    out_ += "start " + format_name(p_.symbols.name(p_.grammar.start));
    if (count > 0) out_ += "(" + params(p_.start_params, count) + ")";
    const auto& list = block_stmts(p_.start_block);
    if (has_visible_stmts(list)) {
      SymbolId start = p_.grammar.start;
      block(
          list, [&](std::uint32_t) { return format_name(p_.symbols.name(start)); }, "  ", "");
    }
    out_ += (own_range ? comments_.trailing(p_.start_range) : std::string()) + "\n";
  }
}

// The schemes, in declaration order (expanded into the rules with --expand).
void Printer::schemes() {
  if (!o_.expand)
    for (const Scheme& s : p_.schemes) {
      if (!shown(s.origin)) continue;
      section();
      comments_.leading(s.range, "", out_);
      if (s.kind == SchemeKind::Start)
        out_ += fmt::format("scheme start {}{}", s.symbol_var,
                            s.params.empty() ? "" : "(" + params(s.params, s.params.size()) + ")");
      else
        out_ += fmt::format("scheme {} {} in {}",
                            s.kind == SchemeKind::Terminal ? "terminal" : "nonterminal",
                            s.symbol_var, s.lhs_var);
      block(
          s.body, [&](std::uint32_t occ) { return occ == 0 ? s.lhs_var : s.symbol_var; }, "  ", "");
      out_ += comments_.trailing(s.range) + "\n";
    }
}

std::string Printer::run() {
  anchors();
  header();
  terminals();
  attribute_groups();
  functions();
  start();
  schemes();
  rules();
  if (o_.comments && !o_.expand) {
    std::string tail;
    comments_.tail(tail);
    if (!tail.empty()) {
      section();
      out_ += tail;
    }
  }
  return out_;
}

}  // namespace

std::string print_mpg(const Program& program, const PrintOptions& options) {
  return Printer(program, options).run();
}

}  // namespace mpg::ir
