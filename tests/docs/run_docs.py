#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Doc tests: runs the commands that README.md and docs/*.md show and compares their output.

Every fenced block of a page must carry an info string:
  console  a transcript: `$ COMMAND` lines (a trailing `\\` continues a command on the next line),
           each followed by its expected output (stdout and stderr as one pipe sees them);
  mpg      a complete .mpg file, checked with `mpgc check` (or marked as a fragment);
  anything else (text, json, cpp, csv, ebnf, ...) is shown, not run.
An HTML comment on the line before the fence changes what happens to the block (docs/README.md):
  <!-- doc-test: exit=3; tolerance=0.01; output-not-checked: REASON; not-run: REASON;
       fragment; file=PATH; excerpt-of=PATH; synopsis -->
In an expected output, a line `…` matches any number of lines and `…` inside a line any text.
API tables are checked too: in a row `| `x.hpp` | … |` every `name` must occur in x.hpp or x.cpp;
and in a row `| `mpgc SUB …` | … |` every flag must occur in `mpgc SUB --help`.

The commands of one page run in order, in one bash session (variables and `cd` carry over),
from a scratch copy of the repository whose build/ holds the built binaries (also on PATH).
With --update the expected outputs (and exit markers) are rewritten in place; lines that still
match are kept as written, so elisions and tolerated numbers survive (scripts/refresh-docs.sh).

