// SPDX-License-Identifier: Apache-2.0
// Offset ↔ position conversion for the LSP transport (ide/). Invalid UTF-8 bytes count as one
// unit each, so a broken buffer never makes a position fail.
#include "ide/line_index.hpp"

#include <algorithm>

namespace mpg::ide {

namespace {

// Length in bytes of the UTF-8 sequence led by `c` (1 for continuation and invalid bytes).
std::uint32_t sequence_length(unsigned char c) {
  if (c >= 0xF0 && c <= 0xF4) return 4;
  if (c >= 0xE0) return c <= 0xEF ? 3 : 1;
  if (c >= 0xC2) return 2;
  return 1;
}

// Units that one code point of `bytes` UTF-8 bytes takes in `encoding`.
std::uint32_t units(std::uint32_t bytes, Encoding encoding) {
  switch (encoding) {
    case Encoding::Utf8:
      return bytes;
    case Encoding::Utf16:
      return bytes == 4 ? 2 : 1;
    case Encoding::Utf32:
      return 1;
  }
  return bytes;
}

}  // namespace

LineIndex::LineIndex(std::string text) : text_(std::move(text)) {
  starts_.push_back(0);
  for (std::uint32_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n') starts_.push_back(i + 1);
}

Position LineIndex::position(std::uint32_t offset, Encoding encoding) const {
  offset = std::min<std::uint32_t>(offset, static_cast<std::uint32_t>(text_.size()));
  auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
  auto line = static_cast<std::uint32_t>(it - starts_.begin() - 1);
  std::uint32_t column = 0;
  for (std::uint32_t i = starts_[line]; i < offset;) {
    std::uint32_t n = std::min(sequence_length(static_cast<unsigned char>(text_[i])), offset - i);
    column += units(n, encoding);
    i += n;
  }
  return {line, column};
}

std::uint32_t LineIndex::offset(Position position, Encoding encoding) const {
  if (position.line >= starts_.size()) return static_cast<std::uint32_t>(text_.size());
  std::uint32_t i = starts_[position.line];
  std::uint32_t end = position.line + 1 < starts_.size() ? starts_[position.line + 1] - 1
                                                         : static_cast<std::uint32_t>(text_.size());
  if (end > i && text_[end - 1] == '\r') --end;
  std::uint32_t column = 0;
  while (i < end && column < position.character) {
    std::uint32_t n = std::min(sequence_length(static_cast<unsigned char>(text_[i])), end - i);
    column += units(n, encoding);
    i += n;
  }
  return i;
}

}  // namespace mpg::ide
