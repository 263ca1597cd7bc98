// SPDX-License-Identifier: Apache-2.0
// Checks of the raw source text for the parser (frontend/): encoding, and where an unclosed '{'
// or the end of the text is, so that syntax errors point at what to fix.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "ir/diagnostics.hpp"
#include "ir/source.hpp"

namespace mpg::frontend::detail {

/// Reports the first NUL byte or invalid UTF-8 sequence; returns false if there is one.
bool check_encoding(const SourceFile& file, FileId id, Diagnostics& diagnostics);

/// True when nothing but white space and comments follows offset `at`.
bool at_end_of_text(const std::string& text, std::size_t at);

/// The offset of the innermost '{' before `at` that no '}' closes, skipping strings and comments.
std::optional<std::uint32_t> unclosed_brace(const std::string& text, std::size_t at);

}  // namespace mpg::frontend::detail
