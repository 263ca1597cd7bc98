#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs, builds and runs every test twice: a Release build with -Wall -Wextra -Werror, then an
# ASan+UBSan build. After the Release build, clang-format and clang-tidy (scripts/lint.sh) on its
# translation units. Both builds through ctest (Catch2 unit tests with the statistical ones among
# them, golden, CLI, docs, LSP, Python and install tests; the sanitizer build leaves out the
# unit tests tagged [quality], rates measured over many runs, see add_mpg_test), then the fuzz
# targets for 60 s each.
# Each step prints its wall time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
step() {
  local start=$SECONDS
  "$@"
  echo "test.sh: $* took $((SECONDS - start)) s"
}
step bash scripts/install-deps.sh
step bash scripts/install-editor-deps.sh
jobs=$(nproc)
step bash scripts/build.sh build release
step bash scripts/lint.sh build
step ctest --test-dir build --output-on-failure -j "$jobs"
step bash scripts/build.sh build-sanitize sanitize
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp":print_suppressions=0 \
  step ctest --test-dir build-sanitize --output-on-failure -j "$jobs"
# The libFuzzer targets of tests/fuzz, 60 s each, all at once (clang build in build-fuzz/).
MPG_FUZZ_JOBS=5 step bash scripts/fuzz.sh 60
