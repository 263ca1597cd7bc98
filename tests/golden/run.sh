#!/usr/bin/env bash
# Golden tests: for every tests/golden/**/NAME.mpg (or NAME.gen, a script whose stdout is the
# input, or NAME.csv with a NAME.args, a recording for `mpgc segment`), run `mpgc ARGS NAME.mpg` from the file's folder, where ARGS come from NAME.args
# (default: check), and compare stdout, stderr and the exit code with NAME.stdout, NAME.stderr
# and NAME.exit. Names starting with `error.` must exit non-zero. The stdout of a test whose
# ARGS hold --json is compared at 6 significant digits (every decimal number is rewritten with
# %.6g, in the golden file too; magnitudes below 1e-9 read 0), so the JSON goldens do not pin 17-digit doubles that differ
# in the last bits between compilers and architectures.
# A .mpg file that is a module (a line `module NAME`) is not a test: grammars beside it use it.
# Usage: run.sh MPGC [--update] [FILTER]
set -u
mpgc=$(realpath "$1"); shift
update=0
if [ "${1:-}" = "--update" ]; then update=1; shift; fi
filter=${1:-}
root=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
# Every decimal number (with a fraction or an exponent) at 6 significant digits, and 0 below
# 1e-9 in magnitude (rounding noise around zero, whatever its sign).
round() {
  perl -pe 's/(?<![\w.])(-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)|-?\d+\.\d+)/sprintf("%.6g", abs($1) < 1e-9 ? 0 : $1)/ge' "$1"
}
while IFS= read -r input; do
  dir=$(dirname "$input"); base=$(basename "$input"); name=${base%.*}
  case "$input" in *"$filter"*) ;; *) continue ;; esac
  grep -q '^module ' "$input" && continue
  expect="$dir/$name"
  # A .csv input (a recording for `mpgc segment`) is a test only with its .args.
  case "$input" in *.csv) [ -f "$expect.args" ] || continue ;; esac
  args="check"; [ -f "$expect.args" ] && args=$(cat "$expect.args")
  workdir="$dir"; file="$base"
  if [ "${base##*.}" = "gen" ]; then
    file="$name.mpg"
    workdir="$tmp/gen"; mkdir -p "$workdir"
    bash "$input" > "$workdir/$name.mpg"
  fi
  (cd "$workdir" && timeout 20 "$mpgc" $args "$file" > "$tmp/out" 2> "$tmp/err"; echo $? > "$tmp/code")
  code=$(cat "$tmp/code")
  expected_out="$expect.stdout"
  case " $args " in
    *" --json "*)
      round "$tmp/out" > "$tmp/out.rounded"; mv "$tmp/out.rounded" "$tmp/out"
      [ -f "$expect.stdout" ] && { round "$expect.stdout" > "$tmp/expected"; expected_out="$tmp/expected"; } ;;
  esac
  if [ $update = 1 ]; then
    cp "$tmp/out" "$expect.stdout"; cp "$tmp/err" "$expect.stderr"; echo "$code" > "$expect.exit"
    continue
  fi
  ok=1
  cmp -s "$tmp/out" "$expected_out" || { echo "FAIL $expect: stdout differs"; diff "$expected_out" "$tmp/out" | head -20; ok=0; }
  cmp -s "$tmp/err" "$expect.stderr" || { echo "FAIL $expect: stderr differs"; diff "$expect.stderr" "$tmp/err" | head -20; ok=0; }
  [ "$code" = "$(cat "$expect.exit")" ] || { echo "FAIL $expect: exit $code, expected $(cat "$expect.exit")"; ok=0; }
  case "$name" in error.*) [ "$code" != 0 ] || { echo "FAIL $expect: an error. test exited 0"; ok=0; } ;; esac
  if [ $ok = 1 ]; then pass=$((pass+1)); else fail=$((fail+1)); fi
done < <(find "$root" -type f \( -name '*.mpg' -o -name '*.gen' -o -name '*.csv' \) | sort)
[ $update = 1 ] && { echo "golden files refreshed"; exit 0; }
echo "golden: $pass passed, $fail failed"
[ $fail = 0 ]
