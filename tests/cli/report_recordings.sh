#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CLI tests of `mpgc report --recordings` (tests/cli/, issue 28 item 5): with the
# segmentation.json of `mpgc segment`, and without it (segmented by the same call, so the same
# section and figures); the table's primitive sequences are demos.txt's lines; bad recordings,
# a bad segmentation file and wrong flag combinations exit 1 or 2 with a position and leave the
# page untouched.
# Usage: report_recordings.sh MPGC REPO_ROOT
set -u
MPGC=$1
ROOT=$2
. "$(dirname "$0")/common.sh"
REC=("$ROOT"/examples/tictactoe/recordings/turn_*.csv)

expect_exit 0 "$MPGC" segment "${REC[@]}" -o "$T/seg"
expect_exit 0 "$MPGC" report -o "$T/a.html" --recordings "${REC[@]}" \
  --segmentation "$T/seg/segmentation.json"
[ "$(cat "$T/out")" = "$T/a.html: library, recordings" ] || fail "a.html: $(cat "$T/out")"
expect_exit 0 "$MPGC" report -o "$T/b.html" --recordings "${REC[@]}"
[ "$(cat "$T/out")" = "$T/b.html: library, recordings" ] || fail "b.html: $(cat "$T/out")"

# The recordings section without its first paragraph (where the segmentation came from).
section() { sed -n '/<details open id="recordings"/,/<\/details>/p' "$1" | sed '2d'; }
section "$T/a.html" >"$T/a.sec"
section "$T/b.html" >"$T/b.sec"
[ -s "$T/a.sec" ] || fail "a.html has no recordings section"
cmp -s "$T/a.sec" "$T/b.sec" || fail "segmenting in the report differs from mpgc segment's file"
# One figure per recording; each table row's primitives are the recording's line of demos.txt.
[ "$(grep -c '<figure' "$T/a.sec")" = "${#REC[@]}" ] || fail "not one figure per recording"
sed -n 's|^<tr><td class="n">[0-9]*</td><td>[^<]*</td>.*<td>\([^<]*\)</td></tr>$|\1|p' "$T/a.sec" \
  >"$T/sequences"
cmp -s "$T/sequences" "$T/seg/demos.txt" || fail "the table's sequences are not demos.txt"

# --- bad input: positioned errors, the page untouched -------------------------------------------
echo "keep" >"$T/page.html"
untouched() { [ "$(cat "$T/page.html")" = "keep" ] || fail "$1: the page was written"; }
head -5 "${REC[0]}" >"$T/ragged.csv"
echo "0.3,1,2" >>"$T/ragged.csv"
expect_exit 1 "$MPGC" report -o "$T/page.html" --recordings "$T/ragged.csv"
grep -qF "ragged.csv:6:8: ragged row" "$T/err" || fail "ragged: $(cat "$T/err")"
untouched ragged
printf '{\n  "format": "mpg.segmentation",\n  "K": ]\n}\n' >"$T/broken.json"
expect_exit 1 "$MPGC" report -o "$T/page.html" --recordings "${REC[@]}" \
  --segmentation "$T/broken.json" --library "$T/seg/library.promp.json"
grep -qF "broken.json:3:8: invalid JSON" "$T/err" || fail "broken: $(cat "$T/err")"
untouched broken
expect_exit 1 "$MPGC" report -o "$T/page.html" --recordings "${REC[@]:0:3}" \
  --segmentation "$T/seg/segmentation.json"
grep -qF "segmentation.json: recordings: it segments 16 recordings, 3 were given" "$T/err" ||
  fail "count: $(cat "$T/err")"
untouched count
expect_exit 1 "$MPGC" report -o "$T/page.html" --recordings "${REC[@]}" \
  --segmentation "$T/broken.json"
grep -qF "library.promp.json" "$T/err" || fail "no library beside: $(cat "$T/err")"
untouched library
expect_exit 2 "$MPGC" report -o "$T/page.html" --segmentation "$T/seg/segmentation.json" \
  --library "$T/seg/library.promp.json"
grep -qF -- "--segmentation needs --recordings" "$T/err" || fail "usage: $(cat "$T/err")"
expect_exit 2 "$MPGC" report -o "$T/page.html" --recordings "${REC[@]}" \
  --library "$T/seg/library.promp.json"
untouched usage
[ $fails = 0 ] && echo "report_recordings: ok"
exit $((fails > 0))
