#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Self-test of scripts/lint.sh (ctest lint_selftest): it passes a clean file and fails a
# misformatted one and one with a naming violation, as the main file of a unit and as a source
# of the repository included by a unity batch. Usage: selftest.sh REPO_ROOT WORK_DIR
set -euo pipefail
root=$1
work=$2
rm -rf "$work"
mkdir -p "$work/db"
fixtures="$root/tests/lint"
# The fixtures end in .in so that the tree-wide format check does not see them.
for f in clean misformatted bad_names; do cp "$fixtures/$f.cpp.in" "$work/$f.cpp"; done
cp "$root/.clang-format" "$work/"
lint="$root/scripts/lint.sh"
fail() {
  echo "lint_selftest: $*" >&2
  exit 1
}

# Expects `lint.sh ARGS...` to fail and its stderr to contain every PATTERN after `--`.
expect_failure() {
  local args=() patterns=()
  while [ "$1" != "--" ]; do args+=("$1"); shift; done
  shift
  patterns=("$@")
  if bash "$lint" "${args[@]}" > "$work/out" 2> "$work/err"; then
    fail "lint.sh ${args[*]} passed, expected a failure"
  fi
  local p
  for p in "${patterns[@]}"; do
    grep -qF -- "$p" "$work/err" || fail "lint.sh ${args[*]}: no '$p' in: $(cat "$work/err")"
  done
}

# A compile_commands.json in $work/db with one entry per FILE.
database() {
  /usr/bin/python3 -c 'import json, sys
d, files = sys.argv[1], sys.argv[2:]
json.dump([{"directory": d, "file": f, "command": "c++ -std=c++20 -c " + f} for f in files],
          open(d + "/compile_commands.json", "w"))' "$work/db" "$@"
}

bash "$lint" format "$work/clean.cpp" "$work/bad_names.cpp" > /dev/null ||
  fail "clang-format rejects a clean file"
expect_failure format "$work/clean.cpp" "$work/misformatted.cpp" -- \
  "$work/misformatted.cpp is not clang-format clean" "1 of 2 files"

database "$work/clean.cpp"
bash "$lint" tidy "$work/db" > /dev/null || fail "clang-tidy rejects the clean file"
database "$work/clean.cpp" "$work/bad_names.cpp"
expect_failure tidy "$work/db" -- \
  "bad_names.cpp:6:13: error: invalid case style for variable 'TwiceX'" \
  "1 of 2 translation units have findings"

# A unity batch in the build folder that includes the repository's own source: the header filter
# must report it.
printf '#include "%s"\n' "$fixtures/bad_names.cpp.in" > "$work/unity_0_cxx.cxx"
database "$work/unity_0_cxx.cxx"
expect_failure tidy "$work/db" -- "tests/lint/bad_names.cpp.in:6:13" "readability-identifier-naming"
echo "lint_selftest: passed"
