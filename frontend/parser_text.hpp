// SPDX-License-Identifier: Apache-2.0
// The raw source text for the parser (frontend/): encoding checks, where an unclosed '{' or the
// end of the text is, so that syntax errors point at what to fix, and the text of literals.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ir/diagnostics.hpp"
#include "ir/source.hpp"

namespace mpg::frontend::detail {

/// Reports the first NUL byte or invalid UTF-8 sequence; returns false if there is one.
bool check_encoding(const SourceFile& file, FileId id, Diagnostics& diagnostics);

/// True when nothing but white space and comments follows offset `at`.
bool at_end_of_text(const std::string& text, std::size_t at);

/// The offset of the innermost '{' before `at` that no '}' closes, skipping strings and comments.
std::optional<std::uint32_t> unclosed_brace(const std::string& text, std::size_t at);

/// Reports the syntax error `message` found at offset `at`: a missing closer (`closer`, or
/// "expected ')'" and the like) right after the last token, an unterminated block comment at its
/// opening, and a file that ends inside a block at the '{' that is never closed.
void report_syntax_error(const std::string& text, FileId id, std::uint32_t at, std::string message,
                         bool closer, Diagnostics& diagnostics);

/// The value of a string literal as written, quotes included: escapes resolved.
std::string unescape(std::string_view quoted);

/// A symbol name as written: an identifier, or a quoted name without its quotes (the grammar
/// has checked the quoted form, so unquoting cannot fail).
std::string symbol_text(std::string_view written);

}  // namespace mpg::frontend::detail
