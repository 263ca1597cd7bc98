#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Output files through mpgc (tests/cli/, issue 27): `-o -` sends induce, fit and compile down a
# pipe to the next command (the command's own printout on stderr), `-o LINK` updates the link's
# target and keeps its mode, a FIFO reaches its reader, /dev/null and a link to
# /proc/self/fd/1 stay what they are, two outputs on stdout are a usage error, a folder is
# refused by name; and a demonstration word the library lacks stops `mpgc induce` at its
# position with a did-you-mean (--allow-unknown lets it through), as `mpgc parse` does for a word
# the grammar lacks. Usage: output_files.sh MPGC SOURCE_DIR
set -u
MPGC=$1; SRC=$2
. "$(dirname "$0")/common.sh"
TTT=$SRC/examples/tictactoe
G=$TTT/tictactoe.mpg; D=$TTT/demos.txt
SMALL=(--iterations 30 --chains 2 --seed 3 --threads 1)
cp "$TTT/tictactoe.promp.json" "$T/lib.json"
cd "$T" || exit 1

# induce -o -: the grammar alone on stdout, byte for byte what -o induced.mpg writes (the same
# name, and the library named from the same folder); the summary on stderr.
expect_exit 0 "$MPGC" induce --demos "$D" --library lib.json -o induced.mpg "${SMALL[@]}"
"$MPGC" induce --demos "$D" --library lib.json -o - "${SMALL[@]}" >piped.mpg 2>piped.err ||
  fail "induce -o - exited non-zero: $(cat piped.err)"
cmp -s piped.mpg induced.mpg || fail "induce -o - differs from -o induced.mpg"
grep -q '^-: [0-9]* rules' piped.err || fail "induce -o -: no summary on stderr: $(cat piped.err)"
# ... and pipes into the next command, which parses every demonstration with it.
"$MPGC" induce --demos "$D" -o - "${SMALL[@]}" 2>/dev/null |
  "$MPGC" parse /dev/stdin --demos "$D" >parse.out 2>parse.err ||
  fail "induce -o - | parse failed: $(head -c 300 parse.err)"
want=$(grep -cv '^\s*\(#\|$\)' "$D")
got=$(grep -c '^  log-likelihood -[0-9]' parse.out)
[ "$got" = "$want" ] || fail "parse of the piped grammar: $got lines for $want demonstrations"

# fit -o - | fmt: the canonical text of what fit -o FILE writes.
expect_exit 0 "$MPGC" fit "$G" --demos "$D" -o fitted.mpg
"$MPGC" fmt fitted.mpg >want.fmt
"$MPGC" fit "$G" --demos "$D" -o - 2>fit.err | "$MPGC" fmt /dev/stdin >got.fmt ||
  fail "fit -o - | fmt failed"
cmp -s got.fmt want.fmt || fail "fit -o - | fmt differs from fmt of fit -o FILE"
grep -q '^fit: ' fit.err || fail "fit -o -: its report is not on stderr"
"$MPGC" compile "$G" -o - >compiled.mpg 2>/dev/null
"$MPGC" compile "$G" >stdout.mpg
cmp -s compiled.mpg stdout.mpg || fail "compile -o - differs from compile to stdout"

# -o LINK: the link stays a link, its target gets the text and keeps its mode 0640.
mkdir -p real
echo old >real/target.mpg
chmod 0640 real/target.mpg
ln -s real/target.mpg link.mpg
expect_exit 0 "$MPGC" fit "$G" --demos "$D" -o link.mpg
[ -L link.mpg ] || fail "-o link.mpg replaced the link"
cmp -s real/target.mpg fitted.mpg || fail "-o link.mpg did not update the link's target"
[ "$(stat -c %a real/target.mpg)" = 640 ] || fail "mode $(stat -c %a real/target.mpg), wanted 640"
# A dangling link gets its target; a chain of links is followed to its end.
ln -s real/new.mpg dangling.mpg
ln -s link.mpg chain.mpg
expect_exit 0 "$MPGC" compile "$G" -o dangling.mpg
cmp -s real/new.mpg stdout.mpg || fail "-o dangling.mpg did not create the target"
expect_exit 0 "$MPGC" compile "$G" -o chain.mpg
cmp -s real/target.mpg stdout.mpg || fail "-o chain.mpg did not reach the end of the chain"

# A FIFO reaches its reader; /dev/null and a link to /proc/self/fd/1 stay as they are.
mkfifo pipe
cat pipe >from_fifo &
reader=$!
expect_exit 0 "$MPGC" compile "$G" -o pipe
wait "$reader"
cmp -s from_fifo stdout.mpg || fail "the FIFO's reader got something else"
[ -p pipe ] || fail "the FIFO was replaced"
expect_exit 0 "$MPGC" compile "$G" -o /dev/null
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
ln -s /proc/self/fd/1 my_stdout
"$MPGC" compile "$G" -o my_stdout >through_link.mpg
cmp -s through_link.mpg stdout.mpg || fail "-o LINK-TO-/proc/self/fd/1 did not write to stdout"
[ -L my_stdout ] || fail "the link to /proc/self/fd/1 was replaced"