Usage: run_docs.py --source DIR --build DIR --bin PATH [--bin PATH]... [--update] PAGE...
"""
import argparse
import dataclasses
import difflib
import functools
import os
import re
import secrets
import shutil
import subprocess
import sys
import tempfile
import time

ELISION = "\u2026"  # …
MARKER_RE = re.compile(r"^\s*<!--\s*doc-test:(.*?)-->\s*$")
FENCE_RE = re.compile(r"^( *)(`{3,}|~{3,})\s*([^`\s]*)[^`]*$")
NUMBER_RE = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")
KNOWN_MARKERS = {"exit", "tolerance", "output-not-checked", "not-run", "fragment", "file",
                 "excerpt-of", "synopsis"}
NEEDS_REASON = {"not-run", "output-not-checked"}
PAGE_TIMEOUT_S = 300


@dataclasses.dataclass
class Block:
    """One fenced block: fence line index, content lines (indent removed), marker items."""
    page: str
    fence: int               # 0-based index of the opening fence in the page's lines
    indent: int              # spaces before the fence; removed from every content line
    info: str
    lines: list
    markers: dict
    marker_line: int = -1    # index of the marker comment, -1 if none

    @property
    def lineno(self):
        return self.fence + 1


@dataclasses.dataclass
class Command:
    """A `$ COMMAND` of a console block with the block lines [out_begin, out_end) it expects."""
    block: Block
    text: str
    lineno: int
    out_begin: int
    out_end: int

    @property
    def expected(self):
        return self.block.lines[self.out_begin:self.out_end]


class DocError(Exception):
    """A page that cannot be tested as written (unlabelled block, unknown marker, ...)."""


def parse_markers(text, where):
    markers = {}
    for item in filter(None, (s.strip() for s in text.split(";"))):
        m = re.match(r"^([a-z-]+)\s*(?:[=:]\s*(.*))?$", item, re.S)
        if not m or m.group(1) not in KNOWN_MARKERS:
            raise DocError(f"{where}: unknown doc-test marker '{item}' (see docs/README.md)")
        key, value = m.group(1), (m.group(2) or "").strip()
        if key in NEEDS_REASON and not value:
            raise DocError(f"{where}: '{key}' needs a reason: '{key}: WHY'")
        markers[key] = value
    return markers


def parse_blocks(page, lines):
    """Every fenced block of a page, in order."""
    blocks, i = [], 0
    while i < len(lines):
        m = FENCE_RE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, info = len(m.group(1)), m.group(2), m.group(3).lower()
        close = re.compile(r"^ *" + re.escape(fence[0]) + "{" + str(len(fence)) + r",}\s*$")
        j = i + 1
        while j < len(lines) and not close.match(lines[j]):
            j += 1
        if j == len(lines):
            raise DocError(f"{page}:{i + 1}: unclosed fenced block")
        body = [ln[indent:] if ln[:indent].strip() == "" else ln.lstrip() for ln in lines[i + 1:j]]
        marker_line, markers = -1, {}
        if i > 0 and MARKER_RE.match(lines[i - 1]):
            marker_line = i - 1
            markers = parse_markers(MARKER_RE.match(lines[i - 1]).group(1), f"{page}:{i}")
        blocks.append(Block(page, i, indent, info, body, markers, marker_line))
        i = j + 1
    return blocks


def console_commands(block):
    """Splits a console transcript into commands and their expected outputs."""
    commands, k, lines = [], 0, block.lines
    if lines and not lines[0].startswith("$ "):
        raise DocError(f"{block.page}:{block.lineno + 1}: a console block starts with '$ COMMAND'")
    while k < len(lines):
        first = k
        parts = [lines[k][2:]]
        while parts[-1].endswith("\\") and k + 1 < len(lines):
            k += 1
            parts.append(lines[k])
        k += 1
        out_begin = k
        while k < len(lines) and not lines[k].startswith("$ "):
            k += 1
        commands.append(Command(block, "\n".join(parts), block.lineno + 1 + first, out_begin, k))
    return commands


def classify(block):
    """'console', 'mpg' or 'shown'; rejects blocks whose kind is left unsaid."""
    where = f"{block.page}:{block.lineno}"
    if not block.info:
        raise DocError(f"{where}: fenced block without an info string: say console (run), mpg "
                       "(checked) or what it shows (text, json, cpp, ...)")
    if block.info in ("sh", "bash", "shell", "shell-session"):
        raise DocError(f"{where}: write commands as a console transcript ('$ COMMAND', then the "
                       "output), or mark the block 'not-run: WHY'")
    if block.info == "console":
        return "console"
    if block.info == "mpg":
        return "mpg"
    if block.info in ("markdown", "md"):
        return "shown"  # markup of a page, e.g. how to write a marked block
    looks_like_command = any(re.match(r"^\s*(\$ |mpgc |bash |build/)", ln) for ln in block.lines)
    if looks_like_command and not ({"synopsis", "not-run"} & block.markers.keys()):
        raise DocError(f"{where}: this '{block.info}' block shows a command line: make it a "
                       "console transcript, or mark it 'synopsis' (flags checked against "
                       "--help) or 'not-run: WHY'")
    return "shown"


# ---------------------------------------------------------------------------------------------
# Matching expected output against actual output.

@functools.lru_cache(maxsize=None)
def line_pattern(expected, tolerance):
    """(regex, expected numbers) for one expected line; numbers become groups under tolerance."""
    pieces, numbers = [], []
    for k, literal in enumerate(expected.split(ELISION)):
        if k:
            pieces.append(".*")
        if tolerance is None:
            pieces.append(re.escape(literal))
            continue
        last = 0
        for m in NUMBER_RE.finditer(literal):
            pieces.append(re.escape(literal[last:m.start()]))
            pieces.append(r"([-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)")
            numbers.append(float(m.group(0)))
            last = m.end()
        pieces.append(re.escape(literal[last:]))
    return re.compile("".join(pieces), re.S), numbers


def parse_tolerance(text):
    """'0.01' (absolute) or '1%' (relative) -> (absolute, relative); None without a marker."""
    if text is None:
        return None
    try:
        if text.endswith("%"):
            return (0.0, float(text[:-1]) / 100.0)
        return (float(text), 0.0)
    except ValueError:
        raise DocError(f"tolerance '{text}' is not a number or a percentage") from None


def line_matches(expected, actual, tolerance):
    expected, actual = expected.rstrip(), actual.rstrip()
    if ELISION not in expected and tolerance is None:
        return expected == actual
    regex, numbers = line_pattern(expected, tolerance)
    m = regex.fullmatch(actual)
    if not m:
        return False
    for want, got in zip(numbers, m.groups()):
        absolute, relative = tolerance
        if abs(float(got) - want) > absolute + relative * abs(want):
            return False
    return True


def align(expected, actual, tolerance):
    """Aligns expected lines with actual ones by least edits, a `…` line absorbing any run.

    Returns (edits, merged): edits == 0 when the output matches; merged is the expected text with
    every unmatched line replaced by the actual one (what --update writes back)."""
    m, n = len(expected), len(actual)
    elide = [e.strip() == ELISION for e in expected]
    inf = m + n + 1
    cost = [[inf] * (n + 1) for _ in range(m + 1)]
    cost[m][n] = 0
    for j in range(n - 1, -1, -1):
        cost[m][j] = cost[m][j + 1] + 1
    for i in range(m - 1, -1, -1):
        for j in range(n, -1, -1):
            if elide[i]:
                cost[i][j] = min(cost[i + 1][j], cost[i][j + 1] if j < n else inf)
                continue
            best = cost[i + 1][j] + 1
            if j < n:
                same = line_matches(expected[i], actual[j], tolerance)
                best = min(best, cost[i + 1][j + 1] + (0 if same else 1), cost[i][j + 1] + 1)
            cost[i][j] = best
    merged, i, j = [], 0, 0
    while i < m or j < n:
        if i < m and elide[i]:
            if j < n and cost[i][j] != cost[i + 1][j]:  # lazily: stop as soon as that costs no more
                j += 1
                continue
            merged.append(expected[i])
            i += 1
        elif i < m and j < n and line_matches(expected[i], actual[j], tolerance) \
                and cost[i][j] == cost[i + 1][j + 1]:
            merged.append(expected[i])
            i, j = i + 1, j + 1
        elif i < m and j < n and cost[i][j] == cost[i + 1][j + 1] + 1:
            merged.append(actual[j])
            i, j = i + 1, j + 1
        elif j < n and cost[i][j] == cost[i][j + 1] + 1:
            merged.append(actual[j])
            j += 1
        else:
            i += 1
    return cost[0][0], merged


# ---------------------------------------------------------------------------------------------
# What a page asks to run.

@dataclasses.dataclass
class Unit:
    """One thing to run in the page's session: a console command, an .mpg check, a --help."""
    block: Block
    text: str                      # bash source
    lineno: int
    command: Command = None        # the console command whose output is compared, if any
    exit: int = 0
    checked: bool = True
    verify: object = None          # callable(output lines) -> problems, instead of comparing
    label: str = None              # how reports name it (default: the command's first line)

    @property
    def name(self):
        return self.label or self.text.splitlines()[0]

    @property
    def expected(self):
        return self.command.expected if self.command else []


