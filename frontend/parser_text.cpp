// SPDX-License-Identifier: Apache-2.0
// Checks of the raw source text for the parser (frontend/): encoding, the end of the text and
// the innermost unclosed '{'.
#include "frontend/parser_text.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <vector>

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

}  // namespace mpg::frontend::detail
