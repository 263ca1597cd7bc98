#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CLI tests of `mpgc segment` (tests/cli/, issue 28): bad recordings (ragged rows, NaN, time that
# does not increase, a recording shorter than any primitive, a bad names file) exit 1 with a
# position and write nothing; the outputs feed `mpgc induce`, whose grammar passes `mpgc check` and `mpgc run`.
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
[ $fails = 0 ] && echo "segment_cli: ok"
exit $((fails > 0))
