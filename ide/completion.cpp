// SPDX-License-Identifier: Apache-2.0
// Completion (ide/): attributes after `X.`, the keywords the grammar already uses inside
// `keywords = [...]` (the ProMP library names primitives, not keywords), library primitives
// after `terminal`, modules after `use`, and otherwise symbols, builtins with their
// signatures and the language's keywords. The context comes from the text before the cursor, so
// it works in a buffer that does not parse.
#include <fmt/format.h>
#include <algorithm>
#include <regex>
#include <set>

#include "ide/analysis_data.hpp"
#include "stdlib/stdlib.hpp"

namespace mpg::ide {

namespace {

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// The start of the current line of `text` before `offset`.
std::size_t line_start(std::string_view text, std::size_t offset) {
  std::size_t nl = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  return nl == std::string_view::npos || nl >= offset ? 0 : nl + 1;
}

// The symbol or scheme variable in front of `.` at `dot`: `A`, `A[2]`, `a`.
std::string object_before(std::string_view text, std::size_t dot) {
  std::size_t end = dot;
  if (end > 0 && text[end - 1] == ']') {
    std::size_t open = text.rfind('[', end - 1);
    if (open == std::string_view::npos) return {};
    end = open;
  }
  std::size_t begin = end;
  while (begin > 0 && word_char(text[begin - 1])) --begin;
  return std::string(text.substr(begin, end - begin));
}

class Completer {
 public:
  Completer(const AnalysisData& d, std::uint32_t offset)
      : d_(d),
        text_(d.sources.file(kMainFile).text()),
        offset_(std::min<std::size_t>(offset, text_.size())) {}

  std::vector<CompletionItem> run() {
    std::size_t prefix = offset_;
    while (prefix > 0 && word_char(text_[prefix - 1])) --prefix;
    std::string_view line =
        text_.substr(line_start(text_, prefix), prefix - line_start(text_, prefix));
    if (prefix > 0 && text_[prefix - 1] == '.') return attributes(object_before(text_, prefix - 1));
    static const std::regex kKeywordsList(R"(keywords\s*=\s*\[[^\]]*$)");
    static const std::regex kTerminalList(R"(^terminal\s+[\w\s,]*$)");
    static const std::regex kUseLine(R"(^use\s+$)");
    std::string l(line);
    if (std::regex_search(l, kKeywordsList)) return keyword_strings(l);
    if (std::regex_search(l, kTerminalList)) return primitives();
    if (std::regex_search(l, kUseLine)) return modules();
    return general();
  }

 private:
  void item(std::string label, CompletionKind kind, std::string detail, std::string doc = {}) {
    if (seen_.insert(label).second)
      out_.push_back({std::move(label), kind, std::move(detail), std::move(doc)});
  }

  // The enclosing scheme's variables, found in the text so that a broken scheme still counts.
  std::string scheme_variable_kind(const std::string& name) const {
    static const std::regex kHeader(
        R"(scheme\s+(terminal|nonterminal|start)\s+(\w+)(\s+in\s+(\w+))?)");
    std::string before(text_.substr(0, offset_));
    std::string kind;
    for (std::sregex_iterator it(before.begin(), before.end(), kHeader), end; it != end; ++it) {
      const std::smatch& m = *it;
      kind.clear();
      if (m[2] == name) kind = m[1] == "terminal" ? "terminal" : "nonterminal";
      if (m[4] == name) kind = "nonterminal";
    }
    return kind;
  }

  std::vector<CompletionItem> attributes(const std::string& object) {
    std::uint32_t symbol = UINT32_MAX;
    for (EntityKind k : {EntityKind::Terminal, EntityKind::NonTerminal}) {
      auto ids = d_.find(k, object);
      if (!ids.empty()) symbol = ids.front();
    }
    std::string kind = symbol == UINT32_MAX ? scheme_variable_kind(object)
                       : d_.entities[symbol].kind == EntityKind::Terminal ? "terminal"
                                                                          : "nonterminal";
    for (const AttrScopeInfo& s : d_.attr_scopes) {
      bool applies = s.scope == ir::AttrScope::AllTerminals ? kind == "terminal"
                     : s.scope == ir::AttrScope::AllNonTerminals
                         ? kind == "nonterminal"
                         : std::find(s.symbols.begin(), s.symbols.end(), object) != s.symbols.end();
      if (!applies) continue;
      const Entity& e = d_.entities[s.entity];
      item(e.name, CompletionKind::Attribute, fmt::format("{} {}", attr_kind_text(e), e.type),
           e.doc);
    }
    return std::move(out_);
  }

  std::vector<CompletionItem> keyword_strings(const std::string& line) {
    bool quoted =
        std::count(line.begin() + static_cast<std::ptrdiff_t>(line.rfind('[')), line.end(), '"') %
            2 ==
        1;
    std::set<std::string> used;
    for (const auto& [entity, decl] : d_.terminal_decls)
      for (const auto& [name, value] : decl->values)
        if (name.text == "keywords" && value)
          for (const frontend::ast::Expr* e : value->args)
            if (e->kind == frontend::ast::ExprKind::String) used.insert(std::string(e->text));
    for (const std::string& k : used)
      item(quoted ? k : fmt::format("\"{}\"", k), CompletionKind::Value,
           "keyword used in this grammar");
    return std::move(out_);
  }

  std::vector<CompletionItem> primitives() {
    if (d_.library)
      for (const promp::ProMP& p : d_.library->primitives)
        if (d_.find(EntityKind::Terminal, p.name).empty())
          item(p.name, CompletionKind::Terminal,
               fmt::format("primitive, {} DOFs, {:.3f} s", p.n_dofs, p.duration));
    return std::move(out_);
  }

  std::vector<CompletionItem> modules() {
    for (const std::string& m : stdlib::module_names())
      item(m, CompletionKind::Module, "stdlib module");
    return std::move(out_);
  }

  std::vector<CompletionItem> general() {
    for (const Entity& e : d_.entities) {
      switch (e.kind) {
        case EntityKind::Terminal:
          item(e.name, CompletionKind::Terminal, "terminal", e.doc);
          break;
        case EntityKind::NonTerminal:
          item(e.name, CompletionKind::NonTerminal, "non-terminal", e.doc);
          break;
        case EntityKind::Builtin:
          item(e.name, CompletionKind::Builtin, e.detail, e.doc);
          break;
        default:
          break;
      }
    }
    for (std::string_view k : language_keywords())
      item(std::string(k), CompletionKind::Keyword, "keyword");
    for (const char* t : {"number", "int", "bool", "string", "point", "list", "map"})
      item(t, CompletionKind::Keyword, "type");
    return std::move(out_);
  }

  const AnalysisData& d_;
  std::string_view text_;
  std::size_t offset_;
  std::vector<CompletionItem> out_;
  std::set<std::string> seen_;
};

}  // namespace

std::vector<CompletionItem> Analysis::complete(std::uint32_t offset) const {
  return Completer(*data_, offset).run();
}

}  // namespace mpg::ide
