#!/usr/bin/env bash
# The main job on the bundled examples: install, build, then check and format the tic-tac-toe
# grammar and show what `use sequencing` turns it into.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
bash scripts/build.sh build release
mpgc=build/tools/mpgc
echo "== mpgc check examples/*/*.mpg"
$mpgc check examples/*/*.mpg && echo "all examples check"
echo "== mpgc fmt --check examples/*/*.mpg"
$mpgc fmt --check examples/*/*.mpg && echo "all examples are in canonical form"
echo "== mpgc fmt examples/tictactoe/tictactoe.mpg"
$mpgc fmt examples/tictactoe/tictactoe.mpg
echo "== mpgc compile --expand examples/tictactoe/tictactoe.mpg (first production)"
$mpgc compile --expand examples/tictactoe/tictactoe.mpg | sed -n '/^START ->/,/^MOVE ->/p'
