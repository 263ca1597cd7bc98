#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The inducer's time on the task suite, two binaries side by side: `mpgc induce` with no flags on
# every suite task's N demonstrations (seed S), binary A then binary B per task (interleaved, so
# both see the same load). Prints wall and CPU seconds (user + system) per task, whether the
# two written grammars are byte-identical, the totals and the load before and after.
# Usage: bench/suite_times.sh BENCH_INDUCE MPGC_A MPGC_B [N] [SEED] [TASK_REGEX]
set -euo pipefail
if [[ $# -lt 3 ]]; then
  echo "usage: $0 BENCH_INDUCE MPGC_A MPGC_B [N] [SEED] [TASK_REGEX]" >&2
  exit 2
fi
bench=$1 a=$2 b=$3 n=${4:-20} seed=${5:-1} filter=${6:-.}
for exe in "$bench" "$a" "$b"; do
  [[ -x "$exe" ]] || { echo "$0: not an executable: $exe" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "load before: $(uptime)"
echo
echo "| task | A wall s | A CPU s | B wall s | B CPU s | same grammar |"
echo "|---|---|---|---|---|---|"
tasks=$("$bench" --suite --list | sed -n 's|^// \([^:]*\):.*|\1|p' | grep -E "$filter" || true)
total() { awk -v x="$1" -v y="$2" 'BEGIN { printf "%.2f", x + y }'; }
aw=0 ac=0 bw=0 bc=0 same=0 count=0 aw_max=0 bw_max=0
for task in $tasks; do
  "$bench" --suite --demos "$task" --n "$n" --seed "$seed" > "$work/demos.txt"
  for side in a b; do
    exe=$a
    [[ $side == b ]] && exe=$b
    mkdir -p "$work/$side"
    /usr/bin/time -f "%e %U %S" -o "$work/$side.time" \
      "$exe" induce --demos "$work/demos.txt" -o "$work/$side/induced.mpg" > /dev/null
  done
  read -r w1 u1 s1 < "$work/a.time"
  read -r w2 u2 s2 < "$work/b.time"
  c1=$(total "$u1" "$s1") c2=$(total "$u2" "$s2")
  identical=no
  cmp -s "$work/a/induced.mpg" "$work/b/induced.mpg" && identical=yes && same=$((same + 1))
  count=$((count + 1))
  echo "| $task | $w1 | $c1 | $w2 | $c2 | $identical |"
  aw=$(total "$aw" "$w1") ac=$(total "$ac" "$c1") bw=$(total "$bw" "$w2") bc=$(total "$bc" "$c2")
  aw_max=$(awk -v x="$aw_max" -v y="$w1" 'BEGIN { print (y > x) ? y : x }')
  bw_max=$(awk -v x="$bw_max" -v y="$w2" 'BEGIN { print (y > x) ? y : x }')
done
echo "| **total** ($count tasks, N = $n, seed $seed) | $aw | $ac | $bw | $bc | $same/$count |"
echo
echo "slowest wall: A $aw_max s, B $bw_max s"
echo "load after: $(uptime)"
