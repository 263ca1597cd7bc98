#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# CLI tests of `mpgc report` and `parse --plot-demo` (tests/cli/, issue 14): exit codes (0 ok,
# 1 a file that does not load, 2 usage, 3 an unsatisfiable run) with nothing written on failure
# and an existing output left as it was; one section per part given and none for a part left
# out; the numbers against closed forms from the grammar's probabilities; failed parses listed
# at their line and column; every grammar link lands on a node of a tree; `run --report` the
# same page writer; the induction as `mpgc induce` finds it; the same bytes twice; the summary,
# the contents and the distinct demonstrations with their counts; the induced grammar as shown
# passes `mpgc check` and runs (issue 27).
# Usage: report_cli.sh MPGC SOURCE_DIR
set -u
MPGC=$1
EX=$2/examples/tictactoe
. "$(dirname "$0")/common.sh"
# sections FILE: the ids of its <details>, space separated; figures FILE: how many figures.
sections() { grep -o '<details open id="[a-z]*">' "$1" | sed 's/.*id="\([a-z]*\)".*/\1/' | tr '\n' ' '; }
figures() { grep -o '<figure class="mpg-figure">' "$1" | wc -l; }
G=$EX/tictactoe.mpg
L=$EX/tictactoe.promp.json
D=$EX/demos.txt
RUN=(--start home --target stone=pick_far --target field=place_left)

# --- parse --plot-demo N outside 1..15: usage error, before any parse, no figure -------------
for n in 0 16; do
  expect_exit 2 "$MPGC" parse "$G" --demos "$D" --plot "$T/tree.svg" --plot-demo $n
  grep -q "plot-demo $n: .* has demonstrations 1 to 15" "$T/err" || fail "--plot-demo $n: $(cat "$T/err")"
  [ -e "$T/tree.svg" ] && fail "--plot-demo $n wrote a figure"
done
expect_exit 0 "$MPGC" parse "$G" --demos "$D" --summary --plot "$T/tree.svg" --plot-demo 15
[ -s "$T/tree.svg" ] || fail "--plot-demo 15 wrote no figure"

# --- report: usage errors (2), files that do not load (1), an unsatisfiable run (3) ----------
echo "old" > "$T/keep.html"
expect_exit 2 "$MPGC" report -o "$T/keep.html"
expect_exit 2 "$MPGC" report -o "$T/keep.html" --library "$L" --run
expect_exit 2 "$MPGC" report -o "$T/keep.html" --grammar "$G" --induce
expect_exit 2 "$MPGC" report -o "$T/keep.html" --grammar "$G" --demos "$D" --demo 16
grep -q "demo 16: .* has demonstrations 1 to 15" "$T/err" || fail "--demo 16: $(cat "$T/err")"
expect_exit 2 "$MPGC" report -o "$T/keep.html" --demos "$D" --induce --prior none
expect_exit 2 "$MPGC" report -o "$T/keep.html" --grammar "$G" --start 1,2
expect_exit 1 "$MPGC" report -o "$T/keep.html" --grammar "$T/missing.mpg"
expect_exit 1 "$MPGC" report -o "$T/keep.html" --library "$T/missing.json"
expect_exit 1 "$MPGC" report -o "$T/keep.html" --grammar "$G" --library "$T/missing.json"
expect_exit 1 "$MPGC" report -o "$T/keep.html" --grammar "$G" --demos "$T/missing.txt"
printf 'pick_far close place_left open home\npick_far wave home\n' > "$T/unknown.txt"
expect_exit 1 "$MPGC" report -o "$T/keep.html" --grammar "$G" --demos "$T/unknown.txt"
grep -q "unknown.txt:2:10" "$T/err" || fail "an unknown word is not reported at its position: $(cat "$T/err")"
expect_exit 3 "$MPGC" report -o "$T/keep.html" --grammar "$G" --start home --target stone=pick_far \
  --target field=2.5,0.3,0,-1.5,0,1.8,0.8,0.8
