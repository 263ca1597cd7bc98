// SPDX-License-Identifier: Apache-2.0
// The LSP base protocol (mpg::lsp): `Content-Length` framed JSON-RPC messages read from a file
// descriptor on a reader thread, so that `$/cancelRequest` is seen while a request waits, and
// written to another descriptor.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

namespace mpg::lsp {

/// One incoming message: a parsed JSON value, or the reason it could not be read.
struct Incoming {
  enum class Status : std::uint8_t { Message, BadFrame, BadJson, End } status = Status::End;
  nlohmann::json message;
  std::string error;
};

/// Reads framed messages from a file descriptor. Headers other than Content-Length are
/// ignored; a header block without a usable Content-Length is one BadFrame.
class FrameReader {
 public:
  explicit FrameReader(int fd) : fd_(fd) {}
  /// The next message, or End at end of input (also when a body is cut short).
  Incoming next();

 private:
  bool fill();
  std::optional<std::string> line();
  int fd_;
  std::string buffer_;
  std::size_t pos_ = 0;
  bool eof_ = false;
};

/// The messages read so far, filled by a reader thread and drained by the server loop.
/// Cancellations are taken out of the stream as they arrive.
class Inbox {
 public:
  /// Blocks until a message is there.
  Incoming pop();
  [[nodiscard]] bool empty();
  /// Whether the request `id` (its JSON dump) was cancelled; forgets it.
  bool take_cancelled(const std::string& id);

 private:
  friend void start_reader(std::shared_ptr<Inbox> inbox, int fd);
  void push(Incoming in);
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Incoming> queue_;
  std::set<std::string> cancelled_;
};

/// Starts a detached thread that reads `fd` into `inbox` until end of input; the thread shares
/// the inbox, so it may outlive the server loop.
void start_reader(std::shared_ptr<Inbox> inbox, int fd);

/// Thrown by write_message when the client no longer reads (its end of the output closed).
struct OutputClosed {};

/// Writes one message with its Content-Length header to the descriptor `fd`; throws
/// OutputClosed when that fails.
void write_message(int fd, const nlohmann::json& message);

}  // namespace mpg::lsp
