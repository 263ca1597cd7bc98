// SPDX-License-Identifier: Apache-2.0
// Navigation over the entity index (ide/): go to definition, find references, rename with clash
// checks, the document outline and semantic tokens.
#include <fmt/format.h>
#include <algorithm>

#include "ide/analysis_data.hpp"
#include "ir/names.hpp"

namespace mpg::ide {

const std::vector<std::string_view>& language_keywords() {
  static const std::vector<std::string_view> kWords(ir::language_keywords().begin(),
                                                    ir::language_keywords().end());
  return kWords;
}

bool is_keyword(std::string_view name) {
  return ir::is_keyword(name);
}

std::vector<SourceRange> Analysis::definition(FileId file, std::uint32_t offset) const {
  const Occurrence* o = occurrence_at(file, offset);
  if (!o) return {};
  const Entity& e = data_->entities[o->entity];
  if (!e.declaration.valid()) return {};
  std::vector<SourceRange> out{e.declaration};
  // A non-terminal is defined by every rule with it on the left.
  if (e.kind == EntityKind::NonTerminal)
    for (const auto& [entity, rule] : data_->rules)
      if (entity == o->entity && rule->lhs.range != e.declaration) out.push_back(rule->lhs.range);
  return out;
}

std::vector<SourceRange> Analysis::references(FileId file, std::uint32_t offset,
                                              bool include_declaration) const {
  const Occurrence* o = occurrence_at(file, offset);
  if (!o) return {};
  std::vector<SourceRange> out;
  for (const Occurrence& x : data_->occurrences)
    if (x.entity == o->entity && (include_declaration || !x.declaration)) out.push_back(x.range);
  return out;
}

Expected<SourceRange> Analysis::prepare_rename(std::uint32_t offset) const {
  const Occurrence* o = occurrence_at(kMainFile, offset);
  if (!o) return make_error("no symbol or attribute here");
  const Entity& e = data_->entities[o->entity];
  if (e.kind == EntityKind::Builtin || e.kind == EntityKind::Module)
    return make_error(fmt::format("'{}' is a builtin or module and cannot be renamed", e.name));
  if (e.declaration.file != kMainFile)
    return make_error(fmt::format("'{}' is declared in module '{}'; rename it there", e.name,
                                  data_->module_names[e.declaration.file]));
  if (!data_->complete) return make_error("the buffer has syntax errors; fix them before renaming");
  return o->range;
}

Expected<std::vector<TextEdit>> Analysis::rename(std::uint32_t offset,
                                                 std::string_view new_name) const {
  auto where = prepare_rename(offset);
  if (!where) return make_error(where.error());
  const Occurrence* o = occurrence_at(kMainFile, offset);
  const Entity& e = data_->entities[o->entity];
  if (!ir::is_plain_identifier(new_name))
    return make_error(fmt::format("'{}' is not a name", new_name));
  if (is_keyword(new_name)) return make_error(fmt::format("'{}' is a keyword", new_name));
  if (new_name == e.name) return std::vector<TextEdit>{};
  for (const Entity& other : data_->entities) {
    if (other.name != new_name) continue;
    bool symbols = e.kind == EntityKind::Terminal || e.kind == EntityKind::NonTerminal;
    bool other_symbol = other.kind == EntityKind::Terminal ||
                        other.kind == EntityKind::NonTerminal ||
                        other.kind == EntityKind::SchemeVariable;
    bool clash = symbols ? other_symbol || other.kind == EntityKind::Parameter ||
                               other.kind == EntityKind::Local
                         : other.kind == e.kind;
    if (clash)
      return make_error(fmt::format("'{}' already names a {} ({})", new_name,
                                    other.kind == EntityKind::Attribute ? "attribute" : "symbol",
                                    format_position(data_->sources, other.declaration)));
  }
  std::vector<TextEdit> edits;
  for (const Occurrence& x : data_->occurrences)
    if (x.entity == o->entity) {
      if (x.range.file != kMainFile)
        return make_error(
            fmt::format("'{}' is used in module '{}'", e.name, data_->module_names[x.range.file]));
      edits.push_back({x.range, std::string(new_name)});
    }
  return edits;
}

std::vector<DocumentSymbol> Analysis::document_symbols() const {
  const AnalysisData& d = *data_;
  std::vector<DocumentSymbol> out;
  if (!d.files[kMainFile]) return out;
  const frontend::ast::File& f = *d.files[kMainFile];
  for (const auto& t : f.terminals)
    for (const auto& n : t.symbols)
      out.push_back({n.text, "terminal", SymbolCategory::Terminal, t.range, n.range, {}});
  for (const auto& block : f.attributes) {
    DocumentSymbol s{"attributes", "", SymbolCategory::Attributes, block.range, block.range, {}};
    for (const auto& n : block.symbols) s.detail += (s.detail.empty() ? "" : ", ") + n.text;
    if (block.scope == ir::AttrScope::AllTerminals) s.detail = "terminal";
    if (block.scope == ir::AttrScope::AllNonTerminals) s.detail = "nonterminal";
    for (const auto& a : block.attrs)
      s.children.push_back(
          {a.name.text, type_text(a.type), SymbolCategory::Attribute, a.range, a.name.range, {}});
    out.push_back(std::move(s));
  }
  for (const auto& x : f.externs)
    out.push_back({x.name.text, "extern", SymbolCategory::Builtin, x.range, x.name.range, {}});
  for (const auto& s : f.starts)
    out.push_back(
        {"start " + s.symbol.text, "", SymbolCategory::Start, s.range, s.symbol.range, {}});
  for (const auto& r : f.rules) {
    DocumentSymbol s{r.lhs.text,           fmt::format("{} alternatives", r.alternatives.size()),
                     SymbolCategory::Rule, r.range,
                     r.lhs.range,          {}};
    out.push_back(std::move(s));
  }
  for (const auto& s : f.schemes) {
    const char* kind = s.kind == ir::SchemeKind::Terminal      ? "terminal"
                       : s.kind == ir::SchemeKind::NonTerminal ? "nonterminal"
                                                               : "start";
    std::string name = fmt::format("scheme {} {}", kind, s.symbol_var.text);
    if (!s.lhs_var.text.empty()) name += " in " + s.lhs_var.text;
    out.push_back({name, "", SymbolCategory::Scheme, s.range, s.symbol_var.range, {}});
  }
  std::sort(out.begin(), out.end(), [](const DocumentSymbol& a, const DocumentSymbol& b) {
    return a.range.begin < b.range.begin;
  });
  return out;
}

const std::vector<std::string>& token_type_names() {
  static const std::vector<std::string> kNames = {"terminal", "nonterminal",  "property",
                                                  "function", "namespace",    "parameter",
                                                  "variable", "typeParameter"};
  return kNames;
}

const std::vector<std::string>& token_modifier_names() {
  static const std::vector<std::string> kNames = {"declaration", "inherited", "synthesized",
                                                  "threaded",    "extern",    "defaultLibrary"};
  return kNames;
}

std::vector<SemanticToken> Analysis::semantic_tokens() const {
  std::vector<SemanticToken> out;
  for (const Occurrence& o : data_->occurrences) {
    if (o.range.file != kMainFile) continue;
    const Entity& e = data_->entities[o.entity];
    SemanticToken t{o.range, TokenType::NonTerminal, o.declaration ? kDeclaration : 0u};
    switch (e.kind) {
      case EntityKind::Terminal:
        t.type = TokenType::Terminal;
        break;
      case EntityKind::NonTerminal:
        t.type = TokenType::NonTerminal;
        break;
      case EntityKind::Attribute:
        t.type = TokenType::Attribute;
        t.modifiers |= e.attr_kind == ir::AttrKind::Inherited     ? kInherited
                       : e.attr_kind == ir::AttrKind::Synthesized ? kSynthesized
                                                                  : kThreaded;
        if (e.host) t.modifiers |= kExtern;
        break;
      case EntityKind::Builtin:
        t.type = TokenType::Builtin;
        break;
      case EntityKind::Module:
        t.type = TokenType::Module;
        break;
      case EntityKind::Parameter:
        t.type = TokenType::Parameter;
        break;
      case EntityKind::Local:
        t.type = TokenType::Variable;
        break;
      case EntityKind::SchemeVariable:
        t.type = TokenType::SchemeVariable;
        break;
    }
    if (!e.declaration.valid() || e.declaration.file != kMainFile) t.modifiers |= kDefaultLibrary;
    out.push_back(t);
  }
  return out;
}

}  // namespace mpg::ide