def quote(path):
    return "'" + path.replace("'", "'\\''") + "'"


def mpg_unit(block, repo, blocks_dir):
    """Writes the block to a file, checks it with `mpgc check` (no diagnostics, exit 0) and
    requires it in canonical form (`mpgc fmt --check`: what a page shows, a reader copies). In
    .doc-test/ it is checked with --no-library: the `library` a shown grammar names lives beside
    the original; a block with a `file` marker is checked where it says, with its library."""
    stem = re.sub(r"\W", "_", block.page) + f"_{block.lineno}.mpg"
    with open(os.path.join(blocks_dir, stem), "w", encoding="utf-8") as f:
        f.write("\n".join(block.lines) + "\n")
    target = block.markers.get("file") or os.path.join(".doc-test", stem)
    text = (f"(cd {quote(repo)} && mkdir -p {quote(os.path.dirname(target) or '.')} && "
            f"cp {quote(os.path.join(blocks_dir, stem))} {quote(target)} && "
            f"mpgc check {'' if block.markers.get('file') else '--no-library '}{quote(target)} && "
            f"mpgc fmt --check {quote(target)})")
    return Unit(block, text, block.lineno, label=f"mpgc check {target}")


def synopsis_units(block):
    """For each `mpgc SUBCOMMAND …` usage line: every flag it shows must be in SUBCOMMAND --help."""
    groups = []
    for ln in block.lines:
        if ln.strip().startswith("mpgc "):
            groups.append([ln.strip()])
        elif groups:
            groups[-1].append(ln.strip())
    return help_units(block, groups)


COMMAND_ROW_RE = re.compile(r"^(?:\|\s*|#+\s+)`(mpgc [^`]*)`\s*(?:\||$)")


def table_synopsis_units(page, lines):
    """A table row whose first cell, or a heading that is, `` `mpgc SUBCOMMAND …` `` is a usage
    line as well."""
    units = []
    for k, line in enumerate(lines):
        m = COMMAND_ROW_RE.match(line)
        if m:
            row = Block(page, k, 0, "table", [line], {})
            units += help_units(row, [[m.group(1).replace("\\|", "|")]])
    return units


