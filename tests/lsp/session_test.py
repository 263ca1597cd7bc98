# SPDX-License-Identifier: Apache-2.0
"""Scripted LSP session on one example (tests/lsp/): initialize, didOpen with an error,
publishDiagnostics (ranges checked), didChange to the clean text, hover, definition, references,
completion (also in a half-typed buffer), rename, formatting, outline, semantic tokens, a
module file opened beside it (no diagnostics, formatted as `mpgc fmt` does), shutdown and exit. Expectations are derived from the example's text with regular expressions,
independently of the server (and, for formatting, from `mpgc fmt`).

usage: session_test.py MPGC SOURCE_DIR EXAMPLE.mpg"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from lsp_client import Client, utf16_position, apply_edits  # noqa: E402

FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL:", what)


def strip_comments(text):
    """Comments blanked out (same length), so offsets stay valid."""
    return re.sub(r"//[^\n]*|/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group()), text,
                  flags=re.S)


def strip_blocks(text):
    """Statement blocks `{ … }` blanked out, nested braces included."""
    out, depth = [], 0
    for c in text:
        if c == "{":
            depth += 1
        if depth and c != "\n":
            out.append(" ")
        else:
            out.append(c)
        if c == "}" and depth:
            depth -= 1
    return "".join(out)


class Model:
    """What the example declares, read with regular expressions."""

    def __init__(self, text, source_dir):
        self.source_dir = source_dir
        code = strip_comments(text)
        self.code = code
        self.terminals = []
        for m in re.finditer(r"^terminal\s+([\w\s,]+?)\s*(?:\{|$)", code, re.M):
            self.terminals += [n.strip() for n in m.group(1).split(",")]
        flat = strip_blocks(code)
        self.lhs = [m.group(1) for m in re.finditer(r"^(\w+)\s*->", flat, re.M)]
        self.first_lhs = {}
        for m in re.finditer(r"^(\w+)\s*->", flat, re.M):
            self.first_lhs.setdefault(m.group(1), m.start(1))
        self.alternatives = {}
        starts = [m.start() for m in re.finditer(r"^\w+\s*->", flat, re.M)] + [len(flat)]
        for b, e in zip(starts, starts[1:]):
            rule = flat[b:e]
            name = re.match(r"(\w+)", rule).group(1)
            for alt in re.finditer(r"(?:->|\|)\s*([\w\s]+?)\s*\(([^)]*)\)", rule):
                self.alternatives.setdefault(name, []).append((alt.group(1).split(), alt.group(2)))
        self.modules = re.findall(r"^use\s+(\w+)", code, re.M)
        self.attributes = []  # (scope, symbols, kind words, name, type)
        sources = [code] + [strip_comments(open(os.path.join(source_dir, "stdlib", m + ".mpg")).read())
                            for m in self.modules]
        for src in sources:
            for block in re.finditer(r"^attributes\s+([^{]+)\{([^}]*)\}", src, re.M):
                head = [s.strip() for s in block.group(1).split(",")]
                for d in re.finditer(r"((?:extern\s+)?(?:inherited|synthesized|threaded))\s+(\w+)\s*:\s*([\w<>]+)",
                                     block.group(2)):
                    self.attributes.append((head, " ".join(d.group(1).split()), d.group(2), d.group(3)))
        lib = re.search(r'^library\s+"([^"]+)"', code, re.M)
        self.library = lib.group(1) if lib else None

    def attributes_of(self, symbol):
        terminal = symbol in self.terminals
        out = []
        for head, kind, name, typ in self.attributes:
            if head == ["terminal"] and terminal or head == ["nonterminal"] and not terminal \
                    or symbol in head:
                out.append((kind, name, typ))
        return out

    def words(self, name):
        return [m.start() for m in re.finditer(r"\b%s\b" % re.escape(name), self.code)]


def diagnostics(s):
    """didOpen with an error, a warning with its code, then the clean text."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    # didOpen with an error: an undefined symbol after the first right-hand symbol.
    m = re.search(r"^(\w+)\s*->\s*(\w+)", strip_blocks(model.code), re.M)
    bad = text[:m.end(2)] + " q_undefined_zz" + text[m.end(2):]
    c.notify("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "mpg",
                                                       "version": 1, "text": bad}})
    diags = c.diagnostics(uri)
    want = {"start": utf16_position(bad, m.end(2) + 1),
            "end": utf16_position(bad, m.end(2) + 1 + len("q_undefined_zz"))}
    hits = [d for d in diags if "q_undefined_zz" in d["message"]]
    check(len(hits) == 1 and hits[0]["range"] == want and hits[0]["severity"] == 1,
          f"undefined-symbol diagnostic at {want}: {diags}")

    # An unreachable rule: a warning with its -W code, at the new left-hand side.
    extra = bad + "\nZZ_unreached -> %s (1.0)\n" % (model.terminals[0] if model.terminals else m.group(2))
    c.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 2},
                                        "contentChanges": [{"text": extra}]})
    diags = c.diagnostics(uri)
    zz = extra.index("ZZ_unreached")
    warn = [d for d in diags if d.get("code") == "-Wunreachable"]
    check(len(warn) == 1 and warn[0]["severity"] == 2 and warn[0]["range"] ==
          {"start": utf16_position(extra, zz), "end": utf16_position(extra, zz + len("ZZ_unreached"))},
          f"unreachable warning: {diags}")

    # Back to the clean text, as an incremental change that deletes both insertions.
    tail = extra.index("\nZZ_unreached")
    c.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 3}, "contentChanges": [
        {"range": {"start": utf16_position(extra, tail), "end": utf16_position(extra, len(extra))}, "text": ""},
        {"range": {"start": utf16_position(bad, m.end(2)),
                   "end": utf16_position(bad, m.end(2) + len(" q_undefined_zz"))}, "text": ""}]})
    check(c.diagnostics(uri) == [], "clean text has no diagnostics")


