#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# End-to-end test of `mpgc parse|sample|fit` (tools/mpgc/cmd_pcfg.cpp) on the Table 2 grammar and
# the 15 tic-tac-toe demonstrations: exit codes, the fitted probabilities, `mpgc check` on the
# output, seeded sampling, positions of errors, and memory budgets. Usage: cli_test.sh MPGC SOURCE_DIR WORK_DIR
set -eu
mpgc=$1
src=$2
work=$3
mkdir -p "$work"
g=$src/examples/tictactoe/table2.mpg
d=$src/examples/tictactoe/demos.txt
fail() { echo "FAIL: $*" >&2; exit 1; }

"$mpgc" parse "$g" --demos "$d" > "$work/parse.txt" || fail "parse exited $?"
grep -q '^total log-likelihood .* nats (15 demonstrations, 4 distinct)$' "$work/parse.txt" ||
  fail "parse total line"
"$mpgc" parse "$g" --demos "$d" --summary > "$work/summary.txt" || fail "parse --summary"
[ "$(cat "$work/summary.txt")" = "$(tail -n 1 "$work/parse.txt")" ] ||
  fail "parse --summary is not the total line alone"
"$mpgc" parse "$g" --demos "$d" --summary --json > "$work/summary.json" || fail "--summary --json"
if grep -q '"sequences"' "$work/summary.json"; then fail "--summary --json has sequences"; fi
grep -q '"distinct": 4' "$work/summary.json" || fail "--summary --json counts"
"$mpgc" parse "$g" --demos "$d" --tree --json > "$work/parse.json" || fail "parse --json"
grep -q '"ok": true' "$work/parse.json" || fail "parse --json ok"
grep -q '"symbol": "START"' "$work/parse.json" || fail "parse --json tree"

"$mpgc" fit "$g" --demos "$d" -o "$work/fit.mpg" > "$work/fit.txt" || fail "fit exited $?"
grep -q 'pick_near TO (0.4)' "$work/fit.mpg" || fail "fit: pick_near 0.4"
grep -q 'pick_far TO (0.6)' "$work/fit.mpg" || fail "fit: pick_far 0.6"
# 7/15 and 8/15, written with 4 significant digits by default and 15 with --digits 15.
grep -q 'LEFT home (0.4667)' "$work/fit.mpg" || fail "fit: LEFT 7/15"
grep -q 'RIGHT home (0.5333)' "$work/fit.mpg" || fail "fit: RIGHT 8/15"
"$mpgc" check "$work/fit.mpg" || fail "check of the fitted grammar"
"$mpgc" fit "$g" --demos "$d" -o "$work/fit15.mpg" --digits 15 > /dev/null || fail "fit --digits 15"
grep -q 'LEFT home (0.466666666666667)' "$work/fit15.mpg" || fail "fit --digits 15: LEFT 7/15"
grep -q 'RIGHT home (0.533333333333333)' "$work/fit15.mpg" || fail "fit --digits 15: RIGHT 8/15"
if "$mpgc" fit "$g" --demos "$d" -o "$work/fit0.mpg" --digits 0 2> /dev/null; then
  fail "fit --digits 0 exited 0"
fi
[ -e "$work/fit0.mpg" ] && fail "fit --digits 0 wrote its output"
"$mpgc" fit "$g" --demos "$d" -o "$work/fit2.mpg" --json > "$work/fit.json" || fail "fit --json"
grep -q '"converged": true' "$work/fit.json" || fail "fit --json converged"

"$mpgc" sample "$g" -n 50 --seed 7 > "$work/s1.txt" || fail "sample"
"$mpgc" sample "$g" -n 50 --seed 7 > "$work/s2.txt" || fail "sample"
cmp -s "$work/s1.txt" "$work/s2.txt" || fail "same seed, different samples"
[ "$(wc -l < "$work/s1.txt")" -eq 50 ] || fail "sample -n 50"
"$mpgc" parse "$g" --demos "$work/s1.txt" > /dev/null || fail "samples do not parse"

printf 'pick_far close place_right open home\npick_far close open home\n' > "$work/bad.txt"
if "$mpgc" parse "$g" --demos "$work/bad.txt" > /dev/null 2> "$work/bad.err"; then
  fail "parse of a sequence outside the language exited 0"
fi
grep -q 'bad.txt:2:16: error: demonstration is not in the language' "$work/bad.err" ||
  fail "failing position"