def help_units(block, groups):
    """One `mpgc SUBCOMMAND --help` unit per usage (a list of lines), verifying its flags."""
    units = []
    for group in groups:
        usage = " ".join(group)
        words = []
        for token in usage.split()[1:]:
            if not re.fullmatch(r"[a-z]+", token):
                break
            words.append(token)
        flags = sorted(set(re.findall(r"(?<![\w-])(--?[A-Za-z][\w-]*)", usage)))

        def verify(lines, flags=flags, words=words):
            text = "\n".join(lines)
            return [f"'{f}' is not in `mpgc {' '.join(words)} --help`" for f in flags
                    if not re.search(r"(?<![\w-])" + re.escape(f) + r"(?![\w-])", text)]
        units.append(Unit(block, "mpgc " + " ".join(words) + " --help", block.lineno,
                          verify=verify))
    return units


def excerpt_problems(block, source):
    """An `excerpt-of=PATH` block must appear in PATH as one run of lines (`…` lines elide)."""
    path = os.path.join(source, block.markers["excerpt-of"])
    try:
        with open(path, encoding="utf-8") as f:
            original = f.read().splitlines()
    except OSError as e:
        return [f"excerpt-of: cannot read {block.markers['excerpt-of']}: {e.strerror}"]
    edits, merged = align([ELISION] + block.lines + [ELISION], original, None)
    if edits == 0:
        return []
    diff = difflib.unified_diff(block.lines, merged[1:-1], "documented",
                                block.markers["excerpt-of"], lineterm="", n=1)
    return [f"not an excerpt of {block.markers['excerpt-of']}:\n" + "\n".join(diff)]


HEADER_ROW_RE = re.compile(r"^\|\s*`([\w/.-]+\.hpp)`\s*\|(.*)\|\s*$")


def api_table_problems(lines, source):
    """In a table row `| `dir/x.hpp` | … `name` … |`, every name must occur in x.hpp or x.cpp."""
    problems = []
    for k, line in enumerate(lines):
        m = HEADER_ROW_RE.match(line)
        if not m or not os.path.exists(os.path.join(source, m.group(1))):
            continue
        text = ""
        for path in (m.group(1), m.group(1)[:-4] + ".cpp"):
            if os.path.exists(os.path.join(source, path)):
                with open(os.path.join(source, path), encoding="utf-8") as f:
                    text += f.read()
        for span in re.findall(r"`([^`]+)`", m.group(2)):
            name = re.match(r"[A-Za-z_][\w:]*", span)
            if name and not re.search(r"\b" + re.escape(name.group(0).split("::")[-1]) + r"\b",
                                      text):
                problems.append((k + 1, f"`{name.group(0)}` is not in {m.group(1)}"))
    return problems


def page_units(blocks, source, repo, blocks_dir):
    """The units to run, in page order, and the static problems (excerpts) found on the way."""
    units, problems, skipped = [], [], []
    for block in blocks:
        kind = classify(block)
        if "excerpt-of" in block.markers:
            problems += [(block.lineno, p) for p in excerpt_problems(block, source)]
        if "not-run" in block.markers:
            skipped.append(block)
            continue
        if kind == "console":
            code = block.markers.get("exit", "0")
            if not code.isdigit():
                raise DocError(f"{block.page}:{block.lineno}: exit={code} is not a status")
            commands = console_commands(block)
            for k, cmd in enumerate(commands):  # exit=N is the last command's; the others succeed
                units.append(Unit(block, cmd.text, cmd.lineno, cmd,
                                  int(code) if k == len(commands) - 1 else 0,
                                  "output-not-checked" not in block.markers))
        elif kind == "mpg" and "fragment" not in block.markers:
            units.append(mpg_unit(block, repo, blocks_dir))
        if "synopsis" in block.markers:
            units += synopsis_units(block)
    return units, problems, skipped


# ---------------------------------------------------------------------------------------------
# Running a page.

