#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CLI tests of `mpgc segment` (tests/cli/, issue 28): bad recordings (ragged rows, NaN, time that
# does not increase, a recording shorter than any primitive, a bad names file) exit 1 with a
# position and write nothing; the outputs feed `mpgc induce`, whose grammar passes `mpgc check` and `mpgc run`;
# the trajectories `mpgc run` writes segment back into their own primitives.
# Usage: segment_cli.sh MPGC REPO_ROOT
set -u
MPGC=$1
ROOT=$2
. "$(dirname "$0")/common.sh"
REC=("$ROOT"/examples/tictactoe/recordings/turn_*.csv)

# --- bad input: exit 1, a positioned message, no output folder ---------------------------------
bad() {  # bad NAME EXPECTED-STDERR-SUBSTRING: the file $T/NAME.csv beside good recordings
  expect_exit 1 "$MPGC" segment "${REC[@]}" "$T/$1.csv" -o "$T/out_$1"
  grep -qF -- "$2" "$T/err" || fail "$1: stderr lacks '$2': $(cat "$T/err")"
  [ -e "$T/out_$1" ] && fail "$1: a failed segment wrote $T/out_$1"
}
head -5 "${REC[0]}" >"$T/ragged.csv"; echo "0.3,1,2" >>"$T/ragged.csv"
bad ragged "ragged.csv:6:8: ragged row: 3 fields, the header has 9"
{ head -3 "${REC[0]}"; echo "0.1,nan,0,0,0,0,0,0,0"; } >"$T/nan.csv"
bad nan "nan.csv:4:5: 'nan' is not a finite number"
{ head -4 "${REC[0]}"; echo "0.01,0,0,0,0,0,0,0,0"; } >"$T/backwards.csv"
bad backwards "backwards.csv:5:1: time 0.01 does not increase"
head -4 "${REC[0]}" >"$T/short.csv"
bad short "short.csv:4:1: the recording lasts 0.079412 s (3 samples), shorter than the shortest primitive"
expect_exit 1 "$MPGC" segment "${REC[@]}" -o "$T/out_names" --names "$T/missing.json"
[ -e "$T/out_names" ] && fail "a missing names file wrote the output folder"
printf '{\n  "grasp": {"recording": "turn_01.csv", "t0": 1},\n}\n' >"$T/names.json"
expect_exit 1 "$MPGC" segment "${REC[@]}" -o "$T/out_names" --names "$T/names.json"
grep -qF "names.json:3:1: invalid JSON" "$T/err" || fail "bad names JSON: $(cat "$T/err")"
[ -e "$T/out_names" ] && fail "a bad names file wrote the output folder"
printf '{"grasp": {"recording": "turn_01.csv", "t0": 2, "t1": 1}}\n' >"$T/names.json"
expect_exit 1 "$MPGC" segment "${REC[@]}" -o "$T/out_names" --names "$T/names.json"
grep -qF "names.json:1:2: 'grasp': need t0 < t1, got 2 and 1" "$T/err" ||
  fail "bad names times: $(cat "$T/err")"
[ -e "$T/out_names" ] && fail "a bad names file wrote the output folder"
expect_exit 2 "$MPGC" segment "${REC[@]}"
expect_exit 1 "$MPGC" segment "${REC[@]}" -o -

# --- the joint: segment, induce, check, run ----------------------------------------------------
expect_exit 0 "$MPGC" segment "${REC[@]}" -o "$T/seg" --seed 3
for f in library.promp.json demos.txt segmentation.json; do
  [ -s "$T/seg/$f" ] || fail "segment did not write $f"
