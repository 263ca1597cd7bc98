#!/usr/bin/env bash
# Regenerates the expected outputs of the golden tests from the current mpgc. Review the diff.
set -eu
cd "$(dirname "$0")/.."
bash tests/golden/run.sh "${1:-build/tools/mpgc}" --update "${2:-}"