grep -q "no sequence satisfies the targets" "$T/err" || fail "exit 3 without the reason: $(cat "$T/err")"
[ "$(cat "$T/keep.html")" = "old" ] || fail "a failed report changed its output"
# An explicitly chosen demonstration outside the language has no tree: an error.
printf 'pick_far close place_right open home\npick_far close place_left home\n' > "$T/bad.txt"
expect_exit 1 "$MPGC" report -o "$T/keep.html" --grammar "$G" --demos "$T/bad.txt" --demo 2
[ "$(cat "$T/keep.html")" = "old" ] || fail "a failed report changed its output"

# --- one section per part given --------------------------------------------------------------
check_parts() {  # WANT_SECTIONS WANT_FIGURES ARGS...
  local want=$1 nfig=$2; shift 2
  rm -f "$T/p.html"
  expect_exit 0 "$MPGC" report -o "$T/p.html" "$@"
  [ "$(sections "$T/p.html")" = "$want" ] || fail "$*: sections '$(sections "$T/p.html")', wanted '$want'"
  [ "$(figures "$T/p.html")" = "$nfig" ] || fail "$*: $(figures "$T/p.html") figures, wanted $nfig"
}
check_parts "library " 2 --library "$L"
check_parts "demos " 0 --demos "$D"
check_parts "library demos " 3 --library "$L" --demos "$D"
# The grammar names its library, so the library comes with it.
check_parts "grammar library " 2 --grammar "$G"
check_parts "grammar library demos " 4 --grammar "$G" --demos "$D"
check_parts "grammar library run " 4 --grammar "$G" "${RUN[@]}"
check_parts "demos induction " 1 --demos "$D" --induce --chains 1 --iterations 30
# `run --report` is the same writer: grammar, library and run.
expect_exit 0 "$MPGC" run "$G" "${RUN[@]}" --report "$T/run.html"
[ "$(sections "$T/run.html")" = "grammar library run " ] || fail "run --report: sections '$(sections "$T/run.html")'"
[ "$(figures "$T/run.html")" = 4 ] || fail "run --report: $(figures "$T/run.html") figures, wanted 4"

# --- the numbers against closed forms --------------------------------------------------------
# START -> MOVE (1); MOVE -> pick_near TO (0.4) | pick_far TO (0.6); TO -> LEFT home (0.47) |
# RIGHT home (0.53): p(pick_X close place_Y open home) = p(pick_X) p(Y).
expect_exit 0 "$MPGC" report -o "$T/full.html" --grammar "$G" --demos "$D" "${RUN[@]}"
want_total=$(awk '/^pick/ { p = ($1 == "pick_far" ? 0.6 : 0.4) * ($3 == "place_left" ? 0.47 : 0.53);
                             s += log(p) } END { printf "%.6f", s }' "$D")
got_total=$(sed -n 's/.*ln p(D|G) = \(-[0-9.]*\) nats (the sum.*/\1/p' "$T/full.html")
near "$got_total" "$want_total" 1e-5 || fail "ln p(D|G) = '$got_total', closed form $want_total"
# One row per distinct demonstration with its count and lines, the most frequent first:
# pick_near close place_right open home has ln(0.4 * 0.53).
demo_lines() { grep -v '^#' "$D" | grep -v '^ *$'; }
want_rows=$(demo_lines | sort -u | wc -l)
got_rows=$(grep -c '^<tr><td class="n">[0-9]*</td><td class="n">[0-9]*</td><td>[0-9, ]*</td>' "$T/full.html")
[ "$got_rows" = "$want_rows" ] || fail "$got_rows demonstration rows, wanted $want_rows distinct"
seq6="pick_near close place_right open home"
want_count=$(demo_lines | grep -cx "$seq6")
want_where=$(grep -nx "$seq6" "$D" | cut -d: -f1 | paste -sd, | sed 's/,/, /g')
want6=$(awk 'BEGIN { printf "%.4f", log(0.4 * 0.53) }')
row6=$(grep -F "<td>$seq6</td>" "$T/full.html" | head -1)
[[ $row6 == *"<td class=\"n\">$want_count</td><td>$want_where</td>"* ]] ||
  fail "the row of '$seq6' lacks count $want_count on lines $want_where: $row6"