done
[ "$(wc -l <"$T/seg/demos.txt")" = "${#REC[@]}" ] || fail "demos.txt has not one line per recording"
n_seg=$(ls "$T/seg/segments" | wc -l)
n_words=$(wc -w <"$T/seg/demos.txt")
[ "$n_seg" = "$n_words" ] || fail "$n_seg segment files for $n_words words in demos.txt"
# The segments are what `mpgc promp learn` reads: learning them gives the same primitives.
expect_exit 0 "$MPGC" promp learn "$T/seg/segments" -o "$T/relearned.json"
"$MPGC" promp show "$T/seg/library.promp.json" | tail -n +2 | grep -v "^$" | awk '{print $1}' >"$T/a"
"$MPGC" promp show "$T/relearned.json" | tail -n +2 | grep -v "^$" | awk '{print $1}' >"$T/b"
cmp -s "$T/a" "$T/b" || fail "promp learn on the segments gives other primitives"
expect_exit 0 "$MPGC" induce --demos "$T/seg/demos.txt" --library "$T/seg/library.promp.json" \
  -o "$T/seg/g.mpg" --threads 1
expect_exit 0 "$MPGC" check "$T/seg/g.mpg"
first=$(awk '{print $1; exit}' "$T/seg/demos.txt")
expect_exit 0 "$MPGC" run "$T/seg/g.mpg" --start "$first@0"
grep -q "^sequence: $first" "$T/out" || fail "run did not produce a sequence from $first: $(cat "$T/out")"
# Deterministic for a seed: a second run writes the same bytes.
expect_exit 0 "$MPGC" segment "${REC[@]}" -o "$T/seg2" --seed 3
diff -r "$T/seg/segments" "$T/seg2/segments" >/dev/null || fail "segments differ between runs"
cmp -s "$T/seg/segmentation.json" "$T/seg2/segmentation.json" || fail "segmentation.json differs"

# --- the loop closed: what `mpgc run` plans is a recording of its execution ---------------------
# Eight runs of the tic-tac-toe grammar (every target pair, two seeds each) write their
# trajectories; `mpgc segment` reads them as recordings. Each run is five primitives, and the
# trajectory's own `segment` column says where each begins: every found boundary must lie
# within 5% of its segment's duration of a true one, and no found primitive may stand for two
# true ones. (One true primitive may be found as several: a plan is noise-free, the same for
# both seeds, and each primitive's mean bends with the neighbours it is conditioned on, so
# the criterion may tell `open` after `place_left` from `open` after `place_right`.)
TTT="$ROOT/examples/tictactoe"
runs=()
for stone in pick_near pick_far; do
  for field in place_left place_right; do
    for seed in 0 1; do
      out="$T/run_${stone}_${field}_$seed.csv"
      expect_exit 0 "$MPGC" run "$TTT/tictactoe.mpg" --start home --target "stone=$stone" \
        --target "field=$field" --seed "$seed" --rate 50 --trajectory "$out"
      runs+=("$out")
    done
  done
done
expect_exit 0 "$MPGC" segment "${runs[@]}" --basis 8 --categories "$TTT/categories.json" \
  -o "$T/closed"
/usr/bin/python3 - "$T/closed" "${runs[@]}" <<'PY' || fail "segmenting run trajectories"
import csv, json, sys
out, runs = sys.argv[1], sys.argv[2:]
found = json.load(open(f"{out}/segmentation.json"))["recordings"]
demos = [line.split() for line in open(f"{out}/demos.txt")]
rename, bad = {}, []
for path, rec, words in zip(runs, found, demos):
    rows = list(csv.DictReader(open(path)))
    t = [float(r["t"]) for r in rows]
    starts = [i for i, r in enumerate(rows) if i == 0 or r["segment"] != rows[i - 1]["segment"]]
    truth = [rows[i]["primitive"] for i in starts]
    edges = starts + [len(rows) - 1]
    got = rec["boundary_times"]
    if len(got) != len(edges):
        bad.append(f"{path}: {len(got) - 1} segments, the run has {len(edges) - 1}")
        continue
    durations = [t[edges[k + 1]] - t[edges[k]] for k in range(len(edges) - 1)]
    for k, b in enumerate(got):
        # as bench_segment counts it: within 5% of the duration of the segment it ends
        if abs(b - t[edges[k]]) > 0.05 * durations[max(k - 1, 0)]:
            bad.append(f"{path}: boundary {k} at {b} s, the run's at {t[edges[k]]} s")
    for w, p in zip(words, truth):
        if rename.setdefault(w, p) != p:
            bad.append(f"{path}: {w} is {rename[w]} and {p}")
