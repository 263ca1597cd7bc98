# SPDX-License-Identifier: Apache-2.0
"""Monaco, the editor of VS Code, in headless Chromium as a client of the real `mpgc lsp`
(editors/screenshot/): docs/figures/editors_hover.png and the ctest `editor_monaco`.

The page (monaco.html, monaco.js) loads monaco-editor, vscode-textmate and vscode-oniguruma from
node_modules/ here (`npm ci`, scripts/install-editor-deps.sh) and colours the text with the VS
Code extension's TextMate grammar. Its LSP messages travel through a DevTools binding: this
script runs Chromium with --remote-debugging-pipe, passes each message to `mpgc lsp` through
tests/lsp/lsp_client.py and each answer back, and forwards the server's diagnostics. The
session: open examples/tictactoe/tictactoe.mpg, type an `r` after `pick_near` (an undefined
symbol), show the hover on `pick_far` (editor.action.showHover), then check what the page shows
against the example's text (the squiggle's place, the hover's declaration, the colours of a
terminal, a non-terminal and a comment) and take the screenshot.

usage: monaco.py MPGC [OUT.png]    exit 77 (a ctest SKIP) without chromium or the npm packages"""
import base64
import fcntl
import json
import os
import queue
import re
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "lsp"))
from lsp_client import Client  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
MODULES = ["monaco-editor/min/vs/loader.js", "vscode-textmate/release/main.js",
           "vscode-oniguruma/release/onig.wasm"]
SIZE = (1000, 760)
TERMINAL, NONTERMINAL, COMMENT = "rgb(79, 193, 255)", "rgb(78, 201, 176)", "rgb(106, 153, 85)"


class DevTools:
    """The DevTools protocol over Chromium's --remote-debugging-pipe (fds 3 and 4, messages
    ended by NUL), attached to one page; events go to `on_event` while a call waits."""

    def __init__(self, profile, on_event):
        to_chrome, self._write = os.pipe()
        self._read, from_chrome = os.pipe()

        def fds():  # the child reads fd 3 and writes fd 4 (copies above 10 first: no clash)
            a, b = (fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_chrome, from_chrome))
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--no-first-run", "--no-default-browser-check", "--hide-scrollbars",
             "--allow-file-access-from-files",
             "--user-data-dir=" + profile, "--window-size=%d,%d" % SIZE, "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            pass_fds=(3, 4), preexec_fn=fds)
        os.close(to_chrome)
        os.close(from_chrome)
        self.on_event = on_event
        self.inbox = queue.Queue()
        self.responses = {}
        self.next_id = 1
        self.session = None
        threading.Thread(target=self._reader, daemon=True).start()
        page = next(t for t in self.call("Target.getTargets")["targetInfos"] if t["type"] == "page")
        self.session = self.call("Target.attachToTarget", {"targetId": page["targetId"],
                                                           "flatten": True})["sessionId"]

    def _reader(self):
        buf = b""
        while True:
            chunk = os.read(self._read, 1 << 16)
            if not chunk:
                self.inbox.put(None)
                return
            buf += chunk
            *messages, buf = buf.split(b"\0")
            for m in messages:
                self.inbox.put(json.loads(m))

    def send(self, method, params=None):
        mid = self.next_id
        self.next_id += 1
        msg = {"id": mid, "method": method, "params": params or {}}
        if self.session and not method.startswith("Target."):
            msg["sessionId"] = self.session
        os.write(self._write, json.dumps(msg).encode() + b"\0")
        return mid

    def call(self, method, params=None, timeout=60.0):
        mid = self.send(method, params)
        deadline = time.monotonic() + timeout
        while mid not in self.responses:
            msg = self.inbox.get(timeout=max(0.1, deadline - time.monotonic()))
            if msg is None:
                raise EOFError("chromium closed the DevTools pipe")
            if "id" in msg:
                self.responses[msg["id"]] = msg
            else:
                self.on_event(msg)
        msg = self.responses.pop(mid)
        if "error" in msg:
            raise RuntimeError("%s: %s" % (method, msg["error"]))
        return msg["result"]

    def evaluate(self, expression):
        """Runs `expression` in the page (awaiting a promise); its value, or an exception."""
        r = self.call("Runtime.evaluate", {"expression": expression, "awaitPromise": True,
                                           "returnByValue": True})
        if "exceptionDetails" in r:
            raise RuntimeError("page: %s" % json.dumps(r["exceptionDetails"])[:2000])
        return r["result"].get("value")

    def close(self):
        os.close(self._write)
        self.proc.terminate()
        self.proc.wait(timeout=30)