def make_scratch(source, build, bins, root):
    """A copy of the repository without build trees or .git; build/ holds links to `bins`."""
    source = os.path.abspath(source)

    def ignore(directory, names):
        if os.path.abspath(directory) != source:
            return []
        return [n for n in names if n.startswith(("build", ".git", ".cache"))
                or os.path.exists(os.path.join(directory, n, "CMakeCache.txt"))]

    repo = os.path.join(root, "repo")
    shutil.copytree(source, repo, ignore=ignore, symlinks=True)
    os.makedirs(os.path.join(repo, "build"), exist_ok=True)
    path_dirs = []
    for binary in bins:
        rel = os.path.relpath(os.path.abspath(binary), os.path.abspath(build))
        if rel.startswith(".."):
            rel = os.path.join("bin", os.path.basename(binary))
        link = os.path.join(repo, "build", rel)
        os.makedirs(os.path.dirname(link), exist_ok=True)
        os.symlink(os.path.abspath(binary), link)
        if os.path.dirname(link) not in path_dirs:
            path_dirs.append(os.path.dirname(link))
    return repo, path_dirs


def run_session(units, repo, path_dirs, timeout):
    """Runs every unit in one bash session.

    Returns [(output lines, status, seconds) or None per unit]; None for a unit that did not
    finish before the timeout."""
    nonce = "doc-test-" + secrets.token_hex(8)
    script = ["set +e", f"printf '%s start %s\\n' {nonce} \"$EPOCHREALTIME\""]
    for k, unit in enumerate(units):
        script += ["{", unit.text, "} </dev/null 2>&1",
                   f"printf '\\n%s %d %d %s\\n' {nonce} {k} \"$?\" \"$EPOCHREALTIME\""]
    env = dict(os.environ, PATH=os.pathsep.join(path_dirs + [os.environ.get("PATH", "")]),
               LC_ALL="C.UTF-8", TZ="UTC")
    try:
        raw = subprocess.run(["bash", "--noprofile", "--norc", "-c", "\n".join(script)],
                             cwd=repo, env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, timeout=timeout).stdout
    except subprocess.TimeoutExpired as e:
        raw = e.stdout or b""
    text = raw.decode("utf-8", errors="replace")
    start = re.match(nonce + r" start ([\d.]+)\n", text)
    if not start:
        return [None] * len(units)
    results, pos, clock = [None] * len(units), start.end(), float(start.group(1))
    for m in re.finditer("\n" + nonce + r" (\d+) (\d+) ([\d.]+)\n", text):
        lines = text[pos:m.start()].split("\n")
        if lines[-1] == "":
            lines.pop()
        results[int(m.group(1))] = (lines, int(m.group(2)), float(m.group(3)) - clock)
        pos, clock = m.end(), float(m.group(3))
    return results


def judge(unit, result, tolerance):
    """(problems, merged expected lines or None) for one unit's result."""
    if result is None:
        return ["did not finish (page timeout)"], None
    lines, status, _ = result
    problems = []
    if status != unit.exit:
        hint = unit.command and not unit.exit
        problems.append(f"exit status {status}, expected {unit.exit}"
                        + (" (mark the block exit=N if that is intended)" if hint else ""))
    if unit.verify:
        return problems + unit.verify(lines), None
    if not unit.checked:
        return problems, None
    edits, merged = align(unit.expected, lines, tolerance)
    if edits:
        diff = difflib.unified_diff(unit.expected, merged, "documented", "actual",
                                    lineterm="", n=2)
        problems.append("output differs:\n" + "\n".join(list(diff)[2:]))
    return problems, merged


# ---------------------------------------------------------------------------------------------
# Rewriting a page (--update).

def marker_text(markers):
    items = []
    for key, value in markers.items():
        if not value:
            items.append(key)
        else:
            items.append(f"{key}: {value}" if key in NEEDS_REASON else f"{key}={value}")
    return "<!-- doc-test: " + "; ".join(items) + " -->"


