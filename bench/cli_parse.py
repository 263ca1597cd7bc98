#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Benchmark of `mpgc parse` end to end against the library (bench/, issue 12 item 3): writes
# bench_grammar's throughput corpus (10,000 distinct assembly sequences of 20-80 terminals) as
# files, then times two mpgc binaries side by side in interleaved rounds (best wall time and
# peak RSS of each), checks that they print the same bytes (7 modes), and prints the library's own
# single-thread throughput on the same files (bench_grammar --grammar --demos, best of a run in
# every round).
# Usage: cli_parse.py --before OLD_MPGC --after NEW_MPGC --bench BENCH_GRAMMAR [--rounds N]
import argparse
import hashlib
import os
import re
import subprocess
import sys
import tempfile
import time


def run(cmd, stdout):
    """Runs cmd, returns (wall seconds, CPU seconds, peak RSS in MiB, exit status)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=stdout, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, proc.returncode


def library_throughput(bench, grammar, demos):
    """The library's single-thread seq/s on the files (bench_grammar --grammar --demos)."""
    lib = subprocess.run([bench, "--grammar", grammar, "--demos", demos], capture_output=True,
                         text=True, check=True).stdout
    return float(re.search(r"1 thread\s+([0-9.]+) seq/s", lib).group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", required=True)
    ap.add_argument("--bench", required=True, help="bench_grammar")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--distinct", type=int, default=10000)
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="cli_parse.")
    subprocess.run([a.bench, "--write-corpus", tmp, str(a.distinct)], check=True,
                   stdout=subprocess.DEVNULL)
    grammar, demos = os.path.join(tmp, "assembly_right.mpg"), os.path.join(tmp, "demos.txt")
    print("load before:", os.getloadavg())
    modes = {"--summary -j1": ["--summary", "-j1"], "text -j1": ["-j1"],
             "--json -j1": ["--json", "-j1"], "--summary -j2": ["--summary", "-j2"],
             "--summary (no -j)": ["--summary"],
             "--tree -j1": ["--tree", "-j1"], "--tree --json -j1": ["--tree", "--json", "-j1"]}
    best = {}
    library = 0.0
    for _ in range(a.rounds):
        # The library's single-thread throughput in every round too: its best under the same load.
        library = max(library, library_throughput(a.bench, grammar, demos))
        for name, flags in modes.items():
            for label, binary in (("before", a.before), ("after", a.after)):
                with open(os.devnull, "wb") as null:
                    wall, cpu, rss, code = run([binary, "parse", grammar, "--demos", demos] + flags, null)
                if code != 0:
                    sys.exit(f"{label} {name}: exit {code}")
                w, c, r = best.get((name, label), (1e9, 1e9, 0))
                best[(name, label)] = (min(w, wall), min(c, cpu), max(r, rss))
    # The same bytes from both binaries, in every mode (after the timings, so that the
    # outputs held here do not count in the peak RSS of the timed children).
    for name, flags in modes.items():
        digests = []
        for binary in (a.before, a.after):
            out = subprocess.run([binary, "parse", grammar, "--demos", demos] + flags,
                                 capture_output=True, check=True).stdout
            digests.append((len(out), hashlib.sha256(out).hexdigest()))
            del out
        same = "identical" if digests[0] == digests[1] else "DIFFER"
        print(f"{name}: {digests[1][0]} bytes, before and after {same}")
    print("load after:", os.getloadavg())
    print(f"library (bench_grammar, same files, 1 thread, best of {a.rounds} rounds): "
          f"{library:,.0f} seq/s")
    print("seq/s from the best wall time of each; in brackets the best wall and CPU times "
          "(user + system) and the peak RSS")
    print("| mpgc parse | before | after | after / library |")
    print("|---|---|---|---|")
    for name in modes:
        cells = []
        for label in ("before", "after"):
            wall, cpu, rss = best[(name, label)]
            cells.append(f"{a.distinct / wall:,.0f} seq/s ({1e3 * wall:.0f} ms, "
                         f"CPU {1e3 * cpu:.0f} ms, {rss:.0f} MiB)")
        ratio = (a.distinct / best[(name, "after")][0]) / library
        print(f"| {name} | {cells[0]} | {cells[1]} | {100 * ratio:.0f}% |")
    text, js = best[("text -j1", "after")][0], best[("--json -j1", "after")][0]
    print(f"--json / text wall time (after): {js / text:.2f}x")


if __name__ == "__main__":
    main()
