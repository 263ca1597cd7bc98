// SPDX-License-Identifier: Apache-2.0
// Reads demonstrations files (ir/): words to terminal ids in one pass over the text, with each
// demonstration's range for diagnostics (its words are found again only when one is reported).
#include "ir/demos.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ir/names.hpp"
#include "util/files.hpp"
#include "util/memory.hpp"
#include "util/threads.hpp"

namespace mpg::ir {
namespace {

/// What a byte is to the word splitter: part of a word, white space between words, the end of
/// the line's words (a line break, or `#` starting a comment), or a control character (which
/// ends nothing but makes its word an error).
enum class ByteClass : std::uint8_t { Word, Space, Stop, Control };

constexpr std::array<ByteClass, 256> kByteClasses = [] {
  std::array<ByteClass, 256> table{};
  for (int c = 0; c < 0x20; ++c) table[static_cast<std::size_t>(c)] = ByteClass::Control;
  table[0x7f] = ByteClass::Control;
  for (char c : {' ', '\t', '\r', '\f', '\v'})
    table[static_cast<unsigned char>(c)] = ByteClass::Space;
  table['\n'] = table['#'] = ByteClass::Stop;
  return table;
}();

ByteClass byte_class(char c) {
  return kByteClasses[static_cast<unsigned char>(c)];
}
bool is_space(char c) {
  return byte_class(c) == ByteClass::Space;
}

/// The number of '\n' in text[begin, end), found with memchr: a line of a demonstrations file
/// is tens to hundreds of bytes, which memchr skips several times faster than std::count
/// compares them one by one (6.2 MB: 0.25 ms against 2 ms, measured).
std::size_t count_newlines(std::string_view text, std::size_t begin, std::size_t end) {
  std::size_t n = 0;
  const char* p = text.data() + begin;
  const char* const last = text.data() + end;
  while (p < last) {
    const void* newline = std::memchr(p, '\n', static_cast<std::size_t>(last - p));
    if (!newline) break;
    ++n;
    p = static_cast<const char*>(newline) + 1;
  }
  return n;
}

/// The words of `text` from `pos` to `end` (a line's words, without its comment): calls
/// `word(begin, end)` for each, left to right, until it returns false.
template <class Word>
void for_each_word(std::string_view text, std::uint32_t pos, std::uint32_t end, Word&& word) {
  for (std::uint32_t i = pos; i < end;) {
    if (is_space(text[i])) {
      ++i;
      continue;
    }
    std::uint32_t j = i + 1;
    while (j < end && !is_space(text[j])) ++j;
    if (!word(i, j)) return;
    i = j;
  }
}

/// The words seen so far and their ids, in a small open-addressing table over the file's text:
/// a file repeats a few words many times, and this lookup hashes a word from two 8-byte loads
/// and compares it with one memcmp, where the symbol table's would hash every byte into a
/// std::string map.
class WordCache {
 public:
  /// The id of `word` if it was stored, else nullopt; `slot` is where to store it.
  std::optional<SymbolId> find(std::string_view word, std::size_t& slot) const {
    for (slot = hash(word) >> (64 - kBits); !entries_[slot].word.empty(); slot = (slot + 1) & kMask)
      if (entries_[slot].word == word) return entries_[slot].id;
    return std::nullopt;
  }
  /// Stores `word` at `slot` (from find) unless the table is half full.
  void store(std::size_t slot, std::string_view word, SymbolId id) {
    if (2 * used_ >= kSize) return;
    entries_[slot] = {word, id};
    ++used_;
  }