def page_edits(units, results, tolerance_of):
    """Line replacements [(first, end, new lines)] in page coordinates, and unfixable problems."""
    edits, unfixable, last_status = [], [], {}
    for k, (unit, result) in enumerate(zip(units, results)):
        if result is None:
            unfixable.append((unit.lineno, "did not finish (page timeout)"))
            continue
        if unit.command is None:
            problems, _ = judge(unit, result, None)
            unfixable += [(unit.lineno, p) for p in problems]
            continue
        if k + 1 < len(units) and units[k + 1].block is unit.block:
            if result[1] != 0:
                unfixable.append((unit.lineno, f"exit status {result[1]}: only the last command "
                                               "of a block may fail (split the block)"))
        else:
            last_status[id(unit.block)] = (unit.block, result[1])
        if not unit.checked:
            continue
        _, merged = align(unit.expected, result[0], tolerance_of(unit.block))
        for line in merged:
            if line.startswith("$ ") or FENCE_RE.match(line):
                unfixable.append((unit.lineno, f"output line {line!r} would read as markup"))
                break
        else:
            base = unit.block.fence + 1
            pad = " " * unit.block.indent
            new = [pad + ln.rstrip() if ln.strip() else "" for ln in merged]
            edits.append((base + unit.command.out_begin, base + unit.command.out_end, new))
    for block, status in last_status.values():
        if status == int(block.markers.get("exit", "0")):
            continue
        markers = dict(block.markers)
        markers.pop("exit", None)
        if status != 0:
            markers["exit"] = str(status)
        pad = " " * block.indent
        line = [pad + marker_text(markers)] if markers else []
        if block.marker_line >= 0:
            edits.append((block.marker_line, block.marker_line + 1, line))
        else:
            edits.append((block.fence, block.fence, line))
    return edits, unfixable


def apply_edits(path, lines, edits):
    for first, end, new in sorted(edits, key=lambda e: (e[0], e[1]), reverse=True):
        lines[first:end] = new
    tmp = path + ".tmp" + str(os.getpid())
    with open(tmp, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)


# ---------------------------------------------------------------------------------------------

def tolerance_of(block):
    return parse_tolerance(block.markers.get("tolerance"))


def test_page(page, args):
    """Runs one page; returns (ok, report lines)."""
    path = os.path.join(args.source, page)
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="mpg-doc-test-") as root:
        try:
            blocks = parse_blocks(page, lines)
            repo, path_dirs = make_scratch(args.source, args.build, args.bin, root)
            blocks_dir = os.path.join(root, "blocks")
            os.makedirs(blocks_dir)
            units, static, skipped = page_units(blocks, args.source, repo, blocks_dir)
            units += table_synopsis_units(page, lines)
            static += api_table_problems(lines, args.source)
            for block in blocks:
                tolerance_of(block)
        except DocError as e:
            return False, [f"FAIL {e}"]
        results = run_session(units, repo, path_dirs, args.timeout)
    report = [f"{page}:{line}: {p}" for line, p in static]
    if args.update:
        edits, unfixable = page_edits(units, results, tolerance_of)
        report += [f"{page}:{line}: cannot refresh: {p}" for line, p in unfixable]
        if edits:
            apply_edits(path, lines, edits)
        ok = not report
    else:
        for unit, result in zip(units, results):
            problems, _ = judge(unit, result, tolerance_of(unit.block))
            report += [f"{page}:{unit.lineno}: `{unit.name}`: {p}"
                       for p in problems]
        ok = not report
    seconds = time.monotonic() - started
    timed = [(r[2], u) for u, r in zip(units, results) if r]
    if timed:
        slowest, unit = max(timed, key=lambda t: t[0])
        report.append(f"slowest: {page}:{unit.lineno} `{unit.name}` {slowest:.1f} s")
    counts = (f"{sum(u.command is not None for u in units)} commands, "
              f"{sum(u.command is None for u in units)} checks, {len(skipped)} blocks not run")
    verdict = ("refreshed" if args.update else "PASS") if ok else "FAIL"
    report.append(f"{verdict} {page}: {counts}, {seconds:.1f} s")
    return ok, report


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--source", required=True, help="the repository (docs are read here)")
    parser.add_argument("--build", required=True, help="the build tree the binaries come from")
    parser.add_argument("--bin", action="append", default=[], help="a built binary to link")
    parser.add_argument("--update", action="store_true", help="rewrite the expected outputs")
    parser.add_argument("--timeout", type=float, default=PAGE_TIMEOUT_S, help="per page, s")
    parser.add_argument("pages", nargs="+", help="pages relative to --source")
    args = parser.parse_args()
    if not any(os.path.basename(b) == "mpgc" for b in args.bin):
        parser.error("--bin must name the built mpgc")
    all_ok = True
    for page in args.pages:
        ok, report = test_page(page, args)
        all_ok &= ok
        print("\n".join(report), flush=True)
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
