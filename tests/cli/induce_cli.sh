#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CLI tests of `mpgc induce` and `mpgc score` (tests/cli/): exit codes (0 ok, 1 bad input, 2 bad
# usage), the --json fields, and `--from` (a hand-written grammar with attribute blocks, induced
# on half of tic-tac-toe's demonstrations and extended with the rest). Usage: induce_cli.sh MPGC
set -u
MPGC=$1
EX=examples/tictactoe
. "$(dirname "$0")/common.sh"
FAST=(--iterations 60 --chains 2 --threads 1)

# --- usage errors: exit 2, before any search (a typo in --keyword costs nothing) ---------------
expect_exit 2 "$MPGC" induce -o "$T/x.mpg"
expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --mode fast
expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --prior none
expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --op-weights merge=-1
expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --chains 0
for bad in 0 1.5 -0.5; do  # the decay schedule's factor per iteration is in (0, 1]
  expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --schedule decay --decay $bad
  grep -q "decay must be in (0, 1]" "$T/err" || fail "--decay $bad: no error naming the range"
done
expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --schedule cool
expect_exit 2 "$MPGC" induce --demos $EX/demos.txt -o "$T/x.mpg" --keyword home
start=$(date +%s)
expect_exit 2 timeout 60 "$MPGC" induce --demos $EX/demos.txt --library $EX/tictactoe.promp.json \
  -o "$T/x.mpg" --keyword pick_nowhere=stone --iterations 100000000
grep -q "pick_nowhere" "$T/err" || fail "--keyword error does not name the terminal"
[ $(( $(date +%s) - start )) -lt 30 ] || fail "--keyword was checked after the search"
[ -e "$T/x.mpg" ] && fail "a failed induce wrote its output"
expect_exit 2 "$MPGC" induce --from $EX/table2.mpg --demos $EX/demos.txt -o "$T/x.mpg" \
  --keyword home=x
# --- bad input: exit 1 ------------------------------------------------------------------------
expect_exit 1 "$MPGC" induce --demos "$T/missing.txt" -o "$T/x.mpg"
printf '# nothing\n' >"$T/empty.txt"
expect_exit 1 "$MPGC" induce --demos "$T/empty.txt" -o "$T/x.mpg"
expect_exit 1 "$MPGC" induce --from "$T/missing.mpg" --demos $EX/demos.txt -o "$T/x.mpg"
printf 'START close\n' >"$T/nt.txt"
expect_exit 1 "$MPGC" induce --from $EX/table2.mpg --demos "$T/nt.txt" -o "$T/x.mpg"

# --- induce --json: the fields, and the output passes check ---------------------------------
expect_exit 0 "$MPGC" induce --demos $EX/demos.txt -o "$T/ttt.mpg" --json --seed 3 "${FAST[@]}"
for f in output prior log_likelihood log_prior log_posterior log_priors iterations proposals accepted chains \
         best_chain best_iteration polish_steps polish_budget_exhausted rules productions \
         grammar-poisson geometric-poisson mdl poisson-mdl avg-poisson; do
  grep -q "\"$f\":" "$T/out" || fail "induce --json has no $f"
done
[ "$(json_num iterations)" = 60 ] || fail "iterations = $(json_num iterations), wanted 60 (per chain)"
[ "$(json_num proposals)" = 120 ] || fail "proposals = $(json_num proposals), wanted 2 x 60"
lp=$(json_num log_posterior) ll=$(json_num log_likelihood) pr=$(json_num log_prior)
awk -v a="$lp" -v b="$ll" -v c="$pr" 'BEGIN { d = a - b - c; exit !(d < 1e-9 && d > -1e-9) }' ||
  fail "log_posterior $lp != log_likelihood $ll + log_prior $pr (Eq. 9)"
expect_exit 0 "$MPGC" check "$T/ttt.mpg"
# --- the paper mode's schedule in the trace: T_i = 0.99^i, whatever --iterations --------------
expect_exit 0 "$MPGC" induce --demos $EX/demos.txt -o "$T/p.mpg" --mode paper --iterations 50 \
  --trace "$T/p.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "temperature") col = i
                                               if ($i == "phase") ph = i }; next }
         $ph != "mcmc" { after[$ph]++; next }
         { t = 0.99 ^ (n > 0 ? n - 1 : 0); ++n; d = $col - t; if (d > 1e-9 || d < -1e-9) bad = 1 }
         END { exit bad || !col || !ph || n != 51 || after["result"] != 1 || after["polish"] }' \
  "$T/p.csv" ||
  fail "the paper mode's trace temperatures are not 0.99^i (51 MCMC rows, one result row)"

# --- score: Table 2's posterior (closed form in tests/unit/induce/closed_form_test.cpp) ----------
expect_exit 0 "$MPGC" score $EX/table2.mpg --demos $EX/demos.txt --fit --prior grammar-poisson --json
for f in grammar prior fit generates_all log_likelihood log_prior log_posterior log_priors; do
  grep -q "\"$f\":" "$T/out" || fail "score --json has no $f"
