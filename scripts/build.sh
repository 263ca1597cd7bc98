#!/usr/bin/env bash
# Configures and builds one flavour of mpg. Usage: build.sh DIR [release|sanitize|debug]
set -euo pipefail
dir=${1:-build}
flavour=${2:-release}
root=$(cd "$(dirname "$0")/.." && pwd)
case "$flavour" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release -DMPG_WERROR=ON) ;;
  # Benchmarks are built (and warning-checked) in the release flavour only.
  sanitize) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMPG_WERROR=ON -DMPG_SANITIZE=ON -DMPG_BUILD_BENCH=OFF) ;;
  debug) flags=(-DCMAKE_BUILD_TYPE=Debug) ;;
  *) echo "unknown flavour '$flavour'" >&2; exit 2 ;;
esac
cmake -S "$root" -B "$dir" -G Ninja "${flags[@]}" > /dev/null
cmake --build "$dir" -j "$(nproc)"
