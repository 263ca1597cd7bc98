// SPDX-License-Identifier: Apache-2.0
// The LSP base protocol (mpg::lsp): framing, the reader thread and the writer. Garbage, truncated
// and oversized frames become BadFrame or BadJson items, which the server answers with errors.
#include "ide/lsp/transport.hpp"

#include <unistd.h>
#include <cerrno>
#include <memory>
#include <string_view>
#include <thread>

namespace mpg::lsp {

namespace {

constexpr std::size_t kMaxBody = 256u << 20;  // bytes: no editor sends a bigger buffer
constexpr std::size_t kMaxHeaderLine = 1u << 16;

}  // namespace

bool FrameReader::fill() {
  if (eof_) return false;
  if (pos_ > 0 && pos_ == buffer_.size()) {
    buffer_.clear();
    pos_ = 0;
  }
  char chunk[65536];
  for (;;) {
    ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    eof_ = true;
    return false;
  }
}

// One header line without its terminator; nullopt at end of input. Over-long lines are cut.
std::optional<std::string> FrameReader::line() {
  for (;;) {
    std::size_t nl = buffer_.find('\n', pos_);
    if (nl != std::string::npos) {
      std::string l = buffer_.substr(pos_, nl - pos_);
      pos_ = nl + 1;
      if (!l.empty() && l.back() == '\r') l.pop_back();
      return l.substr(0, kMaxHeaderLine);
    }
    if (buffer_.size() - pos_ > kMaxHeaderLine) {
      std::string l = buffer_.substr(pos_, kMaxHeaderLine);
      pos_ = buffer_.size();
      return l;
    }
    if (!fill()) return std::nullopt;
  }
}

Incoming FrameReader::next() {
  std::optional<std::size_t> length;
  bool any = false, bad = false;
  for (;;) {
    std::optional<std::string> l = line();
    if (!l) return {};
    if (l->empty()) {
      if (any) break;
      continue;  // blank lines between messages
    }
    any = true;
    constexpr std::string_view kKey = "content-length:";
    std::string lower;
    for (char c : l->substr(0, kKey.size()))
      lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower != kKey) {
      if (l->find(':') == std::string::npos) bad = true;
      continue;
    }
    std::string value = l->substr(kKey.size());
    std::size_t used = 0;
    try {
      unsigned long long n = std::stoull(value, &used);
      if (value.find_first_not_of(" \t", used) != std::string::npos ||
          value.find('-') != std::string::npos)
        throw std::invalid_argument("");
      length = static_cast<std::size_t>(n);
    } catch (const std::exception&) {
      bad = true;
    }
  }
  if (bad || !length)
    return {Incoming::Status::BadFrame, nullptr, "malformed header: expected 'Content-Length: N'"};
  if (*length > kMaxBody) return {Incoming::Status::BadFrame, nullptr, "message too large"};
  while (buffer_.size() - pos_ < *length)
    if (!fill()) return {};
  std::string body = buffer_.substr(pos_, *length);
  pos_ += *length;
  nlohmann::json j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded())
    return {Incoming::Status::BadJson, nullptr, "the message is not valid JSON"};
  return {Incoming::Status::Message, std::move(j), {}};
}

void start_reader(std::shared_ptr<Inbox> inbox, int fd) {
  std::thread([inbox = std::move(inbox), fd] {
    FrameReader reader(fd);
    for (;;) {
      Incoming in = reader.next();
      bool end = in.status == Incoming::Status::End;
      const nlohmann::json& m = in.message;
      if (in.status == Incoming::Status::Message && m.is_object() && m.contains("method") &&
          m["method"] == "$/cancelRequest" && m.contains("params") && m["params"].is_object() &&
          m["params"].contains("id")) {
        std::lock_guard lock(inbox->mutex_);
        inbox->cancelled_.insert(m["params"]["id"].dump());
        continue;
      }
      inbox->push(std::move(in));
      if (end) return;
    }
  }).detach();
}

void Inbox::push(Incoming in) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(in));
  }
  ready_.notify_one();
}

Incoming Inbox::pop() {
  std::unique_lock lock(mutex_);
  ready_.wait(lock, [this] { return !queue_.empty(); });
  Incoming in = std::move(queue_.front());
  queue_.pop_front();
  return in;
}

bool Inbox::empty() {
  std::lock_guard lock(mutex_);
  return queue_.empty();
}

bool Inbox::take_cancelled(const std::string& id) {
  std::lock_guard lock(mutex_);
  return cancelled_.erase(id) > 0;
}

void write_message(int fd, const nlohmann::json& message) {
  std::string body = message.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string frame = "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  std::string_view rest = frame;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd, rest.data(), rest.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputClosed{};
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace mpg::lsp
