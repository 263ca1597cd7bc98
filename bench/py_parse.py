#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Benchmark of Python's bulk parse against `mpgc parse` on one file (bench/, issue 27 item 3):
# bench_grammar's throughput corpus (10,000 distinct assembly sequences of 20-80 terminals,
# deterministic) written 200,000 lines long (line i is distinct sequence i mod 10,000), then, in
# interleaved rounds, best wall and CPU time of each of: mpgc parse (text, --summary, --json) and
# mpg's Program.parse_many and Program.parse, each in a process of its own (the Python figures
# include the import and the compile; the call alone is printed too). Checks that Python's total
# ln p(D|G) is the CLI's.
# Usage: py_parse.py --mpgc MPGC --bench BENCH_GRAMMAR --pythonpath BUILD/python [--rounds N]
#        [--lines N] [--threads N]
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

PYTHON = "/usr/bin/python3"

CALL = r"""
import json, sys, time
t0, c0 = time.perf_counter(), time.process_time()
import mpg
program = mpg.compile(sys.argv[1])
t1, c1 = time.perf_counter(), time.process_time()
if sys.argv[3] == "parse_many":
    r = program.parse_many(sys.argv[2], threads=int(sys.argv[4]))
    total, n = r.total_log_likelihood, len(r.log_likelihood)  # the arrays are built here
    r.ok
else:
    r = program.parse(sys.argv[2], threads=int(sys.argv[4]))
    total, n = r["log_likelihood"], len(r["sequences"])
t2, c2 = time.perf_counter(), time.process_time()
print(json.dumps({"call_wall": t2 - t1, "call_cpu": c2 - c1, "total": total, "n": n}))
"""


def run(cmd, env=None):
    """Runs cmd; returns (wall seconds, CPU seconds of the child, stdout bytes)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
    out = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{cmd}: exit {os.waitstatus_to_exitcode(status)}")
    return wall, usage.ru_utime + usage.ru_stime, out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--mpgc", required=True)
    ap.add_argument("--bench", required=True, help="bench_grammar")
    ap.add_argument("--pythonpath", required=True, help="the folder holding the mpg package")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--lines", type=int, default=200_000)
    ap.add_argument("--threads", type=int, default=0, help="-j of mpgc, threads= of Python")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="py_parse.")
    subprocess.run([a.bench, "--write-corpus", tmp, "10000"], check=True,
                   stdout=subprocess.DEVNULL)
    grammar = os.path.join(tmp, "assembly_right.mpg")
    with open(os.path.join(tmp, "demos.txt")) as f:
        distinct = [line for line in f if line.strip() and not line.startswith("#")]
    demos = os.path.join(tmp, "many.txt")
    with open(demos, "w") as f:
        f.writelines(distinct[i % len(distinct)] for i in range(a.lines))
    env = dict(os.environ, PYTHONPATH=a.pythonpath)
    j = [f"-j{a.threads}"] if a.threads else []
    cases = {
        "mpgc parse (text)": lambda: run([a.mpgc, "parse", grammar, "--demos", demos] + j),
        "mpgc parse --summary": lambda: run([a.mpgc, "parse", grammar, "--demos", demos,
                                             "--summary"] + j),
        "mpgc parse --json": lambda: run([a.mpgc, "parse", grammar, "--demos", demos,
                                          "--json"] + j),
        "Python parse_many": lambda: run([PYTHON, "-c", CALL, grammar, demos, "parse_many",
                                          str(a.threads)], env),
        "Python parse (dicts)": lambda: run([PYTHON, "-c", CALL, grammar, demos, "parse",
                                             str(a.threads)], env),
    }
    print(f"{a.lines:,} demonstrations ({len(distinct):,} distinct), {a.rounds} rounds, "
          f"threads {a.threads or 'all'}; load before: {os.getloadavg()}")
    best, calls, totals = {}, {}, {}
    for _ in range(a.rounds):
        for name, case in cases.items():
            wall, cpu, out = case()
            w, c = best.get(name, (1e9, 1e9))
            best[name] = (min(w, wall), min(c, cpu))
            if name.startswith("Python"):
                r = json.loads(out)
                cw, cc = calls.get(name, (1e9, 1e9))
                calls[name] = (min(cw, r["call_wall"]), min(cc, r["call_cpu"]))
                totals[name] = r["total"]
                assert r["n"] == a.lines, r
            elif name.endswith("--json"):
                totals[name] = json.loads(out)["log_likelihood"]
    print(f"load after: {os.getloadavg()}")
    print(f"{'':24} {'wall s':>8} {'CPU s':>8} {'call wall s':>12} {'call CPU s':>11}")
    for name, (wall, cpu) in best.items():
        cw, cc = calls.get(name, (float("nan"), float("nan")))
        print(f"{name:24} {wall:8.3f} {cpu:8.3f} {cw:12.3f} {cc:11.3f}")
    cli = best["mpgc parse (text)"]
    for name in ("Python parse_many", "Python parse (dicts)"):
        print(f"{name} / mpgc parse (text): wall {best[name][0] / cli[0]:.2f}x, "
              f"CPU {best[name][1] / cli[1]:.2f}x")
    same = totals["Python parse_many"] == totals["mpgc parse --json"] == \
        totals["Python parse (dicts)"]
    print(f"ln p(D|G): {totals['mpgc parse --json']!r} (mpgc --json), Python "
          f"{'identical' if same else 'DIFFERS: ' + repr(totals)}")


if __name__ == "__main__":
    main()
