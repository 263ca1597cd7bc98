#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Remakes docs/figures/ from the bundled examples with mpgc itself (issue 14): per example task
# the library (mean ± 2σ per DOF), psi_vel against the thresholds and the overlap heat map; for
# tic-tac-toe also a run (trajectory and parse tree), a demonstration's Viterbi tree and the
# induction posteriors; and one reference PNG per figure kind (tictactoe_*.png, used in
# docs/tutorial.md), and report.png, the page of `mpgc report` as headless Chromium shows it,
# and recording.png, one recording with its segments as `mpgc report --recordings` draws it.
# Usage: scripts/figures.sh [BUILD_DIR] (default build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=${1:-build}
mpgc=$build/tools/mpgc
[[ -x $mpgc ]] || { echo "figures.sh: $mpgc not found; build first (scripts/build.sh)" >&2; exit 1; }
out=docs/figures
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for task in tictactoe assembly; do
  lib=examples/$task/$task.promp.json
  $mpgc promp show "$lib" --plot "$out/${task}_library.svg" --plot-psi "$out/${task}_psi_vel.svg" >/dev/null
  $mpgc promp connect "$lib" --demos "examples/$task/demos.txt" --plot "$out/${task}_overlap.svg" >/dev/null
done
lib=examples/tictactoe/tictactoe.promp.json
$mpgc promp show "$lib" --plot "$out/tictactoe_library.png" --plot-psi "$out/tictactoe_psi_vel.png" >/dev/null
$mpgc promp connect "$lib" --demos examples/tictactoe/demos.txt --plot "$out/tictactoe_overlap.png" >/dev/null
run=(run examples/tictactoe/tictactoe.mpg --start home --target stone=pick_far --target field=place_left --seed 0)
$mpgc "${run[@]}" --plot "$out/tictactoe_run.svg" --plot-tree "$out/tictactoe_run_tree.svg" >/dev/null
$mpgc "${run[@]}" --plot "$out/tictactoe_run.png" --plot-tree "$out/tictactoe_run_tree.png" >/dev/null
# The report of everything (docs/report.md), as tests/cli/report_browser.sh makes it, written
# into the build folder, from the repository's root, so that the paths it shows are relative.
page=$(cd "$build" && pwd)/report.html
$mpgc report -o "$build/report.html" --grammar examples/tictactoe/tictactoe.mpg --library "$lib" \
  --demos examples/tictactoe/demos.txt --start home --target stone=pick_far \
  --target field=place_left --induce --chains 2 --iterations 200 >/dev/null
for ext in svg png; do
  $mpgc parse examples/tictactoe/tictactoe.mpg --demos examples/tictactoe/demos.txt --summary \
    --plot "$out/tictactoe_parse_tree.$ext" >/dev/null
  $mpgc induce --demos examples/tictactoe/demos.txt --library "$lib" --chains 2 --iterations 200 \
    --seed 1 -o "$tmp/induced.mpg" --plot "$out/tictactoe_induce.$ext" >/dev/null 2>&1
done
if [[ -x /usr/bin/chromium ]]; then
  /usr/bin/chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$tmp/profile" --window-size=1280,1500 \
    --screenshot="$root/$out/report.png" "file://$page" >/dev/null 2>&1
else
  echo "figures.sh: /usr/bin/chromium not found; $out/report.png not remade" >&2
fi
# One recording of tutorial section 6 with its segments (docs/report.md, `mpgc report
# --recordings`): the first figure of the page's recordings section, alone on a page.
$mpgc segment examples/tictactoe/recordings/*.csv --basis 8 \
  --categories examples/tictactoe/categories.json -o "$tmp/seg" 2>/dev/null
$mpgc report -o "$tmp/recordings.html" --recordings examples/tictactoe/recordings/*.csv \
  --segmentation "$tmp/seg/segmentation.json" >/dev/null
size=$(/usr/bin/python3 - "$tmp/recordings.html" "$tmp/recording.html" <<'PY'
import re, sys
page = open(sys.argv[1]).read()
svg = re.search(r"<svg.*?</svg>", page[page.index('id="recordings"'):], re.S).group(0)
w, h = (float(re.search(k + r'="([0-9.]+)pt"', svg).group(1)) for k in ("width", "height"))
open(sys.argv[2], "w").write('<html><body style="margin:0">' + svg + "</body></html>")
print(f"{round(w * 4 / 3)},{round(h * 4 / 3)}")  # pt -> CSS px
PY
)
if [[ -x /usr/bin/chromium ]]; then
  /usr/bin/chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$tmp/profile" --window-size="$size" \
    --screenshot="$root/$out/recording.png" "file://$tmp/recording.html" >/dev/null 2>&1
fi
echo "figures.sh: wrote $(ls "$out" | wc -l) figures in $out"