# The streamed --json (tools/mpgc/cmd_pcfg.cpp writes it while walking the results) is one
# valid object in every branch: a parse, a failing terminal, an early end. Python re-reads it
# and dumps it again with sorted keys and an indent of 2, which must give the same bytes.
printf 'pick_far close place_right open home\npick_far close open home\npick_far close\n' \
  > "$work/mixed.txt"
if "$mpgc" parse "$g" --demos "$work/mixed.txt" --json > "$work/mixed.json" 2> /dev/null; then
  fail "parse --json of failing demonstrations exited 0"
fi
/usr/bin/python3 - "$work/mixed.json" <<'PY' || fail "parse --json of failing demonstrations"
import json, sys
text = open(sys.argv[1]).read()
doc = json.loads(text)
assert json.dumps(doc, indent=2, sort_keys=True, ensure_ascii=False) + "\n" == text, "format"
assert doc["ok"] is False and doc["log_likelihood"] is None
assert (doc["demonstrations"], doc["distinct"]) == (3, 3)
s = doc["sequences"]
assert s[0]["ok"] and s[0]["parses"] == 1 and s[0]["line"] == 1
assert (s[1]["ok"], s[1]["fail_position"], s[1]["terminals"][2]) == (False, 2, "open")
assert (s[2]["ok"], s[2]["fail_position"], s[2]["line"]) == (False, 2, 3)
assert [(e["line"], e["column"], e["position"]) for e in doc["errors"]] == [(2, 16, 2), (3, 15, 2)]
PY
printf 'pick_far bogus\n' > "$work/unknown.txt"
if "$mpgc" parse "$g" --demos "$work/unknown.txt" > /dev/null 2> "$work/unknown.err"; then
  fail "unknown terminal exited 0"
fi
grep -q "unknown.txt:1:10: error: unknown terminal 'bogus'" "$work/unknown.err" ||
  fail "unknown terminal position"

# Memory budgets: a 100,000-terminal right-recursive demonstration parses (Leo items) under the
# default budget and is refused, naming its line and length, under --max-memory 1M.
cat > "$work/list.mpg" <<'MPG'
grammar list
terminal a
start START
START -> L (1.0)
L -> a L (0.5)
   | a (0.5)
MPG
{ echo "a a a"; awk 'BEGIN { for (i = 0; i < 100000; i++) printf "a "; print "" }'; } \
  > "$work/long.txt"
"$mpgc" parse "$work/list.mpg" --demos "$work/long.txt" > "$work/long.out" ||
  fail "100,000-terminal right recursion under the default budget"
grep -q '^total log-likelihood -69316.79' "$work/long.out" || fail "100,000 terminals: total"
over='long.txt:2:1: error: demonstration of 100000 terminals needs more chart memory than the budget of 1 MiB (--max-memory)'
for cmd in parse fit; do
  status=0
  out=""
  [ $cmd = fit ] && out="-o $work/never.mpg"
  # shellcheck disable=SC2086
  "$mpgc" $cmd "$work/list.mpg" --demos "$work/long.txt" $out --max-memory 1M \
    > /dev/null 2> "$work/over.err" || status=$?
  [ "$status" -eq 1 ] || fail "$cmd over the budget exited $status"
  grep -qF "$over" "$work/over.err" || fail "$cmd over the budget: message"
  if grep -q 'bad_alloc\|internal error' "$work/over.err"; then fail "$cmd: internal error"; fi
done
[ ! -e "$work/never.mpg" ] || fail "fit over the budget wrote its output"
status=0
"$mpgc" parse "$work/list.mpg" --demos "$work/long.txt" --max-memory 1M --json \
  > "$work/over.json" 2> /dev/null || status=$?
[ "$status" -eq 1 ] || fail "parse --json over the budget exited $status"
grep -q '"over_budget": true' "$work/over.json" || fail "parse --json: over_budget"
for cmd in score induce; do
  status=0
  if [ $cmd = score ]; then
    "$mpgc" score "$work/list.mpg" --demos "$work/long.txt" --max-memory 1M \
      > /dev/null 2> "$work/over.err" || status=$?
  else
    "$mpgc" induce --demos "$work/long.txt" -o "$work/never.mpg" --max-memory 1M \
      > /dev/null 2> "$work/over.err" || status=$?
  fi
  [ "$status" -eq 1 ] || fail "$cmd over the budget exited $status"
  grep -qF "mpgc $cmd: error: $work/long.txt:2: demonstration of 100000 terminals" \
    "$work/over.err" || fail "$cmd over the budget: message"
done
echo "ok"