class Bridge:
    """Passes the page's LSP messages to `mpgc lsp` and the answers back."""

    def __init__(self, mpgc):
        self.lsp = Client(mpgc)
        self.legend = self.lsp.initialize()["capabilities"]["semanticTokensProvider"]["legend"]
        self.page = None
        self.errors = []

    def on_event(self, msg):
        if msg.get("method") == "Runtime.exceptionThrown":
            self.errors.append(msg["params"]["exceptionDetails"])
        if msg.get("method") != "Runtime.bindingCalled" or msg["params"]["name"] != "mpgLsp":
            return
        m = json.loads(msg["params"]["payload"])
        if "id" not in m:
            self.lsp.notify(m["method"], m["params"])
            if m["method"] in ("textDocument/didOpen", "textDocument/didChange"):
                uri = m["params"]["textDocument"]["uri"]
                params = {"uri": uri, "diagnostics": self.lsp.diagnostics(uri)}
                self.page.send("Runtime.evaluate", {"expression": "mpgDiagnostics(%s)" % json.dumps(params)})
            return
        r = self.lsp.request(m["method"], m["params"])
        self.page.send("Runtime.evaluate", {"expression": "mpgLspReply(%d, %s, %s)" % (
            m["id"], json.dumps(r.get("result")), json.dumps(r.get("error")))})


def wait_for(page, predicate, words, timeout=60.0):
    """What the page shows once `predicate` holds for it (polled), or the last state."""
    deadline = time.monotonic() + timeout
    while True:
        shown = page.evaluate("mpgShown(%s)" % json.dumps(words))
        if predicate(shown) or time.monotonic() > deadline:
            return shown
        time.sleep(0.1)


def expectations(text):
    """Where the session types and hovers, and what it must see, from the example's text."""
    lines = text.split("\n")
    typo_line = next(n for n, l in enumerate(lines) if re.search(r"->\s*pick_near\b", l))
    typo_col = re.search(r"pick_near\b", lines[typo_line]).start()
    hover_line = next(n for n, l in enumerate(lines) if re.search(r"\|\s*pick_far\b", l))
    hover_col = lines[hover_line].index("pick_far") + 3
    decl = next(n for n, l in enumerate(lines) if re.match(r"terminal .*\bpick_far\b", l))
    keywords = re.search(r"keywords\s*=\s*\[[^]]*\]", lines[decl]).group(0)
    head = next(re.match(r"([A-Z_]+)\s*->", l).group(1) for l in lines if re.match(r"[A-Z_]+\s*->", l))
    return {"typo": (typo_line + 1, typo_col + 1), "hover": (hover_line + 1, hover_col + 1),
            "hover_text": ["terminal pick_far { %s }" % keywords, "declared on line %d" % (decl + 1)],
            "nonterminal": head, "comment": lines[0][:lines[0].index(" ", 4) + 1]}  # '// One '



