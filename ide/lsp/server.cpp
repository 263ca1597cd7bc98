// SPDX-License-Identifier: Apache-2.0
// The language server's loop (mpg::lsp): lifecycle per the LSP specification, open documents with
// full or incremental sync, diagnostics published once the inbox is drained, and every error a
// JSON-RPC error response rather than a crash.
#include "ide/lsp/server.hpp"

#include <fmt/format.h>

#include "stdlib/stdlib.hpp"

namespace mpg::lsp {

using nlohmann::json;

namespace {

json error_response(const json& id, int code, const std::string& message) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}};
}

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

const json& member(const json& object, const char* key) {
  if (!object.is_object() || !object.contains(key))
    throw RequestError(kInvalidParams, fmt::format("missing '{}'", key));
  return object[key];
}

std::string string_member(const json& object, const char* key) {
  const json& v = member(object, key);
  if (!v.is_string()) throw RequestError(kInvalidParams, fmt::format("'{}' must be a string", key));
  return v.get<std::string>();
}

std::uint32_t uint_member(const json& object, const char* key) {
  const json& v = member(object, key);
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > UINT32_MAX)
    throw RequestError(kInvalidParams, fmt::format("'{}' must be a non-negative integer", key));
  return v.get<std::uint32_t>();
}

// The module of a `mpg-stdlib:` URI, with one or three slashes (VS Code writes one), or "".
std::string stdlib_module_of(std::string_view uri) {
  std::string scheme = std::string(kStdlibScheme) + ":";
  if (!uri.starts_with(scheme)) return {};
  uri.remove_prefix(scheme.size());
  while (uri.starts_with('/')) uri.remove_prefix(1);
  if (uri.ends_with(".mpg")) uri.remove_suffix(4);
  return std::string(uri);
}

ide::Position position_of(const json& p) {
  return {uint_member(p, "line"), uint_member(p, "character")};
}

}  // namespace

std::string uri_to_path(std::string_view uri) {
  constexpr std::string_view kFile = "file://";
  if (!uri.starts_with(kFile)) return {};
  uri.remove_prefix(kFile.size());
  std::size_t slash = uri.find('/');  // skip an authority such as `localhost`
  if (slash == std::string_view::npos) return {};
  uri.remove_prefix(slash);
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() + 0 && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string path_to_uri(std::string_view path) {
  std::string out = "file://";
  for (char c : path) {
    auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || std::string_view("/-._~").find(c) != std::string_view::npos)
      out += c;
    else
      out += fmt::format("%{:02X}", u);
  }
  return out;
}

int serve(int in, int out) {
  auto inbox = std::make_shared<Inbox>();
  start_reader(inbox, in);
  try {
    return Server(inbox, out).run();
  } catch (const OutputClosed&) {
    return 1;
  }
}

int Server::run() {
  for (;;) {
    Incoming in = inbox_->pop();
    switch (in.status) {
      case Incoming::Status::End:
        return 1;  // input closed without `exit`
      case Incoming::Status::BadFrame:
      case Incoming::Status::BadJson:
        write_message(out_, error_response(nullptr, kParseError, in.error));
        break;
      case Incoming::Status::Message:
        try {
          if (std::optional<int> code = handle(in.message)) return *code;
        } catch (const std::exception& e) {
          write_message(out_, error_response(nullptr, kInternalError, e.what()));
        }
        break;
    }
    if (inbox_->empty())
      for (auto& [uri, doc] : documents_)
        if (doc.diagnostics_due) publish_diagnostics(doc);
  }
}

std::optional<int> Server::handle(const json& message) {
  if (!message.is_object() || !message.contains("method") || !message["method"].is_string()) {
    json id = message.is_object() && message.contains("id") ? message["id"] : json(nullptr);
    if (message.is_object() && message.contains("id") && !message.contains("method"))
      return std::nullopt;  // a response to a request we never sent: ignore
    write_message(
        out_, error_response(id, kInvalidRequest, "expected a JSON-RPC request or notification"));
    return std::nullopt;
  }
  const std::string method = message["method"];
  const json params = message.value("params", json::object());
  if (!message.contains("id")) {
    if (method == "exit") return shutdown_ ? 0 : 1;
    try {
      if (initialized_ && !shutdown_) notification(method, params);
    } catch (const std::exception&) {
      // A notification has no response; a malformed one is dropped.
    }
    return std::nullopt;
  }
  const json& id = message["id"];
  if (!id.is_string() && !id.is_number_integer()) {
    write_message(
        out_, error_response(nullptr, kInvalidRequest, "the id must be a string or an integer"));
    return std::nullopt;
  }
  if (inbox_->take_cancelled(id.dump())) {
    write_message(out_, error_response(id, kRequestCancelled, "cancelled"));
    return std::nullopt;
  }
  try {
    if (!initialized_ && method != "initialize")
      throw RequestError(kServerNotInitialized, "the first request must be 'initialize'");
    if (shutdown_) throw RequestError(kInvalidRequest, "the server is shut down; send 'exit'");
    json result = request(method, params);
    write_message(out_, {{"jsonrpc", "2.0"}, {"id", id}, {"result", result}});
  } catch (const RequestError& e) {
    write_message(out_, error_response(id, e.code, e.what()));
  } catch (const std::exception& e) {
    write_message(out_, error_response(id, kInternalError, e.what()));
  }
  return std::nullopt;
}

