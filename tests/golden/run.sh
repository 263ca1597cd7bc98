#!/usr/bin/env bash
# Golden tests: for every tests/golden/**/NAME.mpg (or NAME.gen, a script whose stdout is the
# input), run `mpgc ARGS NAME.mpg` from the file's folder, where ARGS come from NAME.args
# (default: check), and compare stdout, stderr and the exit code with NAME.stdout, NAME.stderr
# and NAME.exit. Names starting with `error.` must exit non-zero.
# Usage: run.sh MPGC [--update] [FILTER]
set -u
mpgc=$(realpath "$1"); shift
update=0
if [ "${1:-}" = "--update" ]; then update=1; shift; fi
filter=${1:-}
root=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
while IFS= read -r input; do
  dir=$(dirname "$input"); base=$(basename "$input"); name=${base%.*}
  case "$input" in *"$filter"*) ;; *) continue ;; esac
  expect="$dir/$name"
  args="check"; [ -f "$expect.args" ] && args=$(cat "$expect.args")
  workdir="$dir"
  if [ "${base##*.}" = "gen" ]; then
    workdir="$tmp/gen"; mkdir -p "$workdir"
    bash "$input" > "$workdir/$name.mpg"
  fi
  (cd "$workdir" && timeout 20 "$mpgc" $args "$name.mpg" > "$tmp/out" 2> "$tmp/err"; echo $? > "$tmp/code")
  code=$(cat "$tmp/code")
  if [ $update = 1 ]; then
    cp "$tmp/out" "$expect.stdout"; cp "$tmp/err" "$expect.stderr"; echo "$code" > "$expect.exit"
    continue
  fi
  ok=1
  cmp -s "$tmp/out" "$expect.stdout" || { echo "FAIL $expect: stdout differs"; diff "$expect.stdout" "$tmp/out" | head -20; ok=0; }
  cmp -s "$tmp/err" "$expect.stderr" || { echo "FAIL $expect: stderr differs"; diff "$expect.stderr" "$tmp/err" | head -20; ok=0; }
  [ "$code" = "$(cat "$expect.exit")" ] || { echo "FAIL $expect: exit $code, expected $(cat "$expect.exit")"; ok=0; }
  case "$name" in error.*) [ "$code" != 0 ] || { echo "FAIL $expect: an error. test exited 0"; ok=0; } ;; esac
  if [ $ok = 1 ]; then pass=$((pass+1)); else fail=$((fail+1)); fi
done < <(find "$root" -type f \( -name '*.mpg' -o -name '*.gen' \) | sort)
[ $update = 1 ] && { echo "golden files refreshed"; exit 0; }
echo "golden: $pass passed, $fail failed"
[ $fail = 0 ]
