// SPDX-License-Identifier: Apache-2.0
// libFuzzer target with a structure-aware mutator (LLVMFuzzerCustomMutator): inputs are .mpg
// grammars or ProMP library JSON (an input whose first non-blank byte is '{'), and mutations
// work on tokens (names, numbers, quoted text, punctuation, lines) rather than bytes, so that
// most mutants stay close to valid and reach the checker, the printer and the library checks.
#include <algorithm>
#include <array>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "ir/names.hpp"
#include "tests/fuzz/fuzz_checks.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

bool word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ||
         (static_cast<unsigned char>(c) >= 0x80);
}

/// Splits text into tokens whose concatenation is the text: words (names and numbers), quoted
/// runs ("…" or '…' to the closing quote or the line's end), white space runs, single bytes.
std::vector<std::string> tokens(std::string_view text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = i + 1;
    const char c = text[i];
    if (word_char(c)) {
      while (j < text.size() && word_char(text[j])) ++j;
    } else if (c == '"' || c == '\'') {
      while (j < text.size() && text[j] != c && text[j] != '\n') j += text[j] == '\\' ? 2 : 1;
      j = std::min(text.size(), j + 1);
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    }
    out.emplace_back(text.substr(i, j - i));
    i = j;
  }
  return out;
}

bool is_word(const std::string& t) {
  return !t.empty() && word_char(t[0]);
}

/// Tokens worth inserting: keywords, the start symbol, punctuation of rules and blocks, a few
/// numbers and quoted names.
std::vector<std::string> extra_tokens() {
  std::vector<std::string> out;
  for (std::string_view k : mpg::ir::language_keywords()) out.emplace_back(k);
  for (const char* t :
       {"START", "->",        "|",   "(0.5)",      "(1.0)", "{",     "}",    "[",      "]",
        "(",     ")",         ",",   ":",          ";",     "=",     ".",    "0",      "1",
        "2.5",   "-1",        "1e3", "'pick-far'", "'for'", "\"s\"", "int",  "number", "bool",
        "point", "list<int>", "\n",  "?",          "+",     "*",     "[0.5]"})
    out.emplace_back(t);
  return out;
}

std::string mutate_tokens(std::string_view text, unsigned seed) {
  std::minstd_rand rng(seed);
  std::vector<std::string> t = tokens(text);
  static const std::vector<std::string> extra = extra_tokens();
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  if (t.empty()) t.push_back(extra[pick(extra.size())]);
  const std::size_t a = pick(t.size()), b = pick(t.size());
  switch (rng() % 10) {
    case 7:
    case 8: {  // a name renamed everywhere (keeps the program valid unless it clashes)
      std::vector<std::size_t> words;
      for (std::size_t i = 0; i < t.size(); ++i)
        if (is_word(t[i]) && !std::isdigit(static_cast<unsigned char>(t[i][0])) &&
            !mpg::ir::is_keyword(t[i]))
          words.push_back(i);
      if (words.empty()) break;
      const std::string from = t[words[pick(words.size())]];
      static constexpr std::array<const char*, 6> fresh = {"Q",     "q_1",   "'q-1'",
                                                           "START", "'for'", "'é'"};
      const std::string to = rng() % 2 ? t[words[pick(words.size())]] : fresh[pick(fresh.size())];
      for (std::string& x : t)
        if (x == from) x = to;
      break;
    }
    case 0:
      t.erase(t.begin() + static_cast<std::ptrdiff_t>(a));
      break;
    case 1:
      t.insert(t.begin() + static_cast<std::ptrdiff_t>(b), t[a]);
      break;
    case 2:
      std::swap(t[a], t[b]);
      break;
    case 3: {  // a word for another word of the input, or an extra token
      std::vector<std::size_t> words;
      for (std::size_t i = 0; i < t.size(); ++i)
        if (is_word(t[i])) words.push_back(i);
      if (!words.empty() && rng() % 2)
        t[words[pick(words.size())]] = t[words[pick(words.size())]];
      else
        t[a] = extra[pick(extra.size())];
      break;
    }
    case 4:
      t.insert(t.begin() + static_cast<std::ptrdiff_t>(b), extra[pick(extra.size())]);
      break;
    case 5:
    case 9: {  // a number for another number (probabilities are renormalised)
      for (std::size_t i = 0; i < t.size(); ++i) {
        const std::size_t k = (a + i) % t.size();
        if (!t[k].empty() && std::isdigit(static_cast<unsigned char>(t[k][0]))) {
          static constexpr std::array<const char*, 8> numbers = {"0",    "1",     "0.25",     "3",
                                                                 "1e-9", "1e308", "0.999999", "42"};
          t[k] = numbers[pick(numbers.size())];
          break;
        }
      }
      break;
    }
    default: {  // a whole line copied after another line (a rule or declaration twice)
      std::string s;
      for (const std::string& x : t) s += x;
      std::vector<std::size_t> starts{0};
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '\n') starts.push_back(i + 1);
      const std::size_t from = starts[pick(starts.size())], to = starts[pick(starts.size())];
      const std::size_t end = s.find('\n', from);
      const std::string line =
          s.substr(from, end == std::string::npos ? std::string::npos : end - from + 1);
      s.insert(std::min(to, s.size()), line);
      return s;
    }
  }
  std::string s;
  for (const std::string& x : t) s += x;
  return s;
}

bool looks_like_json(std::string_view text) {
  const std::size_t i = text.find_first_not_of(" \t\r\n");
  return i != std::string_view::npos && text[i] == '{';
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned seed) {
  if (seed % 8 == 0) return LLVMFuzzerMutate(data, size, max_size);  // bytes now and then
  const std::string out = mutate_tokens({reinterpret_cast<const char*>(data), size}, seed);
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static mpg::fuzz::ValidCounter grammars("structured: grammars compiled");
  static mpg::fuzz::ValidCounter libraries("structured: libraries loaded");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (looks_like_json(text))
    libraries.add(mpg::fuzz::check_library_text(text));
  else
    grammars.add(mpg::fuzz::check_grammar(text, true));
  return 0;
}
