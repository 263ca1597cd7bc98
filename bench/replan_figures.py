# SPDX-License-Identifier: Apache-2.0
# Issue 29, item 5, measured side by side: re-planning a tic-tac-toe run (far stone, left field)
# from its state 10%, 25%, ..., 90% into pick_far, and the assembly after its first board with the
# 7 targets left, with two mpgc binaries. A binary without --current restarts the sequence from
# the position (--start) as main does. Prints one table row per case and binary: the exit code,
# the velocity step at the join (rad/s, from the JointTrajectory's velocities: the re-plan's
# first point against the state), and that step over one 500 Hz tick (rad/s^2).
# Usage: /usr/bin/python3 bench/replan_figures.py MPGC_BEFORE MPGC_AFTER
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TTT = ROOT / "examples/tictactoe/tictactoe.mpg"
ASM = ROOT / "examples/assembly/assembly.mpg"
DT = 0.002  # 500 Hz


def text(v):
    return ",".join(f"{x:.10g}" for x in v)


def run(mpgc, grammar, args, out):
    cmd = [mpgc, "run", str(grammar), "--rate", "500", "--joint-trajectory", str(out)] + args
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def has_replan(mpgc):
    return "--current" in subprocess.run([mpgc, "run", "--help"], capture_output=True,
                                         text=True).stdout


def first_plan(mpgc, grammar, targets, tmp):
    out = tmp / "full.json"
    code, msg = run(mpgc, grammar, ["--start", "home"] + targets, out)
    assert code == 0, msg
    seq = msg.split("sequence: ", 1)[1].split("\n", 1)[0].split()
    return json.loads(out.read_text())["points"], seq


def seconds(p):
    return p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"]


def replan(mpgc, grammar, point, current, done, targets, tmp):
    """The re-plan from `point` (a JointTrajectory point) with the binary's flags, its exit code,
    the velocity step at the join and the message."""
    out = tmp / "replan.json"
    args = ["--start", text(point["positions"])] + targets
    if has_replan(mpgc):
        args += ["--start-velocity", text(point["velocities"]), "--current", current]
        if done:
            args += ["--done", ",".join(done)]
    code, msg = run(mpgc, grammar, args, out)
    if code != 0:
        return code, None, msg.strip().splitlines()[-1][:150]
    first = json.loads(out.read_text())["points"][0]
    step = max(abs(a - b) for a, b in zip(first["velocities"], point["velocities"]))
    jump = max(abs(a - b) for a, b in zip(first["positions"], point["positions"]))
    return code, step, f"jump {jump:.1e} rad; " + msg.strip().splitlines()[0][:100]


def main():
    before, after = sys.argv[1], sys.argv[2]
    lib = json.loads((ROOT / "examples/tictactoe/tictactoe.promp.json").read_text())
    T = next(p["duration"] for p in lib["primitives"] if p["name"] == "pick_far")
    ttt_targets = ["--target", "stone=pick_far", "--target", "field=place_left"]
    print("| case | binary | exit | velocity step (rad/s) | step / tick (rad/s²) | note |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        points, _ = first_plan(after, TTT, ttt_targets, tmp)
        for pct in (10, 25, 50, 75, 90):
            i = round(pct / 100 * T / DT)
            z0 = seconds(points[i]) / T
            for name, mpgc in (("before", before), ("after", after)):
                code, step, note = replan(mpgc, TTT, points[i], f"pick_far@{z0:.10g}", [],
                                          ttt_targets, tmp)
                s = "–" if step is None else f"{step:.2e}"
                a = "–" if step is None else f"{step / DT:.3g}"
                print(f"| tic-tac-toe, {pct}% into pick_far (z0 = {z0:.4f}) | {name} | {code} | "
                      f"{s} | {a} | {note} |")
        # The assembly after its first board: the state 30% into the next primitive after the
        # board's `home`, with the 7 targets the first board leaves.
        boards = [f"board=0.{a},0.31,-0.21,-1.60,0.11,1.92,0.49,0" for a in (57, 59, 61, 63)]
        screws = [f"screw={a},0.50,0.19,-1.30,-0.11,1.71,1.20,0"
                  for a in ("0.98", "0.995", "1.01", "1.025")]
        all_targets = [x for t in boards + screws for x in ("--target", t)]
        points, seq = first_plan(after, ASM, all_targets, tmp)
        alib = json.loads((ROOT / "examples/assembly/assembly.promp.json").read_text())
        dur = {p["name"]: p["duration"] for p in alib["primitives"]}
        k = seq.index("home") + 1  # the primitive after the first turn
        t0 = sum(dur[n] for n in seq[:k])
        i = round((t0 + 0.3 * dur[seq[k]]) / DT)
        z0 = (seconds(points[i]) - t0) / dur[seq[k]]
        first_key = "board" if seq[0] == "take_board" else "screw"
        left = (boards[1:] + screws) if first_key == "board" else (boards + screws[1:])
        left_targets = [x for t in left for x in ("--target", t)]
        for name, mpgc in (("before", before), ("after", after)):
            code, step, note = replan(mpgc, ASM, points[i], f"{seq[k]}@{z0:.10g}", seq[:k],
                                      left_targets, tmp)
            s = "–" if step is None else f"{step:.2e}"
            a = "–" if step is None else f"{step / DT:.3g}"
            print(f"| assembly after 1 {first_key} ({' '.join(seq[:k])}), 7 targets left, "
                  f"{seq[k]} at {z0:.2f} | {name} | {code} | {s} | {a} | {note} |")


if __name__ == "__main__":
    main()