def hovers(s):
    """Hover on non-terminals, terminals (with the library) and attribute references."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    # Hover on every non-terminal's first definition: its productions with probabilities.
    for name in nonterminals:
        h = c.result("textDocument/hover", at(text, model.first_lhs[name]))
        value = h["contents"]["value"] if h else ""
        for syms, p in model.alternatives.get(name, []):
            check(" ".join(syms) + " (" + p + ")" in value, f"hover {name} shows {syms} ({p}): {value}")
    # Hover on a terminal: keywords, and the library's DOFs and duration.
    lib = None
    if model.library:
        lib = json.load(open(os.path.join(os.path.dirname(path), model.library)))
    for name in model.terminals:
        h = c.result("textDocument/hover", at(text, model.words(name)[0]))
        value = h["contents"]["value"] if h else ""
        check("terminal " + name in value, f"hover terminal {name}: {value}")
        if lib:
            prim = next(p for p in lib["primitives"] if p["name"] == name)
            check("DOFs: %d" % len(lib["dofs"]) in value and "%.3f s" % prim["duration"] in value,
                  f"library hover of {name}: {value}")
    # Hover on each attribute reference `X.attr` (X a symbol of the file).
    for mm in re.finditer(r"\b(\w+)(?:\[\d+\])?\.(\w+)", model.code):
        sym, attr = mm.group(1), mm.group(2)
        decls = [a for a in model.attributes_of(sym) if a[1] == attr]
        if sym not in model.terminals and sym not in nonterminals or not decls:
            continue
        h = c.result("textDocument/hover", at(text, mm.start(2)))
        kind, _, typ = decls[0]
        check(h and f"{kind} {attr}: {typ}" in h["contents"]["value"], f"hover {sym}.{attr}: {h}")


def navigation(s):
    """Definition (also into the stdlib) and references."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    # Definition of a non-terminal used on a right-hand side: its first rule.
    flat = strip_blocks(model.code)
    for mm in re.finditer(r"(?:->|\|)\s*([\w\s]+?)\s*\(", flat):
        used = [(mm.start(1) + s.start(), s.group()) for s in re.finditer(r"\w+", mm.group(1))]
        for off, name in used:
            if name in model.first_lhs:
                d = c.result("textDocument/definition", at(text, off))
                want = {"start": utf16_position(text, model.first_lhs[name]),
                        "end": utf16_position(text, model.first_lhs[name] + len(name))}
                check(d and d[0]["uri"] == uri and d[0]["range"] == want, f"definition of {name}: {d}")
                break
    # Definition of a used module: the stdlib's virtual document, at its `module NAME`.
    for name in model.modules:
        d = c.result("textDocument/definition", at(text, model.code.index("use " + name) + 4))
        check(len(d) == 1 and d[0]["uri"] == f"mpg-stdlib:///{name}.mpg", f"module definition {d}")
        if d:
            mod = c.result("mpg/moduleText", {"uri": d[0]["uri"]})["text"]
            r = d[0]["range"]
            line = mod.split("\n")[r["start"]["line"]]
            check(line[r["start"]["character"]:r["end"]["character"]] == name, "module range")
            # The module document answers too, also under VS Code's one-slash spelling.
            for decl in re.finditer(r"(threaded|inherited|synthesized)\s+(\w+)\s*:", strip_comments(mod)):
                h = c.result("textDocument/hover", {"textDocument": {"uri": f"mpg-stdlib:/{name}.mpg"},
                                                    "position": utf16_position(mod, decl.start(2))})
                check(h and f"{decl.group(1)} {decl.group(2)}:" in h["contents"]["value"],
                      f"hover in module {name} on {decl.group(2)}: {h}")

    # References: every word occurrence outside comments.
    for name in nonterminals[:3] + model.terminals[:3]:
        refs = c.result("textDocument/references", dict(at(text, model.words(name)[0]),
                                                        context={"includeDeclaration": True}))
        got = sorted((r["range"]["start"]["line"], r["range"]["start"]["character"]) for r in refs)
        want = sorted((utf16_position(text, o)["line"], utf16_position(text, o)["character"])
                      for o in model.words(name))
        check(got == want, f"references of {name}: {got} != {want}")