json Server::initialize(const json& params) {
  if (initialized_) throw RequestError(kInvalidRequest, "already initialized");
  initialized_ = true;
  if (params.is_object() && params.contains("capabilities")) {
    json encodings = params["capabilities"]
                         .value("general", json::object())
                         .value("positionEncodings", json::array());
    if (encodings.is_array())
      for (const json& e : encodings)
        if (e == "utf-8") encoding_ = ide::Encoding::Utf8;
  }
  json legend = {{"tokenTypes", ide::token_type_names()},
                 {"tokenModifiers", ide::token_modifier_names()}};
  json capabilities = {
      {"positionEncoding", encoding_ == ide::Encoding::Utf8 ? "utf-8" : "utf-16"},
      {"textDocumentSync", {{"openClose", true}, {"change", 2}}},
      {"hoverProvider", true},
      {"definitionProvider", true},
      {"referencesProvider", true},
      {"completionProvider", {{"triggerCharacters", {".", "\"", " "}}}},
      {"renameProvider", {{"prepareProvider", true}}},
      {"documentFormattingProvider", true},
      {"documentSymbolProvider", true},
      {"semanticTokensProvider", {{"legend", legend}, {"full", true}}},
  };
  return {{"capabilities", capabilities}, {"serverInfo", {{"name", "mpgc"}, {"version", "0.1.0"}}}};
}

json Server::request(const std::string& method, const json& params) {
  if (method == "initialize") return initialize(params);
  if (method == "shutdown") {
    shutdown_ = true;
    return nullptr;
  }
  if (method == "textDocument/hover") return hover(params);
  if (method == "textDocument/definition") return definition(params);
  if (method == "textDocument/references") return references(params);
  if (method == "textDocument/completion") return completion(params);
  if (method == "textDocument/prepareRename") return prepare_rename(params);
  if (method == "textDocument/rename") return rename(params);
  if (method == "textDocument/formatting") return formatting(params);
  if (method == "textDocument/documentSymbol") return document_symbols(params);
  if (method == "textDocument/semanticTokens/full") return semantic_tokens(params);
  if (method == "textDocument/diagnostic")
    return {{"kind", "full"}, {"items", diagnostics_json(document(params))}};
  if (method == "mpg/moduleText") {
    std::string uri = string_member(params, "uri");
    std::optional<std::string> text = stdlib::find_module(stdlib_module_of(uri));
    if (!text) throw RequestError(kInvalidParams, fmt::format("no stdlib module at '{}'", uri));
    return {{"text", *text}};
  }
  throw RequestError(kMethodNotFound, fmt::format("unknown method '{}'", method));
}

void Server::notification(const std::string& method, const json& params) {
  if (method == "textDocument/didOpen") {
    const json& item = member(params, "textDocument");
    Document doc;
    doc.uri = string_member(item, "uri");
    doc.path = uri_to_path(doc.uri);
    doc.text = string_member(item, "text");
    doc.version = item.value("version", 0);
    doc.diagnostics_due = stdlib_module_of(doc.uri).empty();  // modules are read-only
    std::string uri = doc.uri;
    documents_[uri] = std::move(doc);
  } else if (method == "textDocument/didChange") {
    did_change(params);
  } else if (method == "textDocument/didClose") {
    std::string uri = string_member(member(params, "textDocument"), "uri");
    if (documents_.erase(uri))
      write_message(out_, {{"jsonrpc", "2.0"},
                           {"method", "textDocument/publishDiagnostics"},
                           {"params", {{"uri", uri}, {"diagnostics", json::array()}}}});
  }
}

void Server::did_change(const json& params) {
  std::string uri = string_member(member(params, "textDocument"), "uri");
  auto it = documents_.find(uri);
  if (it == documents_.end()) return;
  Document& doc = it->second;
  const json& changes = member(params, "contentChanges");
  if (!changes.is_array()) throw RequestError(kInvalidParams, "'contentChanges' must be an array");
  for (const json& change : changes) {
    std::string text = string_member(change, "text");
    if (change.contains("range")) {
      ide::LineIndex lines(doc.text);
      const json& r = change["range"];
      std::uint32_t begin = lines.offset(position_of(member(r, "start")), encoding_);
      std::uint32_t end = lines.offset(position_of(member(r, "end")), encoding_);
      if (end < begin) std::swap(begin, end);
      doc.text.replace(begin, end - begin, text);
    } else {
      doc.text = std::move(text);
    }
  }
  doc.version = member(params, "textDocument").value("version", doc.version);
  doc.analysis.reset();
  doc.lines.reset();
  doc.diagnostics_due = true;
}

