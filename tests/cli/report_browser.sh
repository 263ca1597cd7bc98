#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The HTML report as a person sees it (issue 14): `mpgc report` for tic-tac-toe with every part
# (the grammar, its library, the demonstrations, a run and an induction), opened in Debian's
# headless Chromium. The page must load without a console message (Chromium logs every console
# message and uncaught error as a CONSOLE line with --enable-logging), its self-check
# (report/html.hpp) must count every figure of the page with a non-empty bounding box, and the
# screenshot Chromium takes must be a non-blank PNG (png_check.py; docs/figures/report.png is
# the committed one, made by scripts/figures.sh). The page as a user sees it (issue 27): a copy
# with report_geometry.js injected is laid out at 1280 px wide and report_geometry.py checks the
# measurements it writes into the DOM: the summary above the fold (900 px), a table of contents
# linking every section, every figure's text at least 10 px high, no visible self-check line and
# the induced grammar's download. The recordings page (`--recordings`) loads the same way, every
# figure drawn. Skipped (exit 77) only when chromium is not installed; CI
# installs it.
# Usage: report_browser.sh MPGC SOURCE_DIR WORK_DIR
set -euo pipefail
mpgc=$1 root=$2 work=$3
chromium=${MPG_CHROMIUM:-/usr/bin/chromium}
if [[ ! -x $chromium ]]; then
  echo "SKIPPED: $chromium not found; install Debian's chromium (scripts/install-deps.sh) to run this test"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
page=$work/report.html
ex=$root/examples/tictactoe
"$mpgc" report -o "$page" --grammar "$ex/tictactoe.mpg" --library "$ex/tictactoe.promp.json" \
  --demos "$ex/demos.txt" --start home --target stone=pick_far --target field=place_left \
  --induce --chains 2 --iterations 200
# The figures: the library (Fig. 5), psi_vel and the overlap (Fig. 6); the Viterbi tree of a
# demonstration; the run's tree and trajectory; the induction's posteriors (Fig. 8).
expected=7
found=$(grep -o '<figure class="mpg-figure">' "$page" | wc -l)
[[ $found -eq $expected ]] || { echo "FAIL: $found figures in $page, expected $expected"; exit 1; }
for section in grammar library demos run induction; do
  grep -q "<details open id=\"$section\">" "$page" || { echo "FAIL: no $section section in $page"; exit 1; }
done
browse() {  # URL ARGS...: one headless load at 1280 px wide, its console on stderr
  local url=$1; shift
  timeout 60 "$chromium" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$work/profile" --enable-logging=stderr --v=0 "$@" "$url"
}
check=""
check_loaded() {  # PAGE LOG DOM FIGURES: no console message in LOG; DOM's self-check drew FIGURES
  if grep -q ':CONSOLE' "$2"; then
    echo "FAIL: console messages while loading $1:"
    grep ':CONSOLE' "$2"
    exit 1
  fi
  check=$(grep -o '<p id="mpg-selfcheck"[^>]*>[^<]*' "$3" || true)
  local want="data-figures=\"$4\" data-empty=\"0\" data-errors=\"0\""
  if [[ $check != *"$want"* ]]; then
    echo "FAIL: $1's self-check says '${check:-nothing (the script did not run)}', expected $want"
    exit 1
  fi
}
# The page as laid out at 1280 px wide: a copy beside it (same folder) with the measuring script;
# its DOM also holds the page's own self-check. The screenshot is of the page itself.
geometry=$work/geometry.html
{
  sed 's|</body>||; s|</html>||' "$page"
  printf '<script>\n'
  cat "$root/tests/cli/report_geometry.js"
  printf '</script>\n</body>\n</html>\n'
} > "$geometry"
browse "file://$geometry" --window-size=1280,900 --dump-dom > "$work/dom.html" 2> "$work/chromium.log"
browse "file://$page" --window-size=1280,1500 --screenshot="$work/report.png" > /dev/null \
  2>> "$work/chromium.log"
/usr/bin/python3 "$root/tests/cli/report_geometry.py" "$work/dom.html" 900 10 ||
  { echo "FAIL: the page as a user sees it (above)"; exit 1; }
check_loaded "$page" "$work/chromium.log" "$work/dom.html" "$expected"
[[ -s $work/report.png ]] || { echo "FAIL: Chromium wrote no screenshot"; exit 1; }
/usr/bin/python3 "$root/tests/cli/png_check.py" "$work/report.png"
echo "ok: $page loaded in $chromium without console messages; self-check: ${check#*hidden=\"\" }"

# The recordings page (issue 28 item 5): tic-tac-toe's 16 recordings segmented in the report,
# one figure per recording beside the learned library's. It loads without a console message and
# its self-check finds every figure of the page drawn.
recordings=$work/recordings.html
"$mpgc" report -o "$recordings" --recordings "$ex"/recordings/turn_*.csv > /dev/null
n_recordings=$(ls "$ex"/recordings/turn_*.csv | wc -l)
figures=$(grep -o '<figure class="mpg-figure">' "$recordings" | wc -l)
[[ $figures -gt $n_recordings ]] ||
  { echo "FAIL: $figures figures in $recordings, expected the $n_recordings recordings' and the library's"; exit 1; }
browse "file://$recordings" --window-size=1280,900 --dump-dom > "$work/recordings_dom.html" \
  2> "$work/recordings.log"
check_loaded "$recordings" "$work/recordings.log" "$work/recordings_dom.html" "$figures"
echo "ok: $recordings ($figures figures, $(($(stat -c %s "$recordings") / 1024)) KiB) loaded without console messages"