def editing(s):
    """Completion, rename with its refusals, formatting."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    # Completion where a right-hand side starts: every symbol and the keywords.
    arrow = re.search(r"->\s*", model.code)
    items = {i["label"] for i in c.result("textDocument/completion", at(text, arrow.end()))["items"]}
    check(set(model.terminals) | set(nonterminals) | {"assert", "terminal"} <= items,
          f"symbol completion: {sorted(items)}")

    # Rename a non-terminal: the same text as a word-wise substitution (comments aside).
    target = nonterminals[-1]
    new = target + "_renamed"
    res = c.result("textDocument/rename", dict(at(text, model.first_lhs[target]), newName=new))
    renamed = apply_edits(text, res["changes"][uri])
    check(strip_comments(renamed) == re.sub(r"\b%s\b" % target, new, model.code),
          f"rename {target} -> {new}")
    if model.terminals:
        clash = c.request("textDocument/rename", dict(at(text, model.first_lhs[target]),
                                                      newName=model.terminals[0]))
        check("error" in clash, f"rename onto a terminal is refused: {clash}")
    kw = c.request("textDocument/rename", dict(at(text, model.first_lhs[target]), newName="assert"))
    check("error" in kw, "rename to a keyword is refused")

    # Formatting: the canonical text of `mpgc fmt`.
    fmt = subprocess.run([mpgc, "fmt", path], capture_output=True, text=True).stdout
    edits = c.result("textDocument/formatting", {"textDocument": doc,
                                                 "options": {"tabSize": 2, "insertSpaces": True}})
    check(apply_edits(text, edits) == fmt, "formatting gives the text of mpgc fmt")


def outline(s):
    """Document symbols and semantic tokens."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    # Outline and semantic tokens.
    symbols = c.result("textDocument/documentSymbol", {"textDocument": doc})
    check([s["name"] for s in symbols if s["kind"] == 5] == model.lhs, "outline lists every rule")
    legend = caps["semanticTokensProvider"]["legend"]["tokenTypes"]
    data = c.result("textDocument/semanticTokens/full", {"textDocument": doc})["data"]
    lines, line, col, seen = text.split("\n"), 0, 0, set()
    for i in range(0, len(data), 5):
        dl, dc, length, typ, _ = data[i:i + 5]
        line, col = line + dl, (col + dc if dl == 0 else dc)
        word = lines[line].encode("utf-16-le")[2 * col:2 * (col + length)].decode("utf-16-le")
        kind = legend[typ]
        seen.add(kind)
        if kind == "terminal":
            check(word in model.terminals, f"token {word} is a terminal")
        if kind == "nonterminal":
            check(word in nonterminals, f"token {word} is a non-terminal")
    check("nonterminal" in seen, "semantic tokens mark non-terminals")


