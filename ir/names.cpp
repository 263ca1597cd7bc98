// SPDX-License-Identifier: Apache-2.0
// Symbol names in .mpg text (ir/): keywords, identifiers and quoted names.
#include "ir/names.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace mpg::ir {

namespace {

constexpr std::array<std::string_view, 26> kKeywords = {
    "grammar",   "module",      "use",      "library", "terminal", "nonterminal", "attributes",
    "inherited", "synthesized", "threaded", "extern",  "inout",    "start",       "scheme",
    "assert",    "for",         "in",       "let",     "true",     "false",       "and",
    "or",        "not",         "if",       "then",    "else"};

constexpr bool identifier_first(char c) noexcept {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

constexpr bool is_control(char c) noexcept {
  return static_cast<unsigned char>(c) < 0x20 || c == '\x7f';
}

}  // namespace

std::span<const std::string_view> language_keywords() noexcept {
  return kKeywords;
}

bool is_keyword(std::string_view word) noexcept {
  return std::find(kKeywords.begin(), kKeywords.end(), word) != kKeywords.end();
}

bool is_plain_identifier(std::string_view word) noexcept {
  if (word.empty() || !identifier_first(word[0])) return false;
  return std::all_of(word.begin(), word.end(),
                     [](char c) { return identifier_first(c) || (c >= '0' && c <= '9'); });
}

bool is_quotable_name(std::string_view name) noexcept {
  return !name.empty() && std::none_of(name.begin(), name.end(), is_control);
}

std::string format_name(std::string_view name) {
  if (is_plain_identifier(name) && !is_keyword(name)) return std::string(name);
  std::string out = "'";
  for (char c : name) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}

std::optional<std::string> unquote_name(std::string_view quoted) {
  if (quoted.size() < 3 || quoted.front() != '\'' || quoted.back() != '\'') return std::nullopt;
  std::string out;
  for (std::size_t i = 1; i + 1 < quoted.size(); ++i) {
    char c = quoted[i];
    if (c == '\'' || is_control(c)) return std::nullopt;
    if (c == '\\') {
      if (i + 2 >= quoted.size()) return std::nullopt;
      c = quoted[++i];
      if (c != '\'' && c != '\\') return std::nullopt;
    }
    out += c;
  }
  return out;
}

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 3;
  // Bounded: the distance is at least the length difference, so only names within 2 characters
  // of the length are compared, and at most kMaxCompared of them (the first in declaration
  // order), so a file of thousands of unknown names costs O(names), not O(names²).
  constexpr std::size_t kMaxCompared = 256;
  std::size_t compared = 0;
  for (const std::string& c : candidates) {
    const std::size_t gap =
        c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
    if (gap >= best_distance) continue;
    if (++compared > kMaxCompared) break;
    // Levenshtein distance with a single row.
    std::vector<std::size_t> row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= name.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (name[i - 1] != c[j - 1] ? 1 : 0)});
        diag = up;
      }
    }
    if (row[c.size()] < best_distance && row[c.size()] < std::max<std::size_t>(name.size(), 2)) {
      best_distance = row[c.size()];
      best = c;
    }
  }
  return best;
}

std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  std::string c = closest_name(name, candidates);
  return c.empty() ? std::string() : "; did you mean '" + c + "'?";
}

}  // namespace mpg::ir
