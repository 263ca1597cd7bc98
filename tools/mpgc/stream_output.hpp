// SPDX-License-Identifier: Apache-2.0
// Buffered standard output for the mpgc subcommands (tools/): text and JSON are formatted with
// fmt into one memory buffer, which is written out in blocks of about 1 MiB while the output is
// produced. No stream per line, and no whole document in memory.
#pragma once

#include <fmt/format.h>
#include <cstdint>
#include <cstdio>
#include <string_view>
#include <utility>

namespace mpg::cli {

/// Standard output through one fmt::memory_buffer. Append with `put` and `format`, call
/// `maybe_flush()` after each unit of output (a line, a demonstration); the rest is written
/// when the writer is destroyed or flushed.
class StdoutWriter {
 public:
  /// Bytes gathered before one write(2).
  static constexpr std::size_t kBlock = std::size_t{1} << 20;

  StdoutWriter() = default;
  StdoutWriter(const StdoutWriter&) = delete;
  StdoutWriter& operator=(const StdoutWriter&) = delete;
  ~StdoutWriter() { flush(); }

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
    if (buffer_.size() != 0) std::fwrite(buffer_.data(), 1, buffer_.size(), stdout);
    std::fflush(stdout);
    buffer_.clear();
  }

 private:
  fmt::memory_buffer buffer_;
};

}  // namespace mpg::cli
