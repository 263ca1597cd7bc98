// SPDX-License-Identifier: Apache-2.0
// The language server's feature requests (mpg::lsp): each turns LSP parameters into a call on
// ide::Analysis and its answer into LSP JSON (positions in the negotiated encoding).
#include <fmt/format.h>

#include "ide/lsp/server.hpp"

namespace mpg::lsp {

using nlohmann::json;

namespace {

int completion_kind(ide::CompletionKind k) {
  switch (k) {
    case ide::CompletionKind::Keyword:
      return 14;
    case ide::CompletionKind::Terminal:
      return 20;  // EnumMember
    case ide::CompletionKind::NonTerminal:
      return 7;  // Class
    case ide::CompletionKind::Attribute:
      return 10;  // Property
    case ide::CompletionKind::Builtin:
      return 3;  // Function
    case ide::CompletionKind::Module:
      return 9;
    case ide::CompletionKind::Variable:
      return 6;
    case ide::CompletionKind::Value:
      return 12;
  }
  return 1;
}

int symbol_kind(ide::SymbolCategory c) {
  switch (c) {
    case ide::SymbolCategory::Grammar:
      return 2;  // Module
    case ide::SymbolCategory::Rule:
      return 5;  // Class
    case ide::SymbolCategory::Terminal:
      return 22;  // EnumMember
    case ide::SymbolCategory::Attributes:
      return 23;  // Struct
    case ide::SymbolCategory::Attribute:
      return 7;  // Property
    case ide::SymbolCategory::Builtin:
      return 12;  // Function
    case ide::SymbolCategory::Scheme:
      return 11;  // Interface
    case ide::SymbolCategory::Start:
      return 9;  // Constructor
    case ide::SymbolCategory::Module:
      return 2;
  }
  return 1;
}

}  // namespace

json Server::hover(const json& params) {
  Document& doc = document(params);
  std::uint32_t at = offset(doc, params);
  const ide::Analysis& a = analysis(doc);
  std::optional<ide::Hover> h = a.hover(ide::kMainFile, at);
  if (!h) return nullptr;
  return {{"contents", {{"kind", "markdown"}, {"value", h->markdown}}},
          {"range", range(a, doc, h->range)}};
}

json Server::definition(const json& params) {
  Document& doc = document(params);
  std::uint32_t at = offset(doc, params);
  const ide::Analysis& a = analysis(doc);
  json out = json::array();
  for (SourceRange r : a.definition(ide::kMainFile, at)) out.push_back(location(a, doc, r));
  return out;
}

json Server::references(const json& params) {
  Document& doc = document(params);
  std::uint32_t at = offset(doc, params);
  const ide::Analysis& a = analysis(doc);
  bool declaration = params.value("context", json::object()).value("includeDeclaration", true);
  json out = json::array();
  for (SourceRange r : a.references(ide::kMainFile, at, declaration))
    out.push_back(location(a, doc, r));
  return out;
}

json Server::completion(const json& params) {
  Document& doc = document(params);
  std::uint32_t at = offset(doc, params);
  const ide::Analysis& a = analysis(doc);
  json items = json::array();
  for (const ide::CompletionItem& c : a.complete(at)) {
    json item = {{"label", c.label}, {"kind", completion_kind(c.kind)}, {"detail", c.detail}};
    if (!c.doc.empty()) item["documentation"] = {{"kind", "markdown"}, {"value", c.doc}};
    items.push_back(std::move(item));
  }
  return {{"isIncomplete", false}, {"items", items}};
}

json Server::prepare_rename(const json& params) {
  Document& doc = document(params);
  std::uint32_t at = offset(doc, params);
  const ide::Analysis& a = analysis(doc);
  Expected<SourceRange> r = a.prepare_rename(at);
  if (!r) throw RequestError(kRequestFailed, r.error());
  return {{"range", range(a, doc, *r)},
          {"placeholder", doc.text.substr(r->begin, r->end - r->begin)}};
}

json Server::rename(const json& params) {
  Document& doc = document(params);
  std::uint32_t at = offset(doc, params);
  const ide::Analysis& a = analysis(doc);
  if (!params.contains("newName") || !params["newName"].is_string())
    throw RequestError(kInvalidParams, "'newName' must be a string");
  auto edits = a.rename(at, params["newName"].get<std::string>());
  if (!edits) throw RequestError(kRequestFailed, edits.error());
  json list = json::array();
  for (const ide::TextEdit& e : *edits)
    list.push_back({{"range", range(a, doc, e.range)}, {"newText", e.text}});
  return {{"changes", {{doc.uri, list}}}};
}

json Server::formatting(const json& params) {
  Document& doc = document(params);
  const ide::Analysis& a = analysis(doc);
  Expected<std::string> text = a.format();
  if (!text) throw RequestError(kRequestFailed, text.error());
  if (*text == doc.text) return json::array();
  SourceRange all{ide::kMainFile, 0, static_cast<std::uint32_t>(doc.text.size())};
  return json::array({{{"range", range(a, doc, all)}, {"newText", *text}}});
}

json Server::document_symbols(const json& params) {
  Document& doc = document(params);
  const ide::Analysis& a = analysis(doc);
  auto convert = [&](auto&& self, const ide::DocumentSymbol& s) -> json {
    json children = json::array();
    for (const ide::DocumentSymbol& c : s.children) children.push_back(self(self, c));
    json j = {{"name", s.name},
              {"kind", symbol_kind(s.category)},
              {"range", range(a, doc, s.range)},
              {"selectionRange", range(a, doc, s.selection)},
              {"children", children}};
    if (!s.detail.empty()) j["detail"] = s.detail;
    return j;
  };
  json out = json::array();
  for (const ide::DocumentSymbol& s : a.document_symbols()) out.push_back(convert(convert, s));
  return out;
}

json Server::semantic_tokens(const json& params) {
  Document& doc = document(params);
  const ide::Analysis& a = analysis(doc);
  json data = json::array();
  ide::Position last;
  for (const ide::SemanticToken& t : a.semantic_tokens()) {
    ide::Position b = doc.lines->position(t.range.begin, encoding_);
    ide::Position e = doc.lines->position(t.range.end, encoding_);
    if (e.line != b.line) continue;
    std::uint32_t delta_line = b.line - last.line;
    std::uint32_t delta_start = delta_line == 0 ? b.character - last.character : b.character;
    data.insert(data.end(), {delta_line, delta_start, e.character - b.character,
                             static_cast<std::uint32_t>(t.type), t.modifiers});
    last = b;
  }
  return {{"data", data}};
}

}  // namespace mpg::lsp