def check(shown, want):
    """The failures: what the page shows that the example's text says it should not."""
    problems = []
    line, col = want["typo"]
    hits = [m for m in shown["markers"] if m["line"] == line and m["column"] == col
            and m["endColumn"] == col + len("pick_nearr") and m["severity"] == 8]
    if len(hits) != 1 or "pick_nearr" not in hits[0]["message"]:
        problems.append("no error marker on pick_nearr at %d:%d: %s" % (line, col, shown["markers"]))
    for part in want["hover_text"]:
        if part not in (shown["hover"] or ""):
            problems.append("the hover does not show %r: %r" % (part, shown["hover"]))
    for word, colour in [("pick_far", TERMINAL), (want["nonterminal"], NONTERMINAL),
                         (want["comment"], COMMENT)]:
        if shown["color"].get(word) != colour:
            problems.append("%s is drawn in %s, not %s" % (word, shown["color"].get(word), colour))
    return problems


def main():
    mpgc = sys.argv[1]
    out = os.path.abspath(sys.argv[2] if len(sys.argv) > 2
                          else os.path.join(ROOT, "docs", "figures", "editors_hover.png"))
    missing = [m for m in MODULES if not os.path.exists(os.path.join(HERE, "node_modules", m))]
    if missing or not os.path.exists(CHROMIUM):
        print("skipped: needs %s and 'npm ci' in editors/screenshot (scripts/install-editor-deps.sh)"
              % CHROMIUM)
        return 77
    path = os.path.join(ROOT, "examples", "tictactoe", "tictactoe.mpg")
    text = open(path).read()
    want = expectations(text)
    bridge = Bridge(mpgc)
    with tempfile.TemporaryDirectory() as tmp:
        page = DevTools(os.path.join(tmp, "profile"), bridge.on_event)
        bridge.page = page
        try:
            page.call("Runtime.enable")
            page.call("Page.enable")
            page.call("Runtime.addBinding", {"name": "mpgLsp"})
            page.call("Emulation.setDeviceMetricsOverride", {"width": SIZE[0], "height": SIZE[1],
                                                             "deviceScaleFactor": 1, "mobile": False})
            page.call("Page.navigate", {"url": "file://" + os.path.join(HERE, "monaco.html")})
            wait_for_load(page)
            cfg = {"uri": "file://" + path, "text": text, "legend": bridge.legend,
                   "title": "tictactoe.mpg \u2014 Monaco %s, served by mpgc lsp" % monaco_version(),
                   "grammar": open(os.path.join(ROOT, "editors", "vscode", "syntaxes",
                                                "mpg.tmLanguage.json")).read(),
                   "wasm": base64.b64encode(open(os.path.join(
                       HERE, "node_modules", MODULES[2]), "rb").read()).decode()}
            page.evaluate("mpgStart(%s)" % json.dumps(cfg))
            page.evaluate("mpgType(%d, %d, 'r')" % (want["typo"][0], want["typo"][1] + len("pick_near")))
            page.evaluate("mpgHover(%d, %d)" % want["hover"])
            words = ["pick_far", want["nonterminal"], want["comment"]]
            shown = wait_for(page, lambda s: not check(s, want), words)
            problems = check(shown, want) + ["page error: %s" % json.dumps(e)[:500] for e in bridge.errors]
            png = base64.b64decode(page.call("Page.captureScreenshot", {"format": "png"})["data"])
        finally:
            page.close()
    assert bridge.lsp.close() == 0
    if problems:
        print("\n".join(problems))
        return 1
    tmp_out = out + ".tmp%d" % os.getpid()
    with open(tmp_out, "wb") as f:
        f.write(png)
    os.replace(tmp_out, out)
    print("monaco: marker, hover and colours as the text says; wrote", out)
    return 0


def wait_for_load(page, timeout=60.0):
    deadline = time.monotonic() + timeout
    while page.evaluate("typeof mpgStart === 'function' && document.readyState") != "complete":
        if time.monotonic() > deadline:
            raise TimeoutError("monaco.html did not load")
        time.sleep(0.05)


def monaco_version():
    return json.load(open(os.path.join(HERE, "node_modules", "monaco-editor", "package.json")))["version"]


if __name__ == "__main__":
    sys.exit(main())
