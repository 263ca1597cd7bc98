#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The static checks CI runs after the release build: clang-format (.clang-format) on every tracked
# C++ file, then clang-tidy (.clang-tidy) on every translation unit of a build's
# compile_commands.json. Any finding fails (exit 1).
#   lint.sh [BUILD_DIR]        both (BUILD_DIR defaults to build)
#   lint.sh format [FILE...]   clang-format only: the tracked files, or the FILEs
#   lint.sh tidy [BUILD_DIR [REGEX]]  clang-tidy only, on the units whose path matches REGEX
# In a unity build (CI's release build) the translation units are the unity batches, so each
# batch parses Eigen, fmt and PEGTL once for up to 8 sources; the header filter then reports the
# included sources of the repository (never the build folder or system headers).
# MPG_LINT_JOBS sets the parallel clang-tidy runs (default: nproc).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
clang_format=${CLANG_FORMAT:-clang-format}
clang_tidy=${CLANG_TIDY:-clang-tidy}

# Prints the files clang-format would change, and the first lines of each diff; fails if any.
check_format() {
  local files=("$@")
  if [ ${#files[@]} -eq 0 ]; then
    mapfile -t files < <(git -C "$root" ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc' '*.cxx' |
                         sed "s|^|$root/|")
  fi
  local log
  log=$(mktemp)
  if "$clang_format" --dry-run -Werror "${files[@]}" > /dev/null 2> "$log"; then
    rm -f "$log"
    echo "lint: clang-format: ${#files[@]} files clean"
    return 0
  fi
  local bad=() f
  mapfile -t bad < <(sed -nE 's/^(.*):[0-9]+:[0-9]+: error: .*/\1/p' "$log" | sort -u)
  if [ ${#bad[@]} -eq 0 ]; then cat "$log" >&2; fi
  rm -f "$log"
  for f in "${bad[@]}"; do
    echo "lint: $f is not clang-format clean:" >&2
    "$clang_format" "$f" | diff -u "$f" - | head -20 >&2 || true
  done
  echo "lint: ${#bad[@]} of ${#files[@]} files need 'clang-format -i FILE'" >&2
  return 1
}

# Runs clang-tidy on each translation unit of BUILD_DIR/compile_commands.json, MPG_LINT_JOBS at a
# time; prints the findings of each failing unit and fails if any unit has one.
check_tidy() {
  local build=$1 only=${2:-.}
  local db="$build/compile_commands.json"
  if [ ! -f "$db" ]; then
    echo "lint: $db not found (configure with CMAKE_EXPORT_COMPILE_COMMANDS, and build)" >&2
    return 1
  fi
  local out
  out=$(mktemp -d)
  trap 'rm -rf "$out"' RETURN
  # Every unit but Catch2's main (one #define and Catch2: 29 s of clang-tidy for no code of ours).
  /usr/bin/python3 -c 'import json, sys
for e in json.load(open(sys.argv[1])): print(e["file"])' "$db" | { grep -E "$only" || true; } |
    { grep -v "/mpg_catch_main.dir/" || true; } > "$out/units"
  local n
  n=$(wc -l < "$out/units")
  if [ "$n" -eq 0 ]; then
    echo "lint: no translation units in $db match '$only'" >&2
    return 1
  fi
  # Only the repository's own folders, anchored at the root: not build/ (generated sources) and
  # not /usr/include.
  local filter="^$root/(ir|frontend|grammar|runtime|report|stdlib|ide|tools|python|bench|tests)/"
  local start=$SECONDS
  # Each unit writes its findings to a numbered file and a status line; xargs keeps going.
  awk '{print NR " " $0}' "$out/units" |
    xargs -P "${MPG_LINT_JOBS:-$(nproc)}" -L 1 bash -c '
      start=$EPOCHREALTIME
      if "$0" -p "$1" --config-file="$2" --header-filter="$3" --quiet "$6" \
           > "$4/$5.log" 2>&1; then :; else echo "$5 $6" >> "$4/failed"; fi
      echo "$(( (${EPOCHREALTIME//[.,]/} - ${start//[.,]/}) / 1000000 )) $6" >> "$4/times"
    ' "$clang_tidy" "$build" "$root/.clang-tidy" "$filter" "$out"
  if [ -f "$out/failed" ]; then
    # A header's finding is seen by every unit that includes it: each is printed once.
    cat "$out"/*.log | grep -E "^[^ ].*: (error|warning): " | sort -u >&2 || true
    local i file
    while read -r i file; do
      if ! grep -qE ": (error|warning): " "$out/$i.log"; then
        echo "lint: clang-tidy failed on $file without a finding:" >&2
        tail -5 "$out/$i.log" >&2
      fi
    done < "$out/failed"
    echo "lint: clang-tidy: $(wc -l < "$out/failed") of $n translation units have findings" >&2
    return 1
  fi
  echo "lint: clang-tidy: $n translation units clean in $((SECONDS - start)) s (the slowest:" \
    "$(sort -rn "$out/times" | head -3 | sed "s|$build/||; s|/CMakeFiles/.*/Unity/|/|" |
       awk '{printf "%s%s %d s", (NR > 1 ? ", " : ""), $2, $1}'))"
}

case "${1:-}" in
  format) shift; check_format "$@" ;;
  tidy) check_tidy "$(cd "${2:-build}" && pwd)" "${3:-.}" ;;
  *)
    build=$(cd "${1:-build}" && pwd)
    status=0
    check_format || status=1
    check_tidy "$build" || status=1
    exit $status
    ;;
esac