 private:
  /// Mixes the first and the last 8 bytes and the length (a word's middle only costs probes).
  static std::uint64_t hash(std::string_view w) {
    std::uint64_t a = 0, b = w.size();
    if (w.size() >= 8) {
      std::memcpy(&a, w.data(), 8);
      std::uint64_t last = 0;
      std::memcpy(&last, w.data() + w.size() - 8, 8);
      b ^= last;
    } else {
      for (const char c : w) a = (a << 8) | static_cast<unsigned char>(c);
    }
    return ((a * 0x9E3779B97F4A7C15ULL) ^ b) * 0xC2B2AE3D27D4EB4FULL;
  }
  static constexpr std::size_t kBits = 9, kSize = std::size_t{1} << kBits, kMask = kSize - 1;
  struct Entry {
    std::string_view word;
    SymbolId id = 0;
  };
  std::vector<Entry> entries_ = std::vector<Entry>(kSize);
  std::size_t used_ = 0;
};

/// The demonstrations of a part of the threaded read, their terminals end to end: one
/// allocation per part where one per demonstration would make the threads contend for
/// malloc's heap and share its cache lines (two threads read at the speed of one).
struct Part {
  Sequence terminals;
  std::vector<std::size_t> ends;  ///< demonstration i is terminals[ends[i - 1], ends[i])
  std::vector<SourceRange> ranges;
  std::vector<std::uint32_t> lines;
  std::size_t newlines = 0;  ///< line breaks in the part's text (its reader counts them)
};

/// The reader behind both entry points, in one pass: each byte is classified once; `symbols`
/// is written only when `mutable_symbols`.
class LineReader {
 public:
  LineReader(std::string_view text, FileId file, const SymbolTable& symbols,
             SymbolTable* mutable_symbols, Diagnostics& diagnostics)
      : text_(text),
        file_(file),
        symbols_(symbols),
        mutable_symbols_(mutable_symbols),
        diagnostics_(diagnostics) {}

  /// Reads the lines that start in [begin, end) (end = size + 1: to the end of the text) into
  /// `out` (Demonstrations or Part); lines are numbered from 1 at `begin`. False when an
  /// error was reported.
  template <class Out>
  bool run(std::uint32_t begin, std::uint32_t end, Out& out) {
    const auto size = static_cast<std::uint32_t>(text_.size());
    const std::size_t newlines = count_newlines(text_, begin, std::min(end, size));
    reserve(out, newlines, std::min(end, size) - std::min(begin, size));
    std::uint32_t line = 1;
    for (std::uint32_t pos = begin; pos < end; ++line) {
      scratch_.clear();
      SourceRange range{file_, 0, 0};
      std::uint32_t i = pos;
      for (;;) {
        while (i < size && byte_class(text_[i]) == ByteClass::Space) ++i;
        if (i == size || byte_class(text_[i]) == ByteClass::Stop) break;
        std::uint32_t j = i;
        bool control = false;
        for (; j < size; ++j) {
          const ByteClass k = byte_class(text_[j]);
          if (k == ByteClass::Space || k == ByteClass::Stop) break;
          control |= k == ByteClass::Control;
        }
        if (range.end == 0) range.begin = i;
        range.end = j;
        word(i, j, control);
        i = j;
      }
      if (range.end != 0) add(out, range, line);
      const void* newline = i < size ? std::memchr(text_.data() + i, '\n', size - i) : nullptr;
      pos = newline
                ? static_cast<std::uint32_t>(static_cast<const char*>(newline) - text_.data()) + 1
                : size + 1;
    }
    return !failed_;
  }

 private:
  /// Room for the demonstrations of `newlines` + 1 lines over `bytes` of text.
  void reserve(Demonstrations& out, std::size_t newlines, std::size_t /*bytes*/) {
    out.sequences.reserve(newlines + 1);
    out.ranges.reserve(newlines + 1);
    out.lines.reserve(newlines + 1);
  }
  void reserve(Part& out, std::size_t newlines, std::size_t bytes) {
    out.newlines = newlines;
    // A word and its separator take at least 2 bytes.
    reserve_on_huge_pages(out.terminals, bytes / 2 + 1);
    out.ends.reserve(newlines + 1);
    out.ranges.reserve(newlines + 1);
    out.lines.reserve(newlines + 1);
  }
  void add(Demonstrations& out, SourceRange range, std::uint32_t line) {
    out.sequences.emplace_back(scratch_.begin(), scratch_.end());
    out.ranges.push_back(range);
    out.lines.push_back(line);
  }
  void add(Part& out, SourceRange range, std::uint32_t line) {
    out.terminals.insert(out.terminals.end(), scratch_.begin(), scratch_.end());
    out.ends.push_back(out.terminals.size());
    out.ranges.push_back(range);
    out.lines.push_back(line);
  }

