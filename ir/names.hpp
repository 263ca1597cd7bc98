// SPDX-License-Identifier: Apache-2.0
// Symbol names in .mpg text (ir/): the keywords, plain identifiers, and the quoted form
// ('pick-far') that writes any other name. Shared by the parser, the printer and the
// demonstrations reader, so that every name the printer writes parses back to itself; and the
// did-you-mean suggestion for a misspelt name.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mpg::ir {

/// The reserved words of .mpg (docs/language.md, "Lexical structure").
std::span<const std::string_view> language_keywords() noexcept;
bool is_keyword(std::string_view word) noexcept;
/// `[A-Za-z_][A-Za-z0-9_]*`: a name that may be written without quotes unless it is a keyword.
bool is_plain_identifier(std::string_view word) noexcept;
/// A name that can be written quoted: not empty, no line break, tab or other control character.
bool is_quotable_name(std::string_view name) noexcept;
/// The name as .mpg writes it: bare when it is an identifier and not a keyword, otherwise
/// quoted, with `\'` and `\\` escaped ('pick-far', 'for', 'a\'b').
std::string format_name(std::string_view name);
/// The text of a quoted name without its quotes, escapes resolved; nullopt if `quoted` is not
/// a complete quoted name ('…' with only \' and \\ escapes).
std::optional<std::string> unquote_name(std::string_view quoted);

/// The suggestion for a misspelt name among `candidates` (edit distance ≤ 2, the closest, the
/// first of equals), or "": the one did-you-mean of every stage (names in grammars, words in
/// demonstrations, primitives of a library).
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates);
/// "; did you mean 'NAME'?" with closest_name's suggestion, or "" when there is none.
std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace mpg::ir