done
near "$(json_num log_posterior)" -25.071095 5e-6 || fail "Table 2 posterior $(json_num log_posterior)"
grep -q '"generates_all":true' "$T/out" || fail "Table 2 does not generate the demonstrations"
printf 'pick_far close place_left open home\npick_far close open home\n' >"$T/miss.txt"
expect_exit 1 "$MPGC" score $EX/table2.mpg --demos "$T/miss.txt" --json
grep -q '"generates_all":false' "$T/out" || fail "score --json misses generates_all false"
printf 'pick_far close wave home\n' >"$T/unknown.txt"
expect_exit 1 "$MPGC" score $EX/table2.mpg --demos "$T/unknown.txt"
expect_exit 2 "$MPGC" score $EX/table2.mpg --demos $EX/demos.txt --prior none
expect_exit 2 "$MPGC" score $EX/table2.mpg

# --- --from: a hand-written grammar of the far half, with blocks, extended to every turn ------
grep pick_far $EX/demos.txt >"$T/far.txt"
cp $EX/tictactoe.promp.json "$T/"
cat >"$T/turns.mpg" <<'MPG'
// Hand-written: the far half of tic-tac-toe, with a block on each placing turn.
grammar turns

use sequencing

library "tictactoe.promp.json"

terminal pick_near, pick_far { keywords = ["stone"] }
terminal place_left, place_right { keywords = ["field"] }
terminal close, open, home

attributes nonterminal {
  synthesized side: string = ""
}

start START

START -> MOVE (1.0)
MOVE -> pick_far TO (1.0)
TO -> LEFT home (0.5)
    | RIGHT home (0.5)
// The left turn.
LEFT -> close place_left open (1.0) {
          LEFT.side = "left"
        }
RIGHT -> close place_right open (1.0) {
           RIGHT.side = "right"
         }
MPG
expect_exit 0 "$MPGC" check "$T/turns.mpg"
# The quality comparisons run under one fixed prior (geometric-poisson, η_R = 5): the default
# integrates η_R out and reports each result at its own best η_R, which the comparison of two
# runs cannot use (measured with the default: --from −28.20, all at once −27.46).
Q="--prior geometric-poisson --eta-rules 5"
expect_exit 0 "$MPGC" induce $Q --from "$T/turns.mpg" --demos $EX/demos.txt \
  --library "$T/tictactoe.promp.json" -o "$T/ext.mpg" --json --seed 1
from_lp=$(json_num log_posterior)
expect_exit 0 "$MPGC" check "$T/ext.mpg"
# The blocks, their comment and the declarations come out verbatim.
for line in '  synthesized side: string = ""' 'use sequencing' 'library "tictactoe.promp.json"' \
            'terminal pick_near, pick_far { keywords = ["stone"] }' '// The left turn.' \
            '          LEFT.side = "left"' '           RIGHT.side = "right"'; do
  grep -qxF -- "$line" "$T/ext.mpg" || fail "--from lost: $line"
done
grep -q '^LEFT -> close place_left open (1.0) {$' "$T/ext.mpg" || fail "--from: LEFT did not survive"
grep -q '^RIGHT -> close place_right open (1.0) {$' "$T/ext.mpg" || fail "--from: RIGHT did not survive"
expect_exit 0 "$MPGC" score "$T/ext.mpg" --demos $EX/demos.txt
# The quality of inducing from all the demonstrations at once: the same posterior (the optimum
# −24.9798 of docs/induction.md) within 0.01 nats.
expect_exit 0 "$MPGC" induce $Q --demos $EX/demos.txt --library "$T/tictactoe.promp.json" \
  -o "$T/all.mpg" --json --seed 1
all_lp=$(json_num log_posterior)
near "$from_lp" "$all_lp" 0.01 || fail "--from posterior $from_lp, all at once $all_lp"
# An induced grammar of the far half, extended with the near half, likewise.
expect_exit 0 "$MPGC" induce $Q --demos "$T/far.txt" -o "$T/far.mpg" --seed 2
grep pick_near $EX/demos.txt >"$T/near.txt"
cat "$T/far.txt" "$T/near.txt" >"$T/both.txt"
expect_exit 0 "$MPGC" induce $Q --from "$T/far.mpg" --demos "$T/both.txt" -o "$T/far_ext.mpg" --json --seed 2
ext_lp=$(json_num log_posterior)
expect_exit 0 "$MPGC" check "$T/far_ext.mpg"
expect_exit 0 "$MPGC" score "$T/far_ext.mpg" --demos "$T/both.txt"
near "$ext_lp" "$all_lp" 0.01 || fail "far + near posterior $ext_lp, all at once $all_lp"

[ "$fails" = 0 ] && echo "cli_induce: all passed" && exit 0
echo "cli_induce: $fails failures"
exit 1