  /// The word text_[i, j) (`control`: it holds a control character): its terminal goes to
  /// scratch_, or an error is reported at it.
  void word(std::uint32_t i, std::uint32_t j, bool control) {
    const std::string_view written = text_.substr(i, j - i);
    // A word in quotes is the name inside them, as in .mpg ('pick-far', '\'a').
    std::optional<std::string> unquoted;
    if (written.front() == '\'') {
      unquoted = unquote_name(written);
      if (!unquoted) {
        error(i, j,
              "malformed quoted word: expected '…' around the name, with only \\' and "
              "\\\\ as escapes");
        return;
      }
      control = !is_quotable_name(*unquoted);
    }
    if (control) {  // no .mpg text could name it
      error(i, j, "a control character in a word; terminals are printable");
      return;
    }
    const std::string_view word = unquoted ? std::string_view(*unquoted) : written;
    std::size_t slot = 0;
    std::optional<SymbolId> id = unquoted ? std::nullopt : cache_.find(word, slot);
    if (!id) {
      id = symbols_.find(word);
      if (!id && mutable_symbols_ != nullptr)
        id = mutable_symbols_->intern(word, SymbolKind::Terminal);
      if (id && symbols_.is_terminal(*id) && !unquoted) cache_.store(slot, word, *id);
    }
    if (!id || !symbols_.is_terminal(*id)) {
      std::string message = id ? "'" : "unknown terminal '";
      message.append(word).append(id ? "' is a non-terminal; demonstrations hold terminals only"
                                     : "'" + did_you_mean(word, terminal_names()));
      error(i, j, std::move(message));
      return;
    }
    scratch_.push_back(*id);
  }

  /// The table's terminals, the did-you-mean candidates, gathered at the first unknown word.
  const std::vector<std::string>& terminal_names() {
    if (!terminal_names_) {
      terminal_names_.emplace();
      for (std::size_t k = 0; k < symbols_.size(); ++k)
        if (symbols_.is_terminal(static_cast<SymbolId>(k)))
          terminal_names_->push_back(symbols_.name(static_cast<SymbolId>(k)));
    }
    return *terminal_names_;
  }

  void error(std::uint32_t i, std::uint32_t j, std::string message) {
    diagnostics_.error({file_, i, j}, std::move(message));
    failed_ = true;
  }