def half_typed(s):
    """A half-typed buffer still completes and hovers."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    # A half-typed buffer: `X.` at the end still completes X's attributes and hovers elsewhere.
    x = nonterminals[0]
    half = text + f"\nZZ_half -> {x} (1.0) {{\n  {x}."
    c.notify("textDocument/didChange", {"textDocument": {"uri": uri, "version": 4},
                                        "contentChanges": [{"text": half}]})
    check(any(d["severity"] == 1 for d in c.diagnostics(uri)), "half-typed buffer has an error")
    items = {i["label"] for i in c.result("textDocument/completion", at(half, len(half)))["items"]}
    check(items == {a[1] for a in model.attributes_of(x)}, f"attributes of {x}: {items}")
    h = c.result("textDocument/hover", at(half, model.first_lhs[x]))
    check(h is not None and x + " ->" in h["contents"]["value"], "hover in a half-typed buffer")


def module_file(s):
    """The built-in module as a document of its own: no diagnostics, and `mpgc fmt`'s text."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    module = os.path.join(model.source_dir, "stdlib", "sequencing.mpg")
    mtext = open(module, encoding="utf-8").read()
    muri = "file://" + module
    c.notify("textDocument/didOpen", {"textDocument": {"uri": muri, "languageId": "mpg",
                                                       "version": 1, "text": mtext}})
    check(c.diagnostics(muri) == [], "a module file has no diagnostics")
    fmt = subprocess.run([mpgc, "fmt", module], capture_output=True, text=True)
    check(fmt.returncode == 0, f"mpgc fmt formats a module: {fmt.stderr}")
    edits = c.result("textDocument/formatting", {"textDocument": {"uri": muri},
                                                 "options": {"tabSize": 2, "insertSpaces": True}})
    check(apply_edits(mtext, edits) == fmt.stdout, "a module's formatting gives mpgc fmt's text")


def finish(s):
    """shutdown, exit, and a quiet stderr."""
    c, text, uri, model, nonterminals, caps, doc, at, mpgc, path = s
    code = c.close()
    check(code == 0, f"exit code {code} after shutdown and exit")
    err = c.proc.stderr.read().decode()
    check(err == "", f"nothing on stderr: {err}")


def main():
    mpgc, source_dir, path = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
    text = open(path, encoding="utf-8").read()
    uri = "file://" + path
    model = Model(text, source_dir)
    nonterminals = [n for n in model.first_lhs]
    c = Client(mpgc)
    caps = c.initialize()["capabilities"]
    check(caps["hoverProvider"] and caps["definitionProvider"], "capabilities")
    doc = {"uri": uri}

    def at(t, offset):
        return {"textDocument": doc, "position": utf16_position(t, offset)}

    s = (c, text, uri, model, nonterminals, caps, doc, at, mpgc, path)
    for phase in (diagnostics, hovers, navigation, editing, outline, half_typed, module_file,
                  finish):
        phase(s)
    print(f"{os.path.basename(path)}: {'FAILED' if FAILURES else 'ok'}")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
