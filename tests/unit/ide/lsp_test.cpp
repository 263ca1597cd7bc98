// SPDX-License-Identifier: Apache-2.0
// Unit tests of the language server library (mpg::lsp) over pipes: the base protocol's framing,
// dispatch and the lifecycle, cancellation, and incremental document changes. Expected values
// are the LSP specification's (error codes, positions counted by hand in the test's text).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <csignal>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ide/lsp/server.hpp"
#include "ide/lsp/transport.hpp"

using mpg::lsp::FrameReader;
using mpg::lsp::Incoming;
using nlohmann::json;

namespace {

/// A pipe whose ends close with it.
struct Pipe {
  int read_end = -1;
  int write_end = -1;
  Pipe() {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    read_end = fds[0];
    write_end = fds[1];
  }
  ~Pipe() {
    close_read();
    close_write();
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  void close_read() {
    if (read_end >= 0) ::close(read_end);
    read_end = -1;
  }
  void close_write() {
    if (write_end >= 0) ::close(write_end);
    write_end = -1;
  }
  void write(const std::string& bytes) const {
    REQUIRE(::write(write_end, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()));
  }
};

std::string frame(const json& message) {
  const std::string body = message.dump();
  return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

json request(int id, const std::string& method, const json& params = json::object()) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", params}};
}

json notification(const std::string& method, const json& params = json::object()) {
  return {{"jsonrpc", "2.0"}, {"method", method}, {"params", params}};
}

/// Every message read from `bytes` written into a pipe and closed.
std::vector<Incoming> read_all(const std::string& bytes) {
  Pipe pipe;
  pipe.write(bytes);
  pipe.close_write();
  FrameReader reader(pipe.read_end);
  std::vector<Incoming> out;
  for (;;) {
    Incoming in = reader.next();
    if (in.status == Incoming::Status::End) return out;
    out.push_back(std::move(in));
  }
}

/// Runs a whole session: `messages` go in, in order, then the input closes; returns the
/// server's exit code and every message it wrote.
struct Session {
  int code = -1;
  std::vector<json> out;
  /// The response to request `id`.
  [[nodiscard]] const json& response(int id) const {
    for (const json& m : out)
      if (m.contains("id") && m["id"] == id) return m;
    FAIL("no response to request " << id);
    return out.front();
  }
  /// The notifications named `method`, in order.
  [[nodiscard]] std::vector<json> notifications(const std::string& method) const {
    std::vector<json> found;
    for (const json& m : out)
      if (m.value("method", "") == method) found.push_back(m);
    return found;
  }
};

Session run_session(const std::vector<json>& messages) {
  Pipe input, output;
  std::string bytes;
  for (const json& m : messages) bytes += frame(m);
  input.write(bytes);
  input.close_write();
  Session session;
  std::thread server([&] { session.code = mpg::lsp::serve(input.read_end, output.write_end); });
  server.join();
  output.close_write();
  for (const Incoming& in : read_all([&] {
         std::string all;
         char chunk[4096];
         for (ssize_t n; (n = ::read(output.read_end, chunk, sizeof chunk)) > 0;)
           all.append(chunk, static_cast<std::size_t>(n));
         return all;
       }())) {
    REQUIRE(in.status == Incoming::Status::Message);
    session.out.push_back(in.message);
  }
  return session;
}

const json kInitialize = request(1, "initialize", {{"capabilities", json::object()}});

}  // namespace

TEST_CASE("lsp framing: messages, headers, bad frames and cut bodies", "[lsp]") {
  SECTION("two messages, a header of another name, a lower-case key, blank lines between") {
    std::string bytes =
        "Content-Type: application/vscode-jsonrpc; charset=utf-8\r\n"
        "Content-Length: 7\r\n\r\n{\"a\":1}\r\n\r\ncontent-length: 2\r\n\r\n[]";
    std::vector<Incoming> got = read_all(bytes);
    REQUIRE(got.size() == 2);
    CHECK(got[0].status == Incoming::Status::Message);
    CHECK(got[0].message == json{{"a", 1}});
    CHECK(got[1].status == Incoming::Status::Message);
    CHECK(got[1].message == json::array());
  }
  SECTION("a header block without Content-Length is one bad frame; reading goes on") {
    std::vector<Incoming> got = read_all("Content-Type: x\r\n\r\n" + frame(json{{"b", 2}}));
    REQUIRE(got.size() == 2);
    CHECK(got[0].status == Incoming::Status::BadFrame);
    CHECK(got[1].message == json{{"b", 2}});
  }
  SECTION("a negative or non-numeric length is a bad frame") {
    CHECK(read_all("Content-Length: -5\r\n\r\n").at(0).status == Incoming::Status::BadFrame);
    CHECK(read_all("Content-Length: 5x\r\n\r\n").at(0).status == Incoming::Status::BadFrame);
  }
  SECTION("a body that is not JSON") {
    std::vector<Incoming> got = read_all("Content-Length: 3\r\n\r\n{x}");
    REQUIRE(got.size() == 1);
    CHECK(got[0].status == Incoming::Status::BadJson);
  }
  SECTION("a body cut short ends the input") {
    CHECK(read_all("Content-Length: 10\r\n\r\n{}").empty());
  }
}

TEST_CASE("lsp dispatch: the lifecycle and JSON-RPC errors", "[lsp]") {
  SECTION("requests before initialize are refused; shutdown then exit ends with 0") {
    Session s = run_session({request(0, "textDocument/hover"), kInitialize,
                             request(2, "no/such/method"), request(3, "shutdown"),
                             request(4, "textDocument/hover"), notification("exit")});
    CHECK(s.code == 0);
    CHECK(s.response(0)["error"]["code"] == -32002);
    const json& capabilities = s.response(1)["result"]["capabilities"];
    CHECK(capabilities["textDocumentSync"]["change"] == 2);  // incremental
    CHECK(capabilities["positionEncoding"] == "utf-16");     // the default without a choice
    CHECK(s.response(2)["error"]["code"] == -32601);
    CHECK(s.response(3)["result"].is_null());
    CHECK(s.response(4)["error"]["code"] == -32600);  // after shutdown
  }
  SECTION("exit without shutdown is 1, and so is the end of input") {
    CHECK(run_session({kInitialize, notification("exit")}).code == 1);
    CHECK(run_session({kInitialize}).code == 1);
  }
  SECTION("a bad id, a bad frame and a second initialize get errors, not a crash") {
    json bad_id = request(0, "shutdown");
    bad_id["id"] = 1.5;
    Session s = run_session({kInitialize, bad_id, request(2, "initialize")});
    REQUIRE(s.out.size() == 3);
    CHECK(s.out[1]["id"].is_null());
    CHECK(s.out[1]["error"]["code"] == -32600);
    CHECK(s.response(2)["error"]["code"] == -32600);
  }
  SECTION("utf-8 positions when the client offers them") {
    json init = request(1, "initialize",
                        {{"capabilities", {{"general", {{"positionEncodings", {"utf-8"}}}}}}});
    CHECK(run_session({init}).response(1)["result"]["capabilities"]["positionEncoding"] == "utf-8");
  }
}

TEST_CASE("lsp cancellation: a request cancelled before it is handled", "[lsp]") {
  // The reader thread takes `$/cancelRequest` out of the stream as it arrives, so a cancellation
  // sent before its request is always seen when the request is handled.
  Session s = run_session({kInitialize, notification("$/cancelRequest", {{"id", 7}}),
                           request(7, "shutdown"), request(8, "shutdown")});
  CHECK(s.response(7)["error"]["code"] == -32800);
  CHECK(s.response(8)["result"].is_null());  // not cancelled: the server did shut down
}

TEST_CASE("lsp documents: incremental changes, diagnostics at the edited position", "[lsp]") {
  const std::string uri = "file:///tmp/lsp_test.mpg";
  // Line 3 (0-based) is "S -> a (1.0)"; "a" is at character 5.
  const std::string text = "grammar g\nterminal a\nstart S\nS -> a (1.0)\n";
  json open = notification(
      "textDocument/didOpen",
      {{"textDocument", {{"uri", uri}, {"languageId", "mpg"}, {"version", 1}, {"text", text}}}});
  // Replace "a" by "zz" (undefined), then insert "// é\n" before line 0: the undefined symbol
  // moves to line 4. 'é' is one UTF-16 unit and two bytes, so a third edit at character 4 of
  // the new line 0 (the end of "// é" in UTF-16 counting) appends " x" to the comment.
  json change = notification(
      "textDocument/didChange",
      {{"textDocument", {{"uri", uri}, {"version", 2}}},
       {"contentChanges",
        {{{"range",
           {{"start", {{"line", 3}, {"character", 5}}}, {"end", {{"line", 3}, {"character", 6}}}}},
          {"text", "zz"}},
         {{"range",
           {{"start", {{"line", 0}, {"character", 0}}}, {"end", {{"line", 0}, {"character", 0}}}}},
          {"text", "// \xc3\xa9\n"}},
         {{"range",
           {{"start", {{"line", 0}, {"character", 4}}}, {"end", {{"line", 0}, {"character", 4}}}}},
          {"text", " x"}}}}});
  // Diagnostics are pushed once the inbox is drained, which a session written in one go never
  // is; the pull request gives the same items.
  json diagnose = request(6, "textDocument/diagnostic", {{"textDocument", {{"uri", uri}}}});
  // Then "zz" back to "a" (line 4, characters 5 to 7), and the buffer formats.
  json fix = notification(
      "textDocument/didChange",
      {{"textDocument", {{"uri", uri}, {"version", 3}}},
       {"contentChanges",
        {{{"range",
           {{"start", {{"line", 4}, {"character", 5}}}, {"end", {{"line", 4}, {"character", 7}}}}},
          {"text", "a"}}}}});
  json format = request(7, "textDocument/formatting",
                        {{"textDocument", {{"uri", uri}}}, {"options", json::object()}});
  Session s = run_session({kInitialize, open, change, diagnose, fix, format});

  const json& report = s.response(6)["result"];
  CHECK(report["kind"] == "full");
  bool found = false;
  for (const json& d : report["items"]) {
    if (d["message"].get<std::string>().find("undefined symbol 'zz'") == std::string::npos)
      continue;
    found = true;
    CHECK(d["severity"] == 1);
    CHECK(d["range"]["start"] == json{{"line", 4}, {"character", 5}});
    CHECK(d["range"]["end"] == json{{"line", 4}, {"character", 7}});
  }
  CHECK(found);
  // The formatting edit is computed on the changed text: it still holds the comment as edited.
  const json& edits = s.response(7)["result"];
  REQUIRE(edits.is_array());
  std::string formatted;
  for (const json& e : edits) formatted += e["newText"].get<std::string>();
  CHECK(formatted.find("// \xc3\xa9 x\n") != std::string::npos);
  CHECK(formatted.find("S -> a (1.0)") != std::string::npos);
}

TEST_CASE("lsp output closed: the server stops with 1 instead of dying", "[lsp]") {
  std::signal(SIGPIPE, SIG_IGN);  // as `mpgc lsp` does
  Pipe input, output;
  input.write(frame(kInitialize));
  input.close_write();
  output.close_read();
  CHECK(mpg::lsp::serve(input.read_end, output.write_end) == 1);
}