  std::string_view text_;
  FileId file_;
  const SymbolTable& symbols_;
  SymbolTable* mutable_symbols_;
  Diagnostics& diagnostics_;
  Sequence scratch_;  // the current line's terminals, copied out at their exact size
  WordCache cache_;   // terminals only: the errors are reported at every occurrence
  std::optional<std::vector<std::string>> terminal_names_;
  bool failed_ = false;
};

std::optional<Demonstrations> read_lines(const SourceManager& sources, FileId file,
                                         const SymbolTable& symbols, SymbolTable* mutable_symbols,
                                         Diagnostics& diagnostics) {
  const std::string_view text = sources.file(file).text();
  Demonstrations out;
  if (!LineReader(text, file, symbols, mutable_symbols, diagnostics)
           .run(0, static_cast<std::uint32_t>(text.size()) + 1, out))
    return std::nullopt;
  return out;
}

/// Moves the demonstrations of `parts` (in file order) into one Demonstrations: each part's
/// terminals become one vector per demonstration, and its lines are renumbered from the file's
/// first line.
Demonstrations join_parts(std::vector<Part>& parts) {
  Demonstrations out;
  std::size_t total = 0;
  for (const Part& part : parts) total += part.ends.size();
  out.sequences.reserve(total);
  out.ranges.reserve(total);
  out.lines.reserve(total);
  std::uint32_t lines_before = 0;
  for (Part& part : parts) {
    std::size_t begin = 0;
    for (const std::size_t end : part.ends) {
      out.sequences.emplace_back(part.terminals.begin() + static_cast<std::ptrdiff_t>(begin),
                                 part.terminals.begin() + static_cast<std::ptrdiff_t>(end));
      begin = end;
    }
    part.terminals = Sequence();  // freed once copied
    out.ranges.insert(out.ranges.end(), part.ranges.begin(), part.ranges.end());
    for (const std::uint32_t line : part.lines) out.lines.push_back(lines_before + line);
    lines_before += static_cast<std::uint32_t>(part.newlines);
  }
  return out;
}

/// Reads the text in `parts` runs of whole lines at once, on TBB's threads, and joins them in
/// file order: the same demonstrations as read_lines. Nullopt when a part found an error (the
/// caller then reads again in one thread, so that the diagnostics are those of one pass).
std::optional<Demonstrations> read_in_parts(std::string_view text, FileId file,
                                            const SymbolTable& symbols, unsigned parts) {
  // Part k holds the lines that start in [starts[k], starts[k + 1]).
  const auto size = static_cast<std::uint32_t>(text.size());
  std::vector<std::uint32_t> starts{0};
  for (unsigned k = 1; k < parts; ++k) {
    const std::size_t newline = text.find('\n', std::size_t{size} * k / parts);
    const auto start =
        newline == std::string_view::npos ? size + 1 : static_cast<std::uint32_t>(newline) + 1;
    starts.push_back(std::max(start, starts.back()));
  }
  starts.push_back(size + 1);
  std::vector<Part> read(parts);
  std::vector<char> ok(parts, 0);
  parallel_for(parts, [&](unsigned k) {
    Diagnostics diagnostics;
    try {
      ok[k] = LineReader(text, file, symbols, nullptr, diagnostics)
                  .run(starts[k], starts[k + 1], read[k]);
    } catch (...) {  // out of memory: the one-thread read reports it where it can
      ok[k] = 0;
    }
  });
  if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return std::nullopt;
  return join_parts(read);
}

}  // namespace

std::optional<Demonstrations> read_demonstrations(const SourceManager& sources, FileId file,
                                                  SymbolTable& symbols, Diagnostics& diagnostics,
                                                  UnknownWords unknown) {
  return read_lines(sources, file, symbols, unknown == UnknownWords::intern ? &symbols : nullptr,
                    diagnostics);
}

std::optional<Demonstrations> read_demonstrations(const SourceManager& sources, FileId file,
                                                  const SymbolTable& symbols,
                                                  Diagnostics& diagnostics, unsigned threads) {
  // Below about a megabyte a thread costs more than it saves.
  constexpr std::size_t kBytesPerThread = std::size_t{1} << 20;
  const std::string_view text = sources.file(file).text();
  const auto parts = static_cast<unsigned>(
      std::min<std::size_t>(threads, std::max<std::size_t>(text.size() / kBytesPerThread, 1)));
  if (parts > 1)
    if (auto read = read_in_parts(text, file, symbols, parts)) return read;
  return read_lines(sources, file, symbols, nullptr, diagnostics);
}

SourceRange word_range(const SourceManager& sources, SourceRange range, std::size_t k) {
  SourceRange found{range.file, range.end, range.end};
  std::size_t index = 0;
  for_each_word(sources.file(range.file).text(), range.begin, range.end,
                [&](std::uint32_t i, std::uint32_t j) {
                  if (index++ != k) return true;
                  found = {range.file, i, j};
                  return false;
                });
  return found;
}

}  // namespace mpg::ir