[[ $row6 == *"<td class=\"n\">$want6</td>"* ]] || fail "the row of '$seq6' lacks ln p = $want6: $row6"
most=$(demo_lines | sort | uniq -c | sort -k1,1nr | head -1 | awk '{ print $1 }')
first=$(grep -o '^<tr><td class="n">1</td><td class="n">[0-9]*</td>' "$T/full.html" | sed 's/.*"n">//; s/<.*//')
[ "$first" = "$most" ] || fail "the first row has count $first, the most frequent demonstration $most"
# The summary at the top: the run's sequence and ln p(D|G), then contents linking every section.
summary=$(sed -n '/<section id="summary">/,/<\/section>/p' "$T/full.html")
[[ $summary == *"<b>pick_far close place_left open home</b>"* ]] || fail "the summary lacks the run: $summary"
[[ $summary == *"$want_total nats"* ]] || fail "the summary lacks ln p(D|G) = $want_total: $summary"
toc=$(grep -o '<nav id="contents">.*</nav>' "$T/full.html" | grep -o 'href="#[a-z]*"' | sed 's/href="#//; s/"//' | tr '\n' ' ')
[ "$toc" = "$(sections "$T/full.html")" ] || fail "contents '$toc', sections '$(sections "$T/full.html")'"
grep -q 'figures [0-9]*, empty' "$T/full.html" && fail "the page shows the self-check line"
# The run: pick_far ... place_left, ln p(tree) = ln(0.6 * 0.47).
want_run=$(awk 'BEGIN { printf "%.6f", log(0.6 * 0.47) }')
grep -q "ln p(tree) = $want_run nats" "$T/full.html" || fail "the run's ln p(tree) is not $want_run"
grep -q "stone at phase 1.00" "$T/full.html" || fail "the run does not say where 'stone' was traversed"
# Every grammar link lands on an element of the page (a node of the run's tree).
links=$(grep -o '<a class="nt" href="#[^"]*"' "$T/full.html" | sed 's/.*href="#//; s/"$//' | sort -u)
[ -n "$links" ] || fail "the grammar links to no tree node"
for id in $links; do
  grep -q "id=\"$id\"" "$T/full.html" || fail "link #$id has no element"
done
# Failed parses at their line and column: line 2 stops at 'home' (column 31), terminal 4.
expect_exit 0 "$MPGC" report -o "$T/bad.html" --grammar "$G" --demos "$T/bad.txt"
col=$(awk 'NR == 2 { print index($0, "home") }' "$T/bad.txt")
grep -q "bad.txt:2:$col: demonstration 2 is not in the language: no derivation continues with 'home' (terminal 4)" \
  "$T/bad.html" || fail "the failed parse of line 2 is not listed at 2:$col"
grep -q "1 of 2 demonstrations are not in the language" "$T/bad.html" || fail "failed parses not counted"
grep -q "ln p(D|G) = −∞" "$T/bad.html" || fail "ln p(D|G) of a corpus with a failed parse is not −∞"

# --- the induction is what `mpgc induce` finds; the page is deterministic --------------------
IND=(--chains 2 --iterations 100)
expect_exit 0 "$MPGC" report -o "$T/ind.html" --demos "$D" --library "$L" --induce "${IND[@]}" --induce-seed 3
expect_exit 0 "$MPGC" induce --demos "$D" --library "$L" "${IND[@]}" --seed 3 -o "$T/ind.mpg" --json
ll=$(json_num log_likelihood)
got_ll=$(sed -n 's/.*Induced from .*ln p(D|G) = \(-[0-9.]*\) nats.*/\1/p' "$T/ind.html")
near "$got_ll" "$ll" 1e-5 || fail "induction ln p(D|G) '$got_ll', mpgc induce says $ll"
# The chosen grammar's productions, as `induce` writes them, are in the page's text.
sed 's/<[^>]*>//g; s/&gt;/>/g; s/&lt;/</g; s/&quot;/"/g; s/&amp;/\&/g' "$T/ind.html" > "$T/ind.txt"
grep -- '->' "$T/ind.mpg" | while IFS= read -r prod; do
  grep -qF -- "$prod" "$T/ind.txt" || echo "missing: $prod"