# Two outputs on stdout: a usage error, nothing written. A folder is refused by its name.
expect_exit 2 "$MPGC" run "$G" --start home --target stone=pick_near --target field=place_right \
  --dot - --log -
grep -q -- '--dot and --log write to the standard output' "$T/err" || fail "two -: $(cat "$T/err")"
[ -s "$T/out" ] && fail "two -: something was printed on stdout"
mkdir -p folder
expect_exit 1 "$MPGC" fit "$G" --demos "$D" -o folder
grep -q "folder: cannot write: is a directory" "$T/err" || fail "folder: $(cat "$T/err")"

# Every output flag of every command: through a link (the link stays, its target gets the
# output and keeps its mode 0640) and to `-` (the output on stdout, no file named `-`).
RUN=(run "$G" --start home --target stone=pick_near --target field=place_right)
cases=(
  "mpg|compile $G -o @"
  "mpg|fit $G --demos $D -o @"
  "mpg|induce --demos $D -o @ ${SMALL[*]}"
  "csv|induce --demos $D -o trace_run.mpg --trace @ ${SMALL[*]}"
  "svg|induce --demos $D -o plot_run.mpg --plot @ ${SMALL[*]}"
  "json|promp learn $TTT/segments --categories $TTT/categories.json -o @"
  "svg|promp show lib.json --plot @"
  "svg|promp show lib.json --plot-psi @"
  "svg|promp connect lib.json --demos $D --plot @"
  "svg|parse $G --demos $D --plot @"
  "dot|${RUN[*]} --dot @"
  "svg|${RUN[*]} --plot-tree @"
  "html|${RUN[*]} --report @"
  "csv|${RUN[*]} --trajectory @"
  "svg|${RUN[*]} --plot @"
  "jsonl|${RUN[*]} --log @"
  "html|report --grammar $G -o @"
)
k=0
for c in "${cases[@]}"; do
  k=$((k + 1)); ext=${c%%|*}; args=${c#*|}
  echo old >"real/$k.$ext"
  chmod 0640 "real/$k.$ext"
  ln -s "real/$k.$ext" "out_$k.$ext"
  # shellcheck disable=SC2086  # the case's words are split on purpose
  "$MPGC" ${args//@/out_$k.$ext} >/dev/null 2>"err_$k" || fail "$args (link): $(head -c 300 "err_$k")"
  [ -L "out_$k.$ext" ] || fail "$args: the link was replaced"
  [ "$(cat "real/$k.$ext")" != old ] && [ -s "real/$k.$ext" ] || fail "$args: target not written"
  [ "$(stat -c %a "real/$k.$ext")" = 640 ] || fail "$args: mode $(stat -c %a "real/$k.$ext")"
  # shellcheck disable=SC2086
  "$MPGC" ${args//@/-} >"stdout_$k" 2>"err_$k" || fail "$args (-): $(head -c 300 "err_$k")"
  [ -s "stdout_$k" ] || fail "$args: nothing on stdout for -"
  [ "$ext" != svg ] || grep -q '<svg' "stdout_$k" || fail "$args: - is not SVG"
  [ -e ./- ] && { fail "$args: wrote a file named -"; rm -f ./-; }
done

# A misspelt demonstration word: an error at its file:line:col (the column found here from the
# text), a did-you-mean, exit 1 and no output file; --allow-unknown keeps the old behaviour.
sed '0,/place_right/s//place_rihgt/' "$D" >typo.txt
line=$(grep -n place_rihgt typo.txt | head -1 | cut -d: -f1)
col=$(($(sed -n "${line}p" typo.txt | awk '{ print index($0, "place_rihgt") }')))
expect_exit 1 "$MPGC" induce --demos typo.txt --library lib.json -o typo.mpg "${SMALL[@]}"
grep -q "^typo.txt:$line:$col: error: unknown primitive 'place_rihgt'" "$T/err" ||
  fail "induce typo: no error at typo.txt:$line:$col: $(head -c 400 "$T/err")"
grep -q "did you mean 'place_right'?" "$T/err" || fail "induce typo: no did-you-mean"
[ -e typo.mpg ] && fail "induce typo: the grammar was written"
expect_exit 1 "$MPGC" induce --from "$G" --demos typo.txt --library lib.json -o typo.mpg \
  "${SMALL[@]}"
grep -q "^typo.txt:$line:$col: error: unknown primitive 'place_rihgt'" "$T/err" ||
  fail "induce --from with a typo: $(head -c 400 "$T/err")"
[ -e typo.mpg ] && fail "induce --from with a typo: the grammar was written"
expect_exit 0 "$MPGC" induce --demos typo.txt --library lib.json -o typo.mpg "${SMALL[@]}" \
  --allow-unknown
grep -q "warning: terminal 'place_rihgt' is not in lib.json" "$T/err" ||
  fail "--allow-unknown: no warning: $(cat "$T/err")"
expect_exit 1 "$MPGC" parse "$G" --demos typo.txt
grep -q "^typo.txt:$line:$col: error: unknown terminal 'place_rihgt'; did you mean 'place_right'?" \
  "$T/err" || fail "parse typo: $(head -c 400 "$T/err")"

[ "$fails" = 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "output files: all passed"