print("\n".join(bad))
sys.exit(1 if bad else 0)
PY

# --- recordings of runs of a repetition: no segment shorter than half --min-duration ----------
# Twelve runs of `TURN+` (a board or a screw hand-over, 1-4 times) with the assembly library,
# written at 50 Hz, with white sensor noise (sd 0.002, seeded) as a recording would have. One
# of them ends in a short home segment, which the boundary refinement used to shrink to 6
# sample intervals (0.12 s) where the candidates keep 8 (0.16 s, half of the 0.3 s default).
ASM="$ROOT/examples/assembly"
cat >"$T/turns.mpg" <<GRAMMAR
grammar turns
use sequencing
library "$ASM/assembly.promp.json"
terminal take_board { keywords = ["board"] }
terminal take_screw { keywords = ["screw"] }
terminal give_board, close_board, open_board, give_screw, close_screw, open_screw, home
start START
START -> TURNS (1.0)
TURNS -> TURN TURNS (0.7) | TURN (0.3)
TURN -> take_board close_board give_board open_board home (0.5)
      | take_screw close_screw give_screw open_screw home (0.5)
GRAMMAR
/usr/bin/python3 - "$MPGC" "$T" <<'PY' || fail "running the turns"
import random, subprocess, sys
import numpy as np
mpgc, out = sys.argv[1], sys.argv[2]
random.seed(3)
noise = np.random.default_rng(1)
board = [0.31, -0.21, -1.60, 0.11, 1.92, 0.49, 0]
screw = [0.50, 0.19, -1.30, -0.11, 1.71, 1.20, 0]
for r in range(12):
    args = [mpgc, "run", f"{out}/turns.mpg", "--start", "home", "--seed", str(r), "--rate", "50",
            "--trajectory", f"{out}/turn_run.csv"]
    for _ in range(random.randint(1, 4)):
        kind = random.choice(["board", "screw"])
        if kind == "board":
            x = [0.57 + 0.06 * random.random()] + board
        else:
            x = [0.98 + 0.05 * random.random()] + screw
        args += ["--target", kind + "=" + ",".join(f"{v:.3f}" for v in x)]
    subprocess.run(args, check=True, capture_output=True)
    rows = [line.split(",") for line in open(f"{out}/turn_run.csv").read().split()]
    dofs = (len(rows[0]) - 3) // 5
    with open(f"{out}/turn_{r:02d}.csv", "w") as f:
        f.write("time," + ",".join(rows[0][3:3 + dofs]) + "\n")
        for row in rows[1:]:
            q = np.array([float(v) for v in row[3:3 + dofs]]) + noise.normal(0, 0.002, dofs)
            f.write(row[0] + "," + ",".join(f"{v:.6f}" for v in q) + "\n")
PY
expect_exit 0 "$MPGC" segment "$T"/turn_??.csv --categories "$ASM/categories.json" -o "$T/turns"
/usr/bin/python3 - "$T/turns" <<'PY' || fail "a segment shorter than half --min-duration"
import json, sys
bad = []
for rec in json.load(open(f"{sys.argv[1]}/segmentation.json"))["recordings"]:
    times = [float(line.split(",")[0]) for line in open(rec["recording"]).read().split()[1:]]
    radius = max(1, round(0.5 * 0.3 / ((times[-1] - times[0]) / (len(times) - 1))))
    b = rec["boundaries"]
    bad += [f"{rec['recording']}: segment {i}: {b[i + 1] - b[i]} samples, fewer than {radius}"
            for i in range(len(b) - 1) if b[i + 1] - b[i] < radius]
print("\n".join(bad))
sys.exit(1 if bad else 0)
PY
[ $fails = 0 ] && echo "segment_cli: ok"
exit $((fails > 0))
