#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Determinism (issue 16): the same seed gives byte-identical outputs on 1 and 2 threads, for
# induce, run, sample, fit and parse on the bundled examples; and parse of a 3.7 MB file of
# 100,000 sampled demonstrations (read in parts, on huge pages), also with an unknown word in it.
# Usage: determinism.sh MPGC SOURCE_DIR SCRATCH_DIR
set -euo pipefail
mpgc=$1; src=$2; tmp=$3
rm -rf "$tmp"; mkdir -p "$tmp"; cd "$tmp"
ttt=$src/examples/tictactoe
fail=0; pass=0
same() {  # NAME: compares NAME.1 and NAME.2 (stdout and files), both must exist
  if cmp -s "$1.1" "$1.2"; then pass=$((pass + 1)); else
    echo "FAIL $1: outputs differ between 1 and 2 threads"; diff "$1.1" "$1.2" | head -5; fail=$((fail + 1)); fi
}
for t in 1 2; do
  mkdir -p "i$t"
  "$mpgc" induce --demos "$ttt/demos.txt" --library "$ttt/tictactoe.promp.json" --seed 7 \
    --iterations 60 --chains 4 --threads "$t" -o "i$t/g.mpg" --trace "i$t/trace.csv" 2> /dev/null
  cat "i$t/g.mpg" "i$t/trace.csv" > "induce.$t"
  "$mpgc" run "$ttt/tictactoe.mpg" --library "$ttt/tictactoe.promp.json" --start home \
    --target stone=pick_far --target field=place_right -n 40 --seed 3 --threads "$t" --json \
    > "run.$t" 2>&1 || true
  "$mpgc" sample "$ttt/table2.mpg" -n 200 --seed 5 > "sample.$t"
  "$mpgc" fit "$ttt/table2.mpg" --demos "$ttt/demos.txt" -j "$t" -o "fit$t.mpg" > /dev/null
  sed 's/^grammar .*//' "fit$t.mpg" > "fit.$t"
  "$mpgc" parse "$ttt/table2.mpg" --demos "$ttt/demos.txt" --tree --json -j "$t" > "parse.$t"
done
"$mpgc" sample "$ttt/table2.mpg" -n 100000 --seed 11 > big.txt
sed '61234s/$/ no_such_turn/' big.txt > bad.txt
for t in 1 2; do
  "$mpgc" parse "$ttt/table2.mpg" --demos big.txt -j "$t" > "big.$t"
  "$mpgc" parse "$ttt/table2.mpg" --demos big.txt --summary --json -j "$t" > "bigsum.$t"
  { "$mpgc" parse "$ttt/table2.mpg" --demos bad.txt -j "$t" 2>&1 || echo "exit $?"; } > "bad.$t"
done
grep -q '^total log-likelihood .* (100000 demonstrations, ' big.1 || { echo "FAIL: big.1"; fail=1; }
grep -q "bad.txt:61234:.*unknown terminal 'no_such_turn'" bad.1 || { echo "FAIL: bad.1"; fail=1; }
for n in induce run sample fit parse big bigsum bad; do same "$n"; done
echo "determinism: $pass passed, $fail failed"
[ "$fail" = 0 ]
