// SPDX-License-Identifier: Apache-2.0
// The language server behind `mpgc lsp` (mpg::lsp, a library over ide/): open documents,
// lifecycle (initialize, shutdown, exit, cancellation) and the translation of LSP requests into
// calls on ide::Analysis. serve() is the whole server on a pair of file descriptors.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "ide/ide.hpp"
#include "ide/line_index.hpp"
#include "ide/lsp/transport.hpp"

namespace mpg::lsp {

/// JSON-RPC and LSP error codes.
enum ErrorCode : int {
  kParseError = -32700,
  kInvalidRequest = -32600,
  kMethodNotFound = -32601,
  kInvalidParams = -32602,
  kInternalError = -32603,
  kServerNotInitialized = -32002,
  kRequestFailed = -32803,
  kRequestCancelled = -32800,
};

/// Thrown by handlers; becomes an error response with `code`.
struct RequestError : std::runtime_error {
  RequestError(int c, const std::string& message) : std::runtime_error(message), code(c) {}
  int code;
};

/// One open buffer and its analysis (rebuilt lazily after a change).
struct Document {
  std::string uri;
  std::string path;  ///< file system path for file: URIs, else ""
  std::string text;
  std::int64_t version = 0;
  std::optional<ide::Analysis> analysis;
  std::optional<ide::LineIndex> lines;
  bool diagnostics_due = false;
};

/// URI scheme of the read-only stdlib module documents (`mpg-stdlib:///sequencing.mpg`).
inline constexpr std::string_view kStdlibScheme = "mpg-stdlib";

class Server {
 public:
  /// A server reading `inbox` and writing its responses and notifications to descriptor `out`.
  Server(std::shared_ptr<Inbox> inbox, int out) : inbox_(std::move(inbox)), out_(out) {}
  /// Serves until `exit` (0 after shutdown, else 1) or end of input (1).
  int run();

 private:
  /// Handles one message; returns an exit code when the server must stop.
  std::optional<int> handle(const nlohmann::json& message);
  nlohmann::json request(const std::string& method, const nlohmann::json& params);
  void notification(const std::string& method, const nlohmann::json& params);
  nlohmann::json initialize(const nlohmann::json& params);

  Document& document(const nlohmann::json& params);
  const ide::Analysis& analysis(Document& doc);
  std::uint32_t offset(Document& doc, const nlohmann::json& params);
  nlohmann::json range(const ide::Analysis& a, Document& doc, SourceRange r);
  nlohmann::json location(const ide::Analysis& a, Document& doc, SourceRange r);
  std::string uri_of(const ide::Analysis& a, Document& doc, FileId file) const;
  void publish_diagnostics(Document& doc);
  void did_change(const nlohmann::json& params);

  // Features (lsp_features.cpp).
  nlohmann::json hover(const nlohmann::json& params);
  nlohmann::json definition(const nlohmann::json& params);
  nlohmann::json references(const nlohmann::json& params);
  nlohmann::json completion(const nlohmann::json& params);
  nlohmann::json prepare_rename(const nlohmann::json& params);
  nlohmann::json rename(const nlohmann::json& params);
  nlohmann::json formatting(const nlohmann::json& params);
  nlohmann::json document_symbols(const nlohmann::json& params);
  nlohmann::json semantic_tokens(const nlohmann::json& params);
  nlohmann::json diagnostics_json(Document& doc);

  std::shared_ptr<Inbox> inbox_;
  int out_;
  std::map<std::string, Document> documents_;
  ide::Encoding encoding_ = ide::Encoding::Utf16;
  bool initialized_ = false;
  bool shutdown_ = false;
};

/// Serves LSP messages read from descriptor `in` (on a reader thread) with responses to `out`
/// until `exit`. Returns 0 after shutdown and exit, 1 on exit without shutdown, at end of
/// input, or when `out` no longer takes writes (the caller ignores SIGPIPE to see that).
int serve(int in, int out);

/// The file system path of a `file://` URI (percent-decoded), or "" for other schemes.
std::string uri_to_path(std::string_view uri);
/// A `file://` URI for an absolute path.
std::string path_to_uri(std::string_view path);

}  // namespace mpg::lsp
