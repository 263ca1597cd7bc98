# SPDX-License-Identifier: Apache-2.0
"""The Emacs mode's test (editors/emacs/test/, the ctest `editor_emacs`): `emacs --batch` loads
editors/emacs/mpg-mode.el and fontifies every example and stdlib module (faces.el); every
character's face must be the one that the file's text gives it here, by a small lexer and
regular expressions: comments, strings, the language's keywords (read from the compiler's list
in ir/names.cpp), types, builtins, rule heads and `.attribute` names, and no face on anything
else. Then the mode must not have loaded eglot, and once eglot loads (Emacs 29's own, or a
stand-in on Emacs 28, which has none) `mpgc lsp` must be registered for mpg-mode.

usage: run.py ROOT    exit 77 (a ctest SKIP) without emacs"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

HEADER = {"grammar", "module", "use", "library"}
CONSTANTS = {"true", "false"}
TYPES = {"number", "int", "bool", "string", "point", "list", "map"}
BUILTINS = {"producible", "empty", "len"}
COMMENT = {"font-lock-comment-face", "font-lock-comment-delimiter-face"}


def language_keywords(root):
    """The keywords of the language: the kKeywords array of ir/names.cpp."""
    src = open(os.path.join(root, "ir", "names.cpp")).read()
    body = re.search(r"kKeywords\s*=\s*\{(.*?)\};", src, re.S).group(1)
    return set(re.findall(r'"(\w+)"', body))


def word_face(text, start, end, keywords):
    """The face of the word text[start:end] outside comments and strings (None: no face)."""
    word = text[start:end]
    if word in keywords:
        return ("font-lock-preprocessor-face" if word in HEADER else
                "font-lock-constant-face" if word in CONSTANTS else "font-lock-keyword-face")
    if word in TYPES:
        return "font-lock-type-face"
    if word in BUILTINS:
        return "font-lock-builtin-face"
    line_start = text.rfind("\n", 0, start) + 1
    if re.fullmatch(r"[ \t]*", text[line_start:start]) and re.match(r"[ \t]*->", text[end:]):
        return "font-lock-function-name-face"  # a rule's head: `NAME ->` first on its line
    if start > 0 and text[start - 1] == ".":
        return "font-lock-variable-name-face"  # an attribute: `X.name`
    return None


def expected_faces(text, keywords):
    """Per character, the set of faces it may have (an empty set: none)."""
    want = [set() for _ in text]
    i = 0
    while i < len(text):
        if text.startswith("//", i) or text.startswith("/*", i):
            end = text.find("\n", i) if text[i + 1] == "/" else text.find("*/", i + 2) + 2
            end = len(text) if end < (1 if text[i + 1] == "/" else 2) else end
            for k in range(i, end):
                want[k] = COMMENT
            i = end
        elif text[i] == '"':
            end = i + 1
            while end < len(text) and text[end] != '"':
                end += 2 if text[end] == "\\" else 1
            for k in range(i, min(end + 1, len(text))):
                want[k] = {"font-lock-string-face"}
            i = end + 1
        elif re.match(r"[A-Za-z_]", text[i]) and (i == 0 or not re.match(r"\w", text[i - 1])):
            end = re.match(r"\w+", text[i:]).end() + i
            face = word_face(text, i, end, keywords)
            for k in range(i, end):
                want[k] = {face} if face else set()
            i = end
        else:
            i += 1
    return want


def parse(out):
    """faces.el's output: {file: (mode, [set of faces per character])}, and its other lines."""
    files, other, current = {}, {}, None
    for line in out.splitlines():
        kind, _, rest = line.partition(" ")
        if kind == "file":
            mode, _, path = rest.partition(" ")
            current = files[path] = (mode, [])
        elif kind == "face":
            start, end, faces = rest.split(" ")
            current[1].append((int(start), int(end), set(faces.split(","))))
        else:
            other[kind] = rest
    return files, other


def main():
    root = os.path.abspath(sys.argv[1])
    emacs = shutil.which("emacs")
    if not emacs:
        print("skipped: needs emacs (Debian: emacs-nox)")
        return 77
    files = sorted(glob.glob(os.path.join(root, "examples", "**", "*.mpg"), recursive=True) +
                   glob.glob(os.path.join(root, "stdlib", "*.mpg")))
    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "faces.txt")
        subprocess.run([emacs, "--batch", "-Q", "-l", os.path.join(here, "faces.el"),
                        os.path.join(root, "editors", "emacs", "mpg-mode.el"), out] + files,
                       check=True, timeout=240, env=dict(os.environ, HOME=tmp))
        shown, other = parse(open(out, encoding="utf-8").read())
    keywords = language_keywords(root)
    failures, checked = [], {}
    for path in files:
        mode, runs = shown[path]
        if mode != "mpg-mode":
            failures.append("%s opens in %s, not mpg-mode" % (path, mode))
        text = open(path, encoding="utf-8").read()
        got = [set() for _ in text]
        for start, end, faces in runs:
            for k in range(start, end):
                got[k] = faces
        bad = []
        for k, want in enumerate(expected_faces(text, keywords)):
            if text[k].isspace() and not want:
                continue  # a face on blanks between faced words is invisible
            if want:
                label = "font-lock-comment-face" if want == COMMENT else next(iter(want))
                checked[label] = checked.get(label, 0) + 1
            if (want and not got[k] <= want) or (want and not got[k]) or (not want and got[k]):
                line = text.count("\n", 0, k) + 1
                col = k - text.rfind("\n", 0, k)
                bad.append("%s:%d:%d %r: %s, expected %s" % (os.path.relpath(path, root), line, col,
                           text[k], sorted(got[k]) or "no face", sorted(want) or "no face"))
        failures += bad[:10]
    if other.get("eglot-loaded-before") != "nil" or other.get("eglot-loaded-after") != "nil":
        failures.append("loading mpg-mode.el loaded eglot: %s" % other)
    if other.get("eglot-entry") != '(mpg-mode "mpgc" "lsp")':
        failures.append("eglot-server-programs has %s for mpg-mode, not (mpg-mode \"mpgc\" \"lsp\") (%s eglot)"
                        % (other.get("eglot-entry"), other.get("eglot")))
    for face in ["font-lock-comment-face", "font-lock-string-face", "font-lock-preprocessor-face",
                 "font-lock-keyword-face", "font-lock-type-face", "font-lock-function-name-face",
                 "font-lock-variable-name-face"]:
        if not checked.get(face):
            failures.append("no character of the files should have %s: the test checks nothing" % face)
    print("\n".join(failures) or "emacs: %d files, faces as their text says (%s), eglot entry with %s eglot"
          % (len(files), ", ".join("%s %d" % (f.replace("font-lock-", "").replace("-face", ""), n)
                                  for f, n in sorted(checked.items())), other.get("eglot")))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
