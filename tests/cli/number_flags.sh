#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Every number flag of every subcommand, found from the --help texts, takes a number it can mean
# (each flag is tried with one bad value, the values in turn).
# An integer flag (UINT or INT, and --max-errors) takes a plain decimal number in range: a
# negative number for UINT, hexadecimal, a number past 2^64 and trailing letters are usage errors
# (exit 2) naming the flag, never a wrapped, saturated or octal value; leading zeros read as
# decimal. A FLOAT flag refuses nan, inf and trailing letters the same way.
# Usage: number_flags.sh MPGC SOURCE_DIR
set -uo pipefail
mpgc=$1; src=$2
fail=0; pass=0; flags=0; floats=0
commands() {  # the subcommands of "$@" (their --help's Subcommands section)
  "$mpgc" "$@" --help | awk '/^Subcommands:/ { on = 1; next } on && NF { print $1 }'
}
expect_usage() {  # COMMAND... -- FLAG VALUE
  local out code
  out=$("$mpgc" "$@" 2>&1); code=$?
  local flag=${*: -2:1} value=${*: -1}
  if [ "$code" = 2 ] && grep -qF -- "$flag" <<< "$out" && grep -qF -- "$value" <<< "$out"; then
    pass=$((pass + 1))
  else
    echo "FAIL: mpgc $*: exit $code, expected 2 naming $flag and '$value': $out"
    fail=$((fail + 1))
  fi
}
check_command() {  # COMMAND...
  local line flag type
  while read -r line; do
    read -r flag type < <(sed -E 's/^ *(-[A-Za-z0-9],)?(--?[A-Za-z0-9-]+) +([^ ]+).*/\2 \3/' <<< "$line")
    [ "$flag" = --max-errors ] && type=UINT
    # One bad value per flag, in turn, so that each value meets a dozen flags (one mpgc run
    # each: every value on every flag took 56 s under the sanitizers).
    case "$type" in
      FLOAT*)
        local bad_floats=(nan inf 1.5x)
        expect_usage "$@" "$flag" "${bad_floats[floats % 3]}"
        floats=$((floats + 1))
        continue ;;
      UINT*|INT*) ;;
      *) continue ;;
    esac
    local bad_integers=(0x10 99999999999999999999999 12abc)
    [ "${type%%:*}" = UINT ] && bad_integers+=(-1)
    expect_usage "$@" "$flag" "${bad_integers[flags % ${#bad_integers[@]}]}"
    flags=$((flags + 1))
  done < <("$mpgc" "$@" --help | grep -E '^  -' | grep -E ' (U?INT\b|N\b|FLOAT\b)')
}
for cmd in $(commands); do
  sub=$(commands "$cmd")
  if [ -n "$sub" ]; then
    for s in $sub; do check_command "$cmd" "$s"; done
  else
    check_command "$cmd"
  fi
done
[ "$flags" -ge 20 ] && [ "$floats" -ge 10 ] ||
  { echo "FAIL: found only $flags integer and $floats FLOAT flags in the --help texts"; fail=$((fail + 1)); }
# Leading zeros are decimal: -n 010 --seed 07 is -n 10 --seed 7 (octal would be 8 sequences).
grammar=$src/examples/tictactoe/table2.mpg
if cmp -s <("$mpgc" sample "$grammar" -n 010 --seed 07) <("$mpgc" sample "$grammar" -n 10 --seed 7) &&
   [ "$("$mpgc" sample "$grammar" -n 010 | wc -l)" = 10 ]; then
  pass=$((pass + 1))
else
  echo "FAIL: -n 010 --seed 07 is not -n 10 --seed 7"; fail=$((fail + 1))
fi
# The bounds beyond the types': at most 65,536 chains (induce::kMaxChains), 1..1024 threads.
demos=$src/examples/tictactoe/demos.txt
out=$("$mpgc" induce --demos "$demos" --chains 65537 -o /dev/null 2>&1); code=$?
if [ "$code" = 2 ] && grep -qF "chains must be 1 to 65536" <<< "$out"; then
  pass=$((pass + 1))
else
  echo "FAIL: induce --chains 65537: exit $code: $out"; fail=$((fail + 1))
fi
expect_usage induce --demos "$demos" --threads -2
echo "number flags: $flags integer and $floats FLOAT flags, $pass passed, $fail failed"
[ "$fail" = 0 ]