done > "$T/missing"
[ -s "$T/missing" ] && fail "the page's chosen grammar differs from induce's: $(cat "$T/missing")"
# The induced grammar as shown (and as offered for download) is a program: it passes `mpgc
# check` and, with the keywords of --grammar's terminals, runs for the targets the grammar runs
# for; --keyword gives keywords without a grammar.
shown() {  # PAGE OUT.mpg: the text of the page's induced grammar
  sed -n '/<pre class="grammar" id="induced-grammar">/,/<\/pre>/p' "$1" |
    sed 's/<[^>]*>//g; s/&gt;/>/g; s/&lt;/</g; s/&quot;/"/g; s/&amp;/\&/g' > "$2"
}
expect_exit 0 "$MPGC" report -o "$T/kw.html" --grammar "$G" --demos "$D" --induce "${IND[@]}"
shown "$T/kw.html" "$T/tictactoe_induced.mpg"
grep -q '^grammar tictactoe_induced$' "$T/tictactoe_induced.mpg" || fail "the induced grammar is not named tictactoe_induced: $(head -3 "$T/tictactoe_induced.mpg")"
grep -q 'download="tictactoe_induced.mpg"' "$T/kw.html" || fail "no download named tictactoe_induced.mpg"
grep -q '<summary>Induced grammar tictactoe_induced</summary>' "$T/kw.html" || fail "the induction section's title"
for t in pick_near pick_far place_left place_right; do
  grep -q "^terminal .*$t.*keywords" "$T/tictactoe_induced.mpg" || fail "$t lost its keywords: $(grep terminal "$T/tictactoe_induced.mpg")"
done
expect_exit 0 "$MPGC" check "$T/tictactoe_induced.mpg"
expect_exit 0 "$MPGC" run "$T/tictactoe_induced.mpg" "${RUN[@]}"
grep -q 'pick_far close place_left open home' "$T/out" || fail "the induced grammar's run: $(head -3 "$T/out")"
expect_exit 0 "$MPGC" report -o "$T/kw2.html" --demos "$D" --library "$L" --induce "${IND[@]}" \
  --keyword pick_far=stone --keyword pick_near=stone --keyword place_left=field --keyword place_right=field
shown "$T/kw2.html" "$T/demos_induced.mpg"
expect_exit 0 "$MPGC" check "$T/demos_induced.mpg"
expect_exit 0 "$MPGC" run "$T/demos_induced.mpg" "${RUN[@]}"
expect_exit 2 "$MPGC" report -o "$T/keep.html" --demos "$D" --library "$L" --induce --keyword wave=stone
grep -q "'wave' is not a terminal of the demonstrations" "$T/err" || fail "--keyword wave: $(cat "$T/err")"
expect_exit 2 "$MPGC" report -o "$T/keep.html" --demos "$D" --library "$L" --keyword pick_far=stone
[ "$(cat "$T/keep.html")" = "old" ] || fail "a failed report changed its output"
cp "$T/ind.html" "$T/ind1.html"
expect_exit 0 "$MPGC" report -o "$T/ind.html" --demos "$D" --library "$L" --induce "${IND[@]}" --induce-seed 3
cmp -s "$T/ind.html" "$T/ind1.html" || fail "two reports of the same inputs differ"

[ $fails -eq 0 ] && echo "ok: report_cli" || { echo "$fails failure(s)"; exit 1; }
