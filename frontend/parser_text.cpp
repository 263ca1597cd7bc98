// SPDX-License-Identifier: Apache-2.0
// The raw source text for the parser (frontend/): encoding, the end of the text, the innermost
// unclosed '{', where a syntax error is reported, and the text of literals and quoted names.
#include "frontend/parser_text.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <vector>

#include "ir/names.hpp"

namespace mpg::frontend::detail {

bool check_encoding(const SourceFile& file, FileId id, Diagnostics& diagnostics) {
  const std::string& t = file.text();
  std::size_t i = 0;
  while (i < t.size()) {
    auto c = static_cast<unsigned char>(t[i]);
    if (c == 0) {
      diagnostics.error({id, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1)},
                        "file contains a NUL byte; is it a binary file?");
      return false;
    }
    std::size_t len = c < 0x80           ? 1
                      : (c >> 5) == 0x6  ? 2
                      : (c >> 4) == 0xe  ? 3
                      : (c >> 3) == 0x1e ? 4
                                         : 0;
    bool ok = len > 0 && i + len <= t.size();
    for (std::size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(t[i + k]) >> 6) == 0x2;
    if (ok && len == 2) ok = c >= 0xc2;  // overlong
    if (!ok) {
      diagnostics.error({id, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1)},
                        fmt::format("invalid UTF-8 byte 0x{:02x}", c));
      return false;
    }
    i += len;
  }
  return true;
}

bool at_end_of_text(const std::string& text, std::size_t at) {
  std::size_t i = at;
  while (i < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
    } else if (text.compare(i, 2, "//") == 0) {
      i = std::min(text.size(), text.find('\n', i));
    } else if (text.compare(i, 2, "/*") == 0) {
      std::size_t e = text.find("*/", i + 2);
      i = e == std::string::npos ? text.size() : e + 2;
    } else {
      return false;
    }
  }
  return true;
}

std::optional<std::uint32_t> unclosed_brace(const std::string& text, std::size_t at) {
  std::vector<std::uint32_t> open;
  std::size_t i = 0;
  while (i < at && i < text.size()) {
    char c = text[i];
    if (text.compare(i, 2, "//") == 0) {
      i = std::min(text.size(), text.find('\n', i));
      continue;
    }
    if (text.compare(i, 2, "/*") == 0) {
      std::size_t e = text.find("*/", i + 2);
      i = e == std::string::npos ? text.size() : e + 2;
      continue;
    }
    if (c == '"') {
      ++i;
      while (i < text.size() && text[i] != '"' && text[i] != '\n') i += text[i] == '\\' ? 2 : 1;
    } else if (c == '{') {
      open.push_back(static_cast<std::uint32_t>(i));
    } else if (c == '}' && !open.empty()) {
      open.pop_back();
    }
    ++i;
  }
  if (open.empty()) return std::nullopt;
  return open.back();
}

void report_syntax_error(const std::string& text, FileId id, std::uint32_t at, std::string message,
                         bool closer, Diagnostics& diagnostics) {
  if (message == "unterminated block comment") {
    // Point at the comment's opening, not at the end of the file.
    std::size_t open = text.rfind("/*", at);
    if (open != std::string::npos) at = static_cast<std::uint32_t>(open);
  } else if ((message.size() == 12 && message.starts_with("expected '") &&
              std::string_view(")]}>").find(message[10]) != std::string_view::npos) ||
             closer) {
    // A missing closer belongs right after the last token, as clang reports it, even when
    // the next token is on a later line.
    std::uint32_t back = at;
    while (back > 0 && std::isspace(static_cast<unsigned char>(text[back - 1]))) --back;
    if (text.find('\n', back) < at) at = back;
  }
  if (message.find("'}'") != std::string::npos && at_end_of_text(text, at)) {
    if (auto open = unclosed_brace(text, at)) {
      // The file ended inside a block: the '{' that is never closed is what to fix.
      auto& d = diagnostics.error({id, *open, *open + 1}, "unclosed '{'");
      auto end = static_cast<std::uint32_t>(text.size());
      d.notes.push_back({{id, end, end}, "the file ends here, without its '}'"});
      return;
    }
  }
  diagnostics.error({id, at, at + 1}, std::move(message));
}

std::string unescape(std::string_view quoted) {
  std::string out;
  for (std::size_t i = 1; i + 1 < quoted.size(); ++i) {
    char c = quoted[i];
    if (c == '\\' && i + 2 < quoted.size()) {
      char n = quoted[++i];
      out.push_back(n == 'n' ? '\n' : n == 't' ? '\t' : n);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string symbol_text(std::string_view written) {
  if (written.empty() || written.front() != '\'') return std::string(written);
  return ir::unquote_name(written).value_or(std::string(written));
}

}  // namespace mpg::frontend::detail
