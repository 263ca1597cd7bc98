#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The plotting libraries are loaded only for a figure (tests/cli/, issue 12): mpgc does not
# link cairo or Graphviz (no DT_NEEDED), `check`, `compile`, `parse`, `fit` and `run` without a
# figure map neither (the dynamic loader's LD_DEBUG=files trace), and `parse --plot`,
# `run --plot-tree` and `run --plot` load libgvc or libcairo and write their figures.
# Usage: plot_libraries.sh MPGC SOURCE_DIR
set -u
MPGC=$1
EX=$2/examples/tictactoe
. "$(dirname "$0")/common.sh"
G=$EX/tictactoe.mpg
L=$EX/tictactoe.promp.json
D=$EX/demos.txt
RUN=(--start home --target stone=pick_far --target field=place_left)
PLOTLIBS='lib(cairo|gvc|cgraph|X11|fontconfig)\.so'

needed=$(readelf -d "$MPGC" | grep NEEDED)
grep -Eq "$PLOTLIBS" <<< "$needed" && fail "mpgc links a plotting library: $needed"

# loaded NAME EXIT CMD...: runs CMD under LD_DEBUG=files (the loader's trace in $T/err), checks
# its exit code, and prints the plotting libraries the trace shows opened.
loaded() {
  local name=$1 want=$2; shift 2
  LD_DEBUG=files expect_exit "$want" "$@"
  grep -Eo "file=[^ ]*$PLOTLIBS[^ ]*" "$T/err" | sort -u | tr '\n' ' '
}
for args in "check $G" "compile $G -o $T/g.json" "parse $G --demos $D --summary" \
            "fit $EX/table2.mpg --demos $D -o $T/fit.mpg" "run $G --library $L ${RUN[*]}"; do
  # shellcheck disable=SC2086  # the command's words
  got=$(loaded "$args" 0 "$MPGC" $args)
  [ -z "$got" ] || fail "mpgc $args loaded $got"
done
grep -q 'file=libc.so.6' "$T/err" || fail "LD_DEBUG=files shows no libc: the trace is not read"

got=$(loaded parse 0 "$MPGC" parse "$G" --demos "$D" --summary --plot "$T/tree.svg")
grep -q 'libgvc' <<< "$got" || fail "parse --plot did not load libgvc ($got)"
grep -q '<svg' "$T/tree.svg" || fail "parse --plot wrote no SVG"
got=$(loaded run 0 "$MPGC" run "$G" --library "$L" "${RUN[@]}" --plot "$T/run.png" \
        --plot-tree "$T/tree.png")
grep -q 'libcairo' <<< "$got" || fail "run --plot did not load libcairo ($got)"
grep -q 'libgvc' <<< "$got" || fail "run --plot-tree did not load libgvc ($got)"
for f in run tree; do
  [ "$(head -c 8 "$T/$f.png" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] ||
    fail "$f.png is not a PNG"
done
echo "plot_libraries: $fails failed"
[ "$fails" = 0 ]
