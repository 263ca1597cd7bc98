// SPDX-License-Identifier: Apache-2.0
// Buffered output for documents of any size (util/): text and JSON are formatted with fmt into
// one memory buffer, which is written to a stream in blocks of about 1 MiB while the output is
// produced (no stream per line, and no whole document in memory), or kept as a string.
#pragma once

#include <fmt/format.h>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>

namespace mpg {

/// A stream (standard output by default) through one fmt::memory_buffer. Append with `put` and
/// `format`, call `maybe_flush()` after each unit of output (a line, a demonstration); the rest
/// is written when the writer is destroyed or flushed. With no stream (nullptr), the text stays
/// in the buffer for `take()`.
class BufferedWriter {
 public:
  /// Bytes gathered before one write(2).
  static constexpr std::size_t kBlock = std::size_t{1} << 20;

  explicit BufferedWriter(std::FILE* stream = stdout) : stream_(stream) {}
  BufferedWriter(const BufferedWriter&) = delete;
  BufferedWriter& operator=(const BufferedWriter&) = delete;
  ~BufferedWriter() { flush(); }

  void put(std::string_view text) { buffer_.append(text.data(), text.data() + text.size()); }
  void put(char c) { buffer_.push_back(c); }
  /// An unsigned integer in decimal, as fmt's "{}" writes it.
  void put_uint(std::uint64_t n) {
    const fmt::format_int digits(n);
    buffer_.append(digits.data(), digits.data() + digits.size());
  }
  template <class... Args>
  void format(fmt::format_string<Args...> format, Args&&... args) {
    fmt::format_to(fmt::appender(buffer_), format, std::forward<Args>(args)...);
  }
  void maybe_flush() {
    if (buffer_.size() >= kBlock) flush();
  }
  void flush() {
    if (stream_ == nullptr) return;
    if (buffer_.size() != 0) std::fwrite(buffer_.data(), 1, buffer_.size(), stream_);
    std::fflush(stream_);
    buffer_.clear();
  }
  /// The text gathered so far (all of it with no stream), emptying the buffer.
  std::string take() {
    std::string text(buffer_.data(), buffer_.size());
    buffer_.clear();
    return text;
  }

 private:
  std::FILE* stream_;
  fmt::memory_buffer buffer_;
};

}  // namespace mpg