Document& Server::document(const json& params) {
  std::string uri = string_member(member(params, "textDocument"), "uri");
  auto it = documents_.find(uri);
  if (it != documents_.end()) return it->second;
  if (std::string name = stdlib_module_of(uri); !name.empty()) {
    if (std::optional<std::string> text = stdlib::find_module(name)) {
      Document doc;
      doc.uri = uri;
      doc.text = std::move(*text);
      return documents_[uri] = std::move(doc);
    }
  }
  throw RequestError(kInvalidParams, fmt::format("document '{}' is not open", uri));
}

const ide::Analysis& Server::analysis(Document& doc) {
  if (!doc.analysis) {
    ide::AnalysisOptions options;
    options.path = doc.path;
    doc.analysis.emplace(doc.text, options);
  }
  if (!doc.lines) doc.lines.emplace(doc.text);
  return *doc.analysis;
}

std::uint32_t Server::offset(Document& doc, const json& params) {
  analysis(doc);
  return doc.lines->offset(position_of(member(params, "position")), encoding_);
}

std::string Server::uri_of(const ide::Analysis& a, Document& doc, FileId file) const {
  if (file == ide::kMainFile) return doc.uri;
  const std::string& name = a.sources().file(file).name();
  if (!name.starts_with("<stdlib>/")) return path_to_uri(name);  // a module of the user's
  return fmt::format("{}:///{}.mpg", kStdlibScheme, a.module_name(file));
}

json Server::range(const ide::Analysis& a, Document& doc, SourceRange r) {
  auto pos = [&](const ide::Position& p) {
    return json{{"line", p.line}, {"character", p.character}};
  };
  if (r.file == ide::kMainFile) {
    return {{"start", pos(doc.lines->position(r.begin, encoding_))},
            {"end", pos(doc.lines->position(r.end, encoding_))}};
  }
  ide::LineIndex lines(a.sources().file(r.file).text());
  return {{"start", pos(lines.position(r.begin, encoding_))},
          {"end", pos(lines.position(r.end, encoding_))}};
}

json Server::location(const ide::Analysis& a, Document& doc, SourceRange r) {
  return {{"uri", uri_of(a, doc, r.file)}, {"range", range(a, doc, r)}};
}

json Server::diagnostics_json(Document& doc) {
  const ide::Analysis& a = analysis(doc);
  const SourceManager& sources = a.diagnostic_sources();
  auto diag_range = [&](SourceRange r) -> std::optional<json> {
    if (!r.valid()) return std::nullopt;
    const std::string& text = sources.file(r.file).text();
    ide::LineIndex lines(text);
    auto pos = [&](std::uint32_t o) {
      ide::Position p = lines.position(o, encoding_);
      return json{{"line", p.line}, {"character", p.character}};
    };
    // A caret (an empty range) covers the character it points at, so that editors underline it.
    std::uint32_t end = std::max(r.end, r.begin);
    if (end == r.begin && end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    return json{{"start", pos(r.begin)}, {"end", pos(end)}};
  };
  auto diag_uri = [&](FileId file) {
    if (file == ide::kMainFile) return doc.uri;
    std::string name = sources.file(file).name();
    constexpr std::string_view kPrefix = "<stdlib>/";
    if (name.starts_with(kPrefix))
      return fmt::format("{}:///{}", kStdlibScheme, name.substr(kPrefix.size()));
    return path_to_uri(name);
  };
  json out = json::array();
  for (const Diagnostic& d : a.diagnostics()) {
    std::string message = d.message;
    json related = json::array();
    for (const DiagnosticNote& n : d.notes) {
      if (auto r = diag_range(n.range))
        related.push_back({{"location", {{"uri", diag_uri(n.range.file)}, {"range", *r}}},
                           {"message", n.message}});
      else
        message += "\nnote: " + n.message;
    }
    std::optional<json> r =
        d.range.valid() && d.range.file == ide::kMainFile ? diag_range(d.range) : std::nullopt;
    if (!r) {
      if (d.range.valid()) message.insert(0, format_position(sources, d.range) + ": ");
      r = json{{"start", {{"line", 0}, {"character", 0}}},
               {"end", {{"line", 0}, {"character", 0}}}};
    }
    json item = {{"range", *r},
                 {"severity", d.severity == Severity::Error     ? 1
                              : d.severity == Severity::Warning ? 2
                                                                : 3},
                 {"source", "mpgc"},
                 {"message", message}};
    if (d.severity == Severity::Warning && d.warning != Warning::Count)
      item["code"] = fmt::format("-W{}", warning_name(d.warning));
    if (!related.empty()) item["relatedInformation"] = related;
    out.push_back(std::move(item));
  }
  return out;
}

void Server::publish_diagnostics(Document& doc) {
  doc.diagnostics_due = false;
  write_message(
      out_,
      {{"jsonrpc", "2.0"},
       {"method", "textDocument/publishDiagnostics"},
       {"params",
        {{"uri", doc.uri}, {"version", doc.version}, {"diagnostics", diagnostics_json(doc)}}}});
}

}  // namespace mpg::lsp
